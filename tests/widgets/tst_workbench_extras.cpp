// The smaller things users notice (issue 27): exports get the right extension and a suggested
// name, a Help menu with the guide and every shortcut, the nudge tool, the 3D view still usable at
// 800 x 600, and a PARE-Net refusal on an object that offers to run FPFH instead.

#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/exports.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTimer>
#include <QUndoStack>

#include <memory>

#include "actions/help_menu.hpp"
#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

namespace {}  // namespace

class TestWorkbenchExtras : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void exportsGetNamesAndExtensions();
  void helpListsEveryShortcut();
  void nudgeMovesTheSourceInOneEntry();
  void viewIsUsableAt800x600();
  void objectRefusalOffersFpfh();

private:
  void loadSample();
  std::unique_ptr<pare::ui::MainWindow> window_;
};

void TestWorkbenchExtras::init() {
  window_ = std::make_unique<pare::ui::MainWindow>();
  window_->setErrorDialogsEnabled(false);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void TestWorkbenchExtras::cleanup() { window_.reset(); }

void TestWorkbenchExtras::loadSample() { pare::test::loadSample(*window_, false); }

void TestWorkbenchExtras::exportsGetNamesAndExtensions() {
  using pare::ui::ExportKind;
  const QString src = QStringLiteral("/data/redkitchen/cloud_bin_6.ply");
  const QString tgt = QStringLiteral("/data/redkitchen/cloud_bin_0.ply");
  QCOMPARE(pare::ui::suggestedExportName(ExportKind::AlignedSourcePly, src, tgt),
           QStringLiteral("cloud_bin_6_aligned.ply"));
  QCOMPARE(pare::ui::suggestedExportName(ExportKind::TransformText, src, tgt),
           QStringLiteral("cloud_bin_6_to_cloud_bin_0_T.txt"));
  QCOMPARE(pare::ui::suggestedExportName(ExportKind::ResultJson, src, tgt),
           QStringLiteral("cloud_bin_6_to_cloud_bin_0_result.json"));
  QCOMPARE(pare::ui::suggestedExportName(ExportKind::LogEntry, src, tgt),
           QStringLiteral("cloud_bin_6_to_cloud_bin_0.log"));
  QCOMPARE(pare::ui::suggestedExportName(ExportKind::MergedPlyOwnColors, {}, {}),
           QStringLiteral("source_to_target_merged.ply"));
  QCOMPARE(
      pare::ui::withExportExtension(QStringLiteral("/tmp/aligned"), ExportKind::AlignedSourcePly),
      QStringLiteral("/tmp/aligned.ply"));
  QCOMPARE(pare::ui::withExportExtension(QStringLiteral("/tmp/T.TXT"), ExportKind::TransformText),
           QStringLiteral("/tmp/T.TXT"));
  QCOMPARE(pare::ui::withExportExtension(QStringLiteral("/tmp/T.txt"), ExportKind::TransformJson),
           QStringLiteral("/tmp/T.txt.json"));
}

void TestWorkbenchExtras::helpListsEveryShortcut() {
  for (const char* name : {"actionUserGuide", "actionShortcuts", "actionAbout"}) {
    QVERIFY2(window_->findChild<QAction*>(QLatin1String(name)) != nullptr, name);
  }
  const QString table = pare::ui::detail::shortcutTable(*window_);
  // Read from the menus: every action with a shortcut is listed with it.
  for (const char* name : {"actionRunAuto", "actionColorDistance", "actionToggleChosenPreview",
                           "actionOverlapOnly", "actionPickPairs"}) {
    const auto* action = window_->findChild<QAction*>(QLatin1String(name));
    QVERIFY2(action != nullptr, name);
    const QString keys = action->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped();
    QVERIFY2(table.contains(keys), qPrintable(QStringLiteral("%1 (%2)").arg(name, keys)));
  }
  QVERIFY(table.contains(QStringLiteral("Colour by distance")));
}

void TestWorkbenchExtras::nudgeMovesTheSourceInOneEntry() {
  loadSample();
  pare::ui::Session& session = window_->session();
  const int before = session.undoStack().count();
  auto* plusX = window_->findChild<QPushButton*>(QStringLiteral("nudgeMoveXPlus"));
  auto* step = window_->findChild<QDoubleSpinBox*>(QStringLiteral("nudgeStep"));
  QVERIFY(plusX != nullptr && step != nullptr);
  QCOMPARE(step->value(), session.viewConfig().inlierRadius);  // follows the data
  for (int i = 0; i < 3; ++i) plusX->click();
  QVERIFY(std::abs(session.alignment().translation().x() - 3.0 * step->value()) < 1e-9);
  QCOMPARE(session.undoStack().count(), before + 1);  // three clicks, one entry
  QCOMPARE(session.state().label, QStringLiteral("nudge"));
  // A turn about the source's centre keeps the centre where it is drawn.
  const pare::Bounds box = pare::computeBounds(session.source()->points);
  const Eigen::Vector3d centre = ((box.min + box.max) * 0.5f).cast<double>();
  const Eigen::Vector3d drawnBefore = session.alignment() * centre;
  window_->findChild<QPushButton*>(QStringLiteral("nudgeTurnZPlus"))->click();
  QVERIFY((session.alignment() * centre - drawnBefore).norm() < 1e-9);
  const double turned = Eigen::AngleAxisd(session.alignment().rotation()).angle() * 180.0 / M_PI;
  QVERIFY2(std::abs(turned - 2.0) < 1e-6, qPrintable(QString::number(turned)));
  QCOMPARE(session.undoStack().count(), before + 1);
  session.undoStack().undo();
  QVERIFY(session.alignment().isApprox(Eigen::Isometry3d::Identity()));
}

void TestWorkbenchExtras::viewIsUsableAt800x600() {
  window_->resize(800, 600);
  QTest::qWait(50);
  const QSize view = window_->cloudView().size();
  qInfo("3D view at 800 x 600: %d x %d", view.width(), view.height());
  QVERIFY2(view.width() >= 320 && view.height() >= 300,
           qPrintable(QStringLiteral("%1 x %2").arg(view.width()).arg(view.height())));
}

void TestWorkbenchExtras::objectRefusalOffersFpfh() {
  // The sample shrunk to a 4 cm object: PARE-Net's room model refuses it, and the message box
  // offers the engine that adapts its voxel.
  loadSample();
  pare::ui::Session& session = window_->session();
  pare::test::scaleClouds(session, 0.01f);
  window_->setErrorDialogsEnabled(true);
  bool offered = false;
  QTimer poll;
  connect(&poll, &QTimer::timeout, this, [&] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (box == nullptr) return;
    auto* button = box->findChild<QPushButton*>(QStringLiteral("runFpfhInstead"));
    offered = button != nullptr;
    (button != nullptr ? button : box->button(QMessageBox::Close))->click();
  });
  poll.start(50);
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  QVERIFY(window_->runRegistration(QStringLiteral("parenet")));
  QTRY_VERIFY_WITH_TIMEOUT(ended.count() >= 1, 120000);
  QCOMPARE(ended.at(0).at(0).toBool(), false);  // refused
  QTRY_VERIFY_WITH_TIMEOUT(ended.count() >= 2, 120000);
  poll.stop();
  window_->setErrorDialogsEnabled(false);
  QVERIFY(offered);
  QVERIFY(window_->lastResult().has_value());
  QCOMPARE(window_->lastResult()->engine, std::string("fpfh"));
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestWorkbenchExtras test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_workbench_extras.moc"
