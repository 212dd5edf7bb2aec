#include "workbench_menus.hpp"

#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/recent_files.hpp>
#include <pare/widgets/session.hpp>

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QMenu>
#include <QMenuBar>

#include "../batch/batch_panel.hpp"
#include "../panels/point_pairs_panel.hpp"
#include "../panels/workbench_docks.hpp"
#include "alignment_actions.hpp"
#include "export_action.hpp"
#include "help_menu.hpp"
#include "open_cloud_action.hpp"
#include "run_registration_action.hpp"
#include "view_actions.hpp"

namespace pare::ui::detail {

namespace {

QAction* addAction(QMenu& menu, const QString& text, const QString& objectName,
                   const QKeySequence& shortcut = {}) {
  QAction* action = menu.addAction(text);
  action->setObjectName(objectName);
  action->setShortcut(shortcut);
  return action;
}

void buildExportMenu(QMenu& file, MainWindow& window) {
  QMenu& menu = *file.addMenu(QStringLiteral("&Export"));
  const struct {
    const char* text;
    const char* name;
    ExportKind kind;
  } items[] = {
      {"Aligned source (PLY)...", "actionExportAlignedSource", ExportKind::AlignedSourcePly},
      {"Merged pair, display colours (PLY)...", "actionExportMergedDisplay",
       ExportKind::MergedPlyDisplayColors},
      {"Merged pair, own colours (PLY)...", "actionExportMergedOwn",
       ExportKind::MergedPlyOwnColors},
      {"Transform (4\u00d74 text)...", "actionExportTransformText", ExportKind::TransformText},
      {"Transform (JSON)...", "actionExportTransformJson", ExportKind::TransformJson},
      {"Result (JSON)...", "actionExportResultJson", ExportKind::ResultJson},
      {"3DMatch .log entry...", "actionExportLogEntry", ExportKind::LogEntry},
  };
  for (const auto& item : items) {
    new ExportAction(*addAction(menu, QString::fromUtf8(item.text), QLatin1String(item.name)),
                     window, item.kind);
  }
  menu.addSeparator();
  new CopyMatrixAction(
      *addAction(menu, QStringLiteral("&Copy matrix to clipboard"),
                 QStringLiteral("actionCopyMatrix"), QKeySequence(QStringLiteral("Ctrl+Shift+C"))),
      window);
}

/// File > Open recent: one action per entry ("[source] name  folder"), then Clear.
void fillRecentMenu(QMenu& menu, MainWindow& window) {
  menu.clear();
  const std::vector<RecentFile> entries = RecentFiles::list();
  for (const RecentFile& entry : entries) {
    const QFileInfo info(entry.path);
    QAction* action = menu.addAction(
        QStringLiteral("[%1] %2   %3")
            .arg(QLatin1String(toString(entry.role)), info.fileName(), info.absolutePath()));
    action->setData(entry.path);
    const FileRole role = entry.role;
    const QString path = entry.path;
    QObject::connect(action, &QAction::triggered, &window,
                     [&window, role, path] { window.openFile(path, role); });
  }
  if (entries.empty()) {
    menu.addAction(QStringLiteral("(none)"))->setEnabled(false);
    return;
  }
  menu.addSeparator();
  QObject::connect(menu.addAction(QStringLiteral("Clear list")), &QAction::triggered, &menu,
                   [] { RecentFiles::clear(); });
}

void buildFileMenu(MainWindow& window) {
  using Role = OpenCloudAction::Role;
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&File"));
  new OpenCloudAction(*addAction(menu, QStringLiteral("Open &source..."),
                                 QStringLiteral("actionOpenSource"), QKeySequence::Open),
                      window, Role::Source);
  new OpenCloudAction(
      *addAction(menu, QStringLiteral("Open &target..."), QStringLiteral("actionOpenTarget"),
                 QKeySequence(QStringLiteral("Ctrl+Shift+O"))),
      window, Role::Target);
  new OpenCloudAction(*addAction(menu, QStringLiteral("Open &ground truth..."),
                                 QStringLiteral("actionOpenGroundTruth")),
                      window, Role::GroundTruth);
  new OpenPairAction(
      *addAction(menu, QStringLiteral("Open &pair from list..."), QStringLiteral("actionOpenPair")),
      window);
  QMenu* recent = menu.addMenu(QStringLiteral("Open &recent"));
  recent->setObjectName(QStringLiteral("menuRecent"));
  QObject::connect(recent, &QMenu::aboutToShow, recent,
                   [recent, &window] { fillRecentMenu(*recent, window); });
  fillRecentMenu(*recent, window);
  menu.addSeparator();
  new OpenCloudAction(
      *addAction(menu, QStringLiteral("Open &workspace..."), QStringLiteral("actionOpenWorkspace")),
      window, Role::Workspace);
  new SaveWorkspaceAction(*addAction(menu, QStringLiteral("Save w&orkspace..."),
                                     QStringLiteral("actionSaveWorkspace"), QKeySequence::Save),
                          window);
  menu.addSeparator();
  buildExportMenu(menu, window);
  menu.addSeparator();
  QAction* quit =
      addAction(menu, QStringLiteral("&Quit"), QStringLiteral("actionQuit"), QKeySequence::Quit);
  QObject::connect(quit, &QAction::triggered, &window, &MainWindow::close);
}

void buildRegistrationMenu(MainWindow& window) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&Registration"));
  new RunRegistrationAction(
      *addAction(menu, QStringLiteral("Run &auto (PARE-Net + FPFH)"),
                 QStringLiteral("actionRunAuto"), QKeySequence(QStringLiteral("Ctrl+R"))),
      window, QStringLiteral("auto"));
  new RunRegistrationAction(
      *addAction(menu, QStringLiteral("Run &PARE-Net"), QStringLiteral("actionRunParenet"),
                 QKeySequence(QStringLiteral("Ctrl+Shift+R"))),
      window, QStringLiteral("parenet"));
  new RunRegistrationAction(
      *addAction(menu, QStringLiteral("Run &FPFH + RANSAC"), QStringLiteral("actionRunFpfh"),
                 QKeySequence(QStringLiteral("Ctrl+Shift+F"))),
      window, QStringLiteral("fpfh"));
  new RunRegistrationAction(
      *addAction(menu, QStringLiteral("Refine with &ICP"), QStringLiteral("actionRunIcp"),
                 QKeySequence(QStringLiteral("Ctrl+I"))),
      window, QStringLiteral("icp"));
  new EngineSettingsAction(*addAction(menu, QStringLiteral("Engine &settings..."),
                                      QStringLiteral("actionEngineSettings")),
                           window);
  menu.addSeparator();
  new CancelRegistrationAction(
      *addAction(menu, QStringLiteral("&Cancel"), QStringLiteral("actionCancel"),
                 QKeySequence(Qt::Key_Escape)),
      window);
}

void buildAlignmentMenu(MainWindow& window, const WorkbenchDocks& docks) {
  using Kind = ManualAlignmentAction::Kind;
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&Alignment"));
  new AcceptHypothesisAction(*addAction(menu, QStringLiteral("&Accept selected hypothesis"),
                                        QStringLiteral("actionAcceptHypothesis"),
                                        QKeySequence(QStringLiteral("Ctrl+Return"))),
                             window, *docks.hypotheses);
  new ShowRunnerUpAction(*addAction(menu, QStringLiteral("Show &runner-up pose"),
                                    QStringLiteral("actionShowRunnerUp")),
                         window, *docks.hypotheses);
  QAction* toggle = addAction(menu, QStringLiteral("&Flip chosen / previewed pose (A/B)"),
                              QStringLiteral("actionToggleChosenPreview"), QKeySequence(Qt::Key_B));
  Session* session = &window.session();
  QObject::connect(toggle, &QAction::triggered, session, [session] { session->togglePreview(); });
  menu.addSeparator();
  QAction* pick =
      addAction(menu, QStringLiteral("&Pick point pairs"), QStringLiteral("actionPickPairs"),
                QKeySequence(QStringLiteral("Ctrl+K")));
  pick->setCheckable(true);
  PointPairsPanel* pairs = docks.pairs;
  QDockWidget* pairsDock = docks.pairsDock;
  QObject::connect(pick, &QAction::toggled, pairs, [pairs, pairsDock](bool on) {
    pairs->setPicking(on);
    if (on) pairsDock->raise();
  });
  QObject::connect(pairs->findChild<QCheckBox*>(QStringLiteral("pickPairs")), &QCheckBox::toggled,
                   pick, &QAction::setChecked);
  new ManualAlignmentAction(
      *addAction(menu, QStringLiteral("&Set transform..."), QStringLiteral("actionSetTransform")),
      window, Kind::Edit);
  new ManualAlignmentAction(*addAction(menu, QStringLiteral("&Load transform file..."),
                                       QStringLiteral("actionLoadTransform")),
                            window, Kind::LoadFile);
  new ManualAlignmentAction(*addAction(menu, QStringLiteral("Reset to &identity"),
                                       QStringLiteral("actionResetAlignment")),
                            window, Kind::Reset);
}

void buildBatchMenu(MainWindow& window, const WorkbenchDocks& docks) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&Batch"));
  QAction* open =
      addAction(menu, QStringLiteral("&Open benchmark..."), QStringLiteral("actionOpenBenchmark"),
                QKeySequence(QStringLiteral("Ctrl+Shift+B")));
  QObject::connect(open, &QAction::triggered, &window, [&window] {
    const QString path = QFileDialog::getOpenFileName(
        &window, QStringLiteral("Open a set of pairs"), QString(),
        QStringLiteral("Pairs files or 3DMatch gt.log (*.txt *.log);;All files (*)"));
    if (!path.isEmpty()) window.openBatch(path);
  });
  QAction* run = addAction(menu, QStringLiteral("&Run the set"), QStringLiteral("actionRunBatch"),
                           QKeySequence(QStringLiteral("Ctrl+Alt+R")));
  QObject::connect(run, &QAction::triggered, &window, [&window] { window.runBatch(); });
  QAction* cancel =
      addAction(menu, QStringLiteral("&Cancel the set"), QStringLiteral("actionCancelBatch"));
  QObject::connect(cancel, &QAction::triggered, &window.batch(), &BatchSession::cancel);
  menu.addSeparator();
  using Format = BatchSession::PoseFormat;
  const struct {
    const char* text;
    const char* name;
    Format format;
    const char* filter;
  } exports[] = {
      {"Export poses as 3DMatch .log...", "actionExportBatchLog", Format::Log,
       "3DMatch log (*.log)"},
      {"Export poses as pairs file...", "actionExportBatchPairs", Format::PairsFile,
       "Pairs file (*.txt)"},
      {"Export poses as CSV...", "actionExportBatchCsv", Format::Csv, "CSV (*.csv)"},
  };
  for (const auto& item : exports) {
    QAction* action = addAction(menu, QLatin1String(item.text), QLatin1String(item.name));
    const Format format = item.format;
    const QString filter = QLatin1String(item.filter);
    QObject::connect(action, &QAction::triggered, &window, [&window, format, filter] {
      const QString path = QFileDialog::getSaveFileName(
          &window, QStringLiteral("Export the set's poses"), {}, filter);
      if (path.isEmpty()) return;
      try {
        window.batch().exportPoses(path.toStdString(), format);
      } catch (const std::exception& error) {
        window.reportError(QStringLiteral("Export failed"), QString::fromUtf8(error.what()));
      }
    });
  }
  QAction* report =
      addAction(menu, QStringLiteral("Write &report..."), QStringLiteral("actionWriteBatchReport"));
  QObject::connect(report, &QAction::triggered, &window, [&window] {
    const QString dir = QFileDialog::getExistingDirectory(
        &window, QStringLiteral("Folder for the report (report.html, report.csv, plots)"));
    if (!dir.isEmpty()) window.writeBatchReport(dir);
  });
  menu.addSeparator();
  BatchPanel* panel = docks.batch;
  QAction* next = addAction(menu, QStringLiteral("&Next failure"),
                            QStringLiteral("actionNextFailure"), QKeySequence(Qt::Key_F8));
  QObject::connect(next, &QAction::triggered, panel, [panel] { panel->openNextFailure(1); });
  QAction* previous =
      addAction(menu, QStringLiteral("&Previous failure"), QStringLiteral("actionPreviousFailure"),
                QKeySequence(QStringLiteral("Shift+F8")));
  QObject::connect(previous, &QAction::triggered, panel, [panel] { panel->openNextFailure(-1); });
}

void buildViewMenu(MainWindow& window, const WorkbenchDocks& docks) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&View"));
  auto* modes = new QActionGroup(&menu);
  QAction* overlay = addAction(menu, QStringLiteral("&Overlay"), QStringLiteral("actionOverlay"),
                               QKeySequence(QStringLiteral("Ctrl+1")));
  QAction* sideBySide =
      addAction(menu, QStringLiteral("&Side by side"), QStringLiteral("actionSideBySide"),
                QKeySequence(QStringLiteral("Ctrl+2")));
  modes->addAction(overlay);
  modes->addAction(sideBySide);
  new ViewModeAction(*overlay, window.session(), ViewMode::Overlay);
  new ViewModeAction(*sideBySide, window.session(), ViewMode::SideBySide);
  menu.addSeparator();
  auto* colours = new QActionGroup(&menu);
  colours->setExclusionPolicy(
      QActionGroup::ExclusionPolicy::ExclusiveOptional);  // Intensity has no item
  const struct {
    const char* text;
    const char* name;
    ColorMode mode;
    const char* shortcut;
  } colourItems[] = {
      {"Colour by &distance", "actionColorDistance", ColorMode::Distance, "Ctrl+3"},
      {"Colour by &cloud", "actionColorCloud", ColorMode::Cloud, "Ctrl+4"},
      {"Colour by &height", "actionColorHeight", ColorMode::Height, "Ctrl+5"},
      {"Colour by own &RGB", "actionColorOwn", ColorMode::Own, "Ctrl+6"},
  };
  for (const auto& item : colourItems) {
    QAction* action = addAction(menu, QLatin1String(item.text), QLatin1String(item.name),
                                QKeySequence(QLatin1String(item.shortcut)));
    colours->addAction(action);
    new ColorModeAction(*action, window.session(), item.mode);
  }
  new OverlapOnlyAction(
      *addAction(menu, QStringLiteral("O&verlap only"), QStringLiteral("actionOverlapOnly"),
                 QKeySequence(QStringLiteral("Ctrl+7"))),
      window.session());
  menu.addSeparator();
  QAction* reset =
      addAction(menu, QStringLiteral("&Reset view"), QStringLiteral("actionResetView"));
  CloudView* view = &window.cloudView();
  QObject::connect(reset, &QAction::triggered, view, &CloudView::resetView);
  menu.addSeparator();
  for (QDockWidget* dock :
       {docks.layersDock, docks.pairsDock, docks.nudgeDock, docks.hypothesesDock, docks.metricsDock,
        docks.historyDock, docks.dataDock}) {
    menu.addAction(dock->toggleViewAction());
  }
}

}  // namespace

void buildWorkbenchMenus(MainWindow& window, const WorkbenchDocks& docks) {
  buildFileMenu(window);
  addHistoryActions(*window.menuBar()->addMenu(QStringLiteral("&Edit")), window);
  buildRegistrationMenu(window);
  buildAlignmentMenu(window, docks);
  buildBatchMenu(window, docks);
  buildViewMenu(window, docks);
  buildHelpMenu(window);  // last: it lists the shortcuts of the menus above
}

}  // namespace pare::ui::detail
