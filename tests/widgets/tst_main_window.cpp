// The workbench main window: loading, menus, background runs, safe shutdown (run under xvfb-run).

#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>

#include <memory>

#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

namespace {}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void loadsTheSamplePair();
  void loadErrorNamesTheFileAndKeepsThePair();
  void runNeedsBothClouds();
  void menusHaveTheActions();
  void fpfhThenIcpAlignTheSample();
  void icpRefineOnAFlatPairKeepsAFinitePose();
  void dataPanelDescribesThePair();
  void millimetreDataIsFlaggedOnLoad();
  void smallObjectRegistersWithAnAdaptedVoxel();
  void parenetRefusesWhatWouldExhaustMemory();
  void parenetWithoutAModelSaysWhereItLooked();
  void opensAPairFromAPairsFile();
  void cancelSaysCancellingAtOnce();
  void closingDuringARunIsSafe();
  void destroyingDuringARunIsSafe();

private:
  void loadSample();
  QAction* action(const char* name) { return window_->findChild<QAction*>(QLatin1String(name)); }
  QString countsText() {
    return window_->findChild<QLabel*>(QStringLiteral("pointCounts"))->text();
  }

  std::unique_ptr<pare::ui::MainWindow> window_;
};

void TestMainWindow::init() {
  window_ = std::make_unique<pare::ui::MainWindow>();
  window_->setErrorDialogsEnabled(false);
  window_->resize(800, 600);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void TestMainWindow::cleanup() { window_.reset(); }

void TestMainWindow::loadSample() {
  window_->loadSource(samplePath("src.npy"));
  window_->loadTarget(samplePath("ref.npy"));
  window_->loadGroundTruth(samplePath("gt.npy"));
}

void TestMainWindow::loadsTheSamplePair() {
  QVERIFY(countsText().contains(QStringLiteral("source: none")));
  loadSample();
  QCOMPARE(window_->cloudView().sourcePointCount(), std::size_t{15953});
  QCOMPARE(window_->cloudView().targetPointCount(), std::size_t{18977});
  QVERIFY2(countsText().contains(QStringLiteral("15953")) &&
               countsText().contains(QStringLiteral("18977")) &&
               countsText().contains(QStringLiteral("ground truth")),
           qPrintable(countsText()));
  QVERIFY(window_->cloudView().sourcePose().isApprox(Eigen::Isometry3d::Identity()));
}

void TestMainWindow::loadErrorNamesTheFileAndKeepsThePair() {
  loadSample();
  QTemporaryDir dir;
  const QString missing = dir.filePath(QStringLiteral("missing.ply"));
  try {
    window_->loadSource(missing);
    QFAIL("loadSource accepted a missing file");
  } catch (const pare::IoError& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(missing), error.what());
  }
  QVERIFY(!window_->openTarget(missing));
  QVERIFY(window_->resultStatusText().contains(missing));
  // What was loaded before stays.
  QCOMPARE(window_->cloudView().sourcePointCount(), std::size_t{15953});
  QCOMPARE(window_->cloudView().targetPointCount(), std::size_t{18977});
}

void TestMainWindow::runNeedsBothClouds() {
  window_->loadSource(samplePath("src.npy"));
  QVERIFY(!window_->runRegistration(QStringLiteral("fpfh")));
  QVERIFY(!window_->isRegistrationRunning());
  QVERIFY(window_->resultStatusText().contains(QStringLiteral("Load")));
}

void TestMainWindow::menusHaveTheActions() {
  for (const char* name : {"actionOpenSource", "actionOpenTarget", "actionQuit", "actionRunFpfh",
                           "actionRunIcp", "actionCancel", "actionResetView"}) {
    QVERIFY2(action(name) != nullptr, name);
  }
  QVERIFY(!action("actionCancel")->isEnabled());
  QVERIFY(action("actionRunFpfh")->isEnabled());
}

void TestMainWindow::fpfhThenIcpAlignTheSample() {
  loadSample();
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  action("actionRunFpfh")->trigger();
  QVERIFY(window_->isRegistrationRunning());
  QVERIFY(action("actionCancel")->isEnabled());
  QVERIFY(!action("actionRunIcp")->isEnabled());
  QVERIFY(window_->findChild<QProgressBar*>(QStringLiteral("registrationProgress"))->isVisible());
  QVERIFY(ended.wait(300000));
  QCOMPARE(ended.takeFirst().at(0).toBool(), true);
  QVERIFY(!action("actionCancel")->isEnabled());
  QVERIFY(window_->lastResult().has_value());
  const pare::RegistrationResult fpfh = *window_->lastResult();
  QCOMPARE(fpfh.engine, std::string("fpfh"));
  QCOMPARE(fpfh.status, pare::RegistrationStatus::Ok);
  // The source is drawn under the result, and the status bar reports it against ground truth.
  QVERIFY(window_->cloudView().sourcePose().isApprox(fpfh.T_target_source));
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("RE ")),
           qPrintable(window_->resultStatusText()));
  const Eigen::Isometry3d T_gt =
      pare::io::readTransform(pare::test::resourcesDir() / "sample" / "gt.npy");
  PARE_EXPECT_POSE_NEAR(T_gt, fpfh.T_target_source, 15.0, 0.3);  // 3DMatch success thresholds

  action("actionRunIcp")->trigger();  // refines from what is on screen
  QVERIFY(ended.wait(300000));
  QCOMPARE(ended.takeFirst().at(0).toBool(), true);
  const pare::RegistrationResult icp = *window_->lastResult();
  QCOMPARE(icp.engine, std::string("icp"));
  QVERIFY2(icp.status == pare::RegistrationStatus::Ok ||
               icp.status == pare::RegistrationStatus::NotConverged,
           pare::toString(icp.status));
  QVERIFY(window_->cloudView().sourcePose().isApprox(icp.T_target_source));
  PARE_EXPECT_POSE_NEAR(T_gt, icp.T_target_source, 15.0, 0.3);
  qInfo("%s", qPrintable(window_->resultStatusText()));
}

void TestMainWindow::icpRefineOnAFlatPairKeepsAFinitePose() {
  // An exactly planar pair (a floor): point-to-plane ICP's system is singular. The refine must
  // end normally with a finite pose on screen (the start pose when the update was not finite).
  QTemporaryDir dir;
  pare::PointCloud floor;
  floor.points = pare::test::floorGrid(60, 0.02f);
  const QString file = dir.filePath("floor.ply");
  pare::io::writePly(file.toStdString(), floor);
  window_->loadSource(file);
  window_->loadTarget(file);
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  action("actionRunIcp")->trigger();
  QVERIFY(ended.wait(300000));
  QCOMPARE(ended.takeFirst().at(0).toBool(), true);
  const pare::RegistrationResult icp = *window_->lastResult();
  QVERIFY(icp.T_target_source.matrix().allFinite());
  QVERIFY(window_->cloudView().sourcePose().matrix().allFinite());
  if (icp.status == pare::RegistrationStatus::Degenerate) {
    QVERIFY(window_->cloudView().sourcePose().isApprox(Eigen::Isometry3d::Identity()));
  }
  qInfo("flat pair: ICP status %s", pare::toString(icp.status));
}

void TestMainWindow::dataPanelDescribesThePair() {
  loadSample();
  const QString summary = window_->findChild<QLabel*>(QStringLiteral("dataSummary"))->text();
  // Counts, the PARE-Net view of the data and the memory prediction (no warnings: real metres).
  // The coarsest level is 8 input voxels: 20 cm for a 2.5 cm model, 40 cm for the 5 cm one (the
  // bundled model, which stands in for the 3dmatch config).
  const QString coarsest = summary.contains(QStringLiteral("PARE-Net (3dmatch-5cm)"))
                               ? QStringLiteral("superpoints at 40.0 cm")
                               : QStringLiteral("superpoints at 20.0 cm");
  QVERIFY2(summary.contains(QStringLiteral("15,953 points")) &&
               summary.contains(QStringLiteral("18,977 points")) && summary.contains(coarsest) &&
               summary.contains(QStringLiteral("predicted peak memory")),
           qPrintable(summary));
  QVERIFY2(window_->findChild<QLabel*>(QStringLiteral("dataWarnings"))->text().isEmpty(),
           qPrintable(window_->findChild<QLabel*>(QStringLiteral("dataWarnings"))->text()));
  // An engine-settings change updates the FPFH line (the clouds' stats are reused, the text
  // must not change otherwise).
  pare::ui::EngineSettings settings = window_->session().engineSettings();
  pare::ui::engineCatalogue().set(settings, "fpfh", "voxel_size", 0.1);
  // (on, 10 cm would keep < 2 000 points and adapt to 6.4 cm)
  pare::ui::engineCatalogue().set(settings, "fpfh", "adapt_voxel", false);
  window_->session().setEngineSettings(settings);
  const QString coarser = window_->findChild<QLabel*>(QStringLiteral("dataSummary"))->text();
  QVERIFY2(coarser.contains(QStringLiteral("points at 10.0 cm")) &&
               !summary.contains(QStringLiteral("points at 10.0 cm")),
           qPrintable(coarser));
  QCOMPARE(coarser.left(coarser.indexOf(QStringLiteral("FPFH"))),
           summary.left(summary.indexOf(QStringLiteral("FPFH"))));
}

void TestMainWindow::millimetreDataIsFlaggedOnLoad() {
  // The sample source written in millimetres.
  pare::PointCloud mm = pare::io::readCloud(samplePath("src.npy").toStdString());
  for (auto& p : mm.points) p *= 1000.0f;
  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("scan_mm.ply"));
  pare::io::writePly(file.toStdString(), mm);
  window_->loadSource(file);
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("millimetres")),
           qPrintable(window_->resultStatusText()));
  const QString warnings = window_->findChild<QLabel*>(QStringLiteral("dataWarnings"))->text();
  QVERIFY2(warnings.contains(QStringLiteral("source: extent")) &&
               warnings.contains(QStringLiteral("0.001")),
           qPrintable(warnings));
}

void TestMainWindow::smallObjectRegistersWithAnAdaptedVoxel() {
  // A user opens two Stanford bunny scans (15 cm) and runs FPFH with the default settings: the
  // Data tab shows the voxel FPFH will use, and the run aligns them (RE/TE against the data
  // set's own scan poses), saying in the status bar that the voxel was adapted.
  PARE_REQUIRE_SHARED("stanford-bunny/bun045.ply");
  const auto dir = pare::test::sharedDir() / "stanford-bunny";
  window_->loadSource(QString::fromStdString((dir / "bun045.ply").string()));
  window_->loadTarget(QString::fromStdString((dir / "bun000.ply").string()));
  const QString summary = window_->findChild<QLabel*>(QStringLiteral("dataSummary"))->text();
  // The FPFH lines (one per cloud) name the adapted voxel, not the 5 cm default.
  const QStringList fpfhLines =
      summary.split(QStringLiteral("<br>")).filter(QStringLiteral("FPFH:"));
  QVERIFY2(fpfhLines.size() == 2 &&
               !fpfhLines.join(QLatin1Char('|')).contains(QStringLiteral("at 5.0 cm")),
           qPrintable(summary));
  // No FPFH warning (its voxel adapted); PARE-Net's 3DMatch pyramid rightly warns: one superpoint.
  const QString warnings = window_->findChild<QLabel*>(QStringLiteral("dataWarnings"))->text();
  QVERIFY2(!warnings.contains(QStringLiteral("FPFH")) &&
               warnings.contains(QStringLiteral("superpoints")),
           qPrintable(warnings));
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  action("actionRunFpfh")->trigger();
  QVERIFY(ended.wait(300000));
  QVERIFY(window_->lastResult().has_value());
  const pare::RegistrationResult r = *window_->lastResult();
  QCOMPARE(r.status, pare::RegistrationStatus::Ok);
  // bun000's pose is the identity: T_bun000_bun045 = T_world_bun045 (poses_world_from_scan.txt).
  const double T_world_bun045[16] = {0.826350704,
                                     -0.0106003691,
                                     0.563055871,
                                     -0.0520211,
                                     0.00413667822,
                                     0.999910111,
                                     0.0127537342,
                                     -0.000383981,
                                     -0.563140453,
                                     -0.00820987324,
                                     0.826320274,
                                     -0.0109223,
                                     0,
                                     0,
                                     0,
                                     1};
  PARE_EXPECT_POSE_NEAR(pare::io::transformFromRowMajor(T_world_bun045, "bun045"),
                        r.T_target_source, 1.0, 0.003);
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("instead of 0.05 m")),
           qPrintable(window_->resultStatusText()));
}

void TestMainWindow::parenetRefusesWhatWouldExhaustMemory() {
  // 30k points 10 m apart: every point is its own superpoint, so the coarse attention alone
  // would need ~130 GiB (the prediction), far more than any test machine has.
  auto spread = std::make_shared<pare::PointCloud>();
  for (int i = 0; i < 30000; ++i) {
    spread->points.emplace_back(10.0f * static_cast<float>(i % 200),
                                10.0f * static_cast<float>(i / 200), 0.0f);
  }
  window_->session().setSource(spread, QStringLiteral("spread.ply"));
  window_->session().setTarget(spread, QStringLiteral("spread.ply"));
  pare::ui::EngineSettings settings = window_->session().engineSettings();
  pare::ui::engineCatalogue().set(settings, "parenet", "weights", std::string("random"));
  window_->session().setEngineSettings(settings);
  QVERIFY(!window_->runRegistration(QStringLiteral("parenet")));
  QVERIFY(!window_->isRegistrationRunning());
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("predicted peak memory")),
           qPrintable(window_->resultStatusText()));
}

void TestMainWindow::parenetWithoutAModelSaysWhereItLooked() {
  loadSample();
  pare::ui::EngineSettings settings = window_->session().engineSettings();
  QTemporaryDir dir;
  pare::ui::engineCatalogue().set(settings, "parenet", "weights",
                                  dir.filePath(QStringLiteral("absent.pt")).toStdString());
  window_->session().setEngineSettings(settings);
  QVERIFY(!window_->runRegistration(QStringLiteral("parenet")));
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("absent.pt")),
           qPrintable(window_->resultStatusText()));
}

void TestMainWindow::opensAPairFromAPairsFile() {
  QTemporaryDir dir;
  const Eigen::Isometry3d T_gt = pare::io::readTransform(samplePath("gt.npy").toStdString());
  pare::io::PairEntry good;
  good.source = samplePath("src.npy").toStdString();
  good.target = samplePath("ref.npy").toStdString();
  good.T_target_source = T_gt;
  good.labels = {"3DMatch"};
  pare::io::PairEntry broken = good;
  broken.target = dir.filePath(QStringLiteral("gone.ply")).toStdString();
  const QString file = dir.filePath(QStringLiteral("pairs.txt"));
  pare::io::writePairsFile(file.toStdString(), {good, broken});
  const auto pairs = pare::ui::MainWindow::readPairList(file);
  QCOMPARE(pairs.size(), std::size_t{2});
  QVERIFY(window_->openPair(pairs[0]));
  QCOMPARE(window_->session().source()->size(), std::size_t{15953});
  QCOMPARE(window_->session().target()->size(), std::size_t{18977});
  QVERIFY(window_->session().groundTruth().has_value());
  QVERIFY(window_->session().groundTruth()->isApprox(T_gt, 1e-12));
  // A pair whose target is gone: reported with its name, the loaded pair stays.
  QVERIFY(!window_->openPair(pairs[1]));
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("gone.ply")),
           qPrintable(window_->resultStatusText()));
  QCOMPARE(window_->session().target()->size(), std::size_t{18977});
  // Not a pair list: the error names the file.
  try {
    (void)pare::ui::MainWindow::readPairList(samplePath("src.npy"));
    QFAIL("a cloud was read as a pair list");
  } catch (const pare::IoError& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(QStringLiteral("src.npy")), error.what());
  }
}

void TestMainWindow::cancelSaysCancellingAtOnce() {
  // Cancel must show at once that it was heard (the engine may need a moment to stop), and the
  // run must end as cancelled (how fast is measured by `pare bench --cancel-after`).
  loadSample();
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  QVERIFY(window_->runRegistration(QStringLiteral("fpfh")));
  QTest::qWait(100);
  QVERIFY(window_->isRegistrationRunning());
  auto* bar = window_->findChild<QProgressBar*>(QStringLiteral("registrationProgress"));
  auto* cancel = window_->findChild<QPushButton*>(QStringLiteral("cancelRegistration"));
  QVERIFY(bar && cancel);
  QElapsedTimer clock;
  clock.start();
  cancel->click();
  QVERIFY2(bar->format().startsWith(QStringLiteral("cancelling")), qPrintable(bar->format()));
  QVERIFY(!cancel->isEnabled());
  QTRY_VERIFY_WITH_TIMEOUT(ended.count() == 1, 5000);
  qInfo("FPFH stopped %lld ms after Cancel", static_cast<long long>(clock.elapsed()));
  QCOMPARE(ended.at(0).at(1).toString(), QStringLiteral("cancelled"));
  QVERIFY(bar->isHidden());
}

void TestMainWindow::closingDuringARunIsSafe() {
  loadSample();
  QVERIFY(window_->runRegistration(QStringLiteral("fpfh")));
  QTest::qWait(150);  // let the engine get going
  QElapsedTimer clock;
  clock.start();
  window_->close();
  QVERIFY(!window_->isRegistrationRunning());
  QVERIFY2(clock.elapsed() < 10000, qPrintable(QString::number(clock.elapsed())));
  qInfo("close during FPFH returned after %lld ms", static_cast<long long>(clock.elapsed()));
}

void TestMainWindow::destroyingDuringARunIsSafe() {
  loadSample();
  QVERIFY(window_->runRegistration(QStringLiteral("fpfh")));
  QTest::qWait(150);
  window_.reset();  // the destructor cancels and joins the worker thread
  QTest::qWait(50);
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestMainWindow test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_main_window.moc"
