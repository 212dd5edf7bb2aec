#include "help_menu.hpp"

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace pare::ui::detail {

namespace {

/// The inspection flow in a few steps; the README's user guide has the rest.
const char* const kGuide = R"(<h3>PARE Workbench in six steps</h3>
<ol>
<li><b>Load</b> two scans: <i>File &gt; Open source / Open target</i>, drag them onto the
window, or <i>File &gt; Open pair from list</i>. Ground truth is optional and only feeds the
metrics; it belongs to its pair and goes when another cloud is opened.</li>
<li><b>Register</b>: <i>Registration &gt; Run auto</i> (Ctrl+R) runs PARE-Net and FPFH and keeps
the best-supported pose. Esc cancels.</li>
<li><b>Is it right?</b> After a run the points are coloured by their distance to the other cloud
under the pose shown (<i>View &gt; Colour by distance</i>, Ctrl+3): green where the clouds meet,
red at the inlier radius, grey beyond. A right pose shows a green overlap; a wrong one is grey
with red seams. <i>Overlap only</i> (Ctrl+7) hides the grey. The colour bar gives the scale.</li>
<li><b>Why?</b> The <i>Metrics</i> tab describes the pose on screen: RE / TE against ground
truth, the matches within r, the confidence (only for the engine's own pose). The
<i>Layers</i> tab draws the best point matches by score (green inlier, red outlier), filtered
as you choose.</li>
<li><b>Other answers</b>: the <i>Hypotheses</i> tab groups hypotheses into candidate poses,
sorted by support, the chosen pose pinned on top. Up / Down previews them with the camera held;
B flips between the chosen pose and the preview; Ctrl+Return accepts one.</li>
<li><b>Fix and keep</b>: pick point pairs (Ctrl+K), set or load a transform, refine with ICP
(Ctrl+I); every change is in <i>Edit</i> and <i>History</i>, nothing is dropped.
<i>File &gt; Save workspace</i> keeps the pair, the history and the engine results;
<i>File &gt; Export</i> writes aligned PLYs, transforms, results and 3DMatch log entries.</li>
</ol>
<p>The full guide, the command line and the formats: README.md in the source tree.</p>)";

void showText(QMainWindow& window, const QString& title, const QString& html,
              const char* objectName) {
  QDialog dialog(&window);
  dialog.setObjectName(QLatin1String(objectName));
  dialog.setWindowTitle(title);
  auto* text = new QTextBrowser(&dialog);
  text->setHtml(html);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, &dialog);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  auto* layout = new QVBoxLayout(&dialog);
  layout->addWidget(text);
  layout->addWidget(buttons);
  dialog.resize(620, 520);
  dialog.exec();
}

void collect(const QMenu& menu, const QString& path, QString& rows) {
  for (QAction* action : menu.actions()) {
    const QString name = QString(action->text()).remove(QLatin1Char('&'));
    if (action->menu() != nullptr) {
      collect(*action->menu(), path + QStringLiteral(" &gt; ") + name, rows);
      continue;
    }
    if (action->isSeparator() || action->shortcut().isEmpty()) continue;
    rows += QStringLiteral("<tr><td>%1 &gt; %2</td><td><b>%3</b></td></tr>")
                .arg(path, name.toHtmlEscaped(),
                     action->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped());
  }
}

}  // namespace

QString shortcutTable(const QMainWindow& window) {
  QString rows;
  for (QAction* action : window.menuBar()->actions()) {
    if (action->menu() != nullptr) {
      collect(*action->menu(), QString(action->text()).remove(QLatin1Char('&')), rows);
    }
  }
  return rows;
}

void buildHelpMenu(QMainWindow& window) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&Help"));
  QAction* guide = menu.addAction(QStringLiteral("&User guide"));
  guide->setObjectName(QStringLiteral("actionUserGuide"));
  guide->setShortcut(QKeySequence::HelpContents);
  QObject::connect(guide, &QAction::triggered, &window, [&window] {
    showText(window, QStringLiteral("User guide"), QString::fromUtf8(kGuide), "userGuideDialog");
  });
  QAction* keys = menu.addAction(QStringLiteral("&Keyboard shortcuts"));
  keys->setObjectName(QStringLiteral("actionShortcuts"));
  QObject::connect(keys, &QAction::triggered, &window, [&window] {
    const QString view = QStringLiteral(
        "<tr><td>3D view</td><td>left-drag orbit, middle-drag or Shift+left pan, wheel or "
        "right-drag zoom, <b>R</b> reset</td></tr>");
    showText(window, QStringLiteral("Keyboard shortcuts"),
             QStringLiteral("<table cellpadding=3>%1%2</table>").arg(shortcutTable(window), view),
             "shortcutsDialog");
  });
  QAction* about = menu.addAction(QStringLiteral("&About"));
  about->setObjectName(QStringLiteral("actionAbout"));
  QObject::connect(about, &QAction::triggered, &window, [&window] {
    QMessageBox::about(
        &window, QStringLiteral("About PARE Workbench"),
        QStringLiteral("<b>PARE Workbench %1</b><br>Align pairs of 3D scans with PARE-Net "
                       "(ECCV 2024) and FPFH + RANSAC, and see whether the alignment is right.")
            .arg(QApplication::applicationVersion()));
  });
}

}  // namespace pare::ui::detail
