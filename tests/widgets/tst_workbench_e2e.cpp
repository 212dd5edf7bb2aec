// Scripted end to end in one process (run under xvfb-run): load the bundled sample, run FPFH,
// browse and accept a hypothesis, undo / redo, export every format, save and restore the
// workspace, refine with ICP, run PARE-Net (the bundled model when there is one, else untrained
// weights) and check its superpoint layers.

#include <pare/eval/threedmatch.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/exports.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QAbstractItemModel>
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QItemSelectionModel>
#include <QLabel>
#include <QListView>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <QUndoStack>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

namespace {

bool identical(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

}  // namespace

class TestWorkbenchE2e : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase();
  void cleanupTestCase();
  void runsFpfhOnTheSample();
  void panelsShowTheResult();
  void previewAndAcceptAHypothesis();
  void undoAndRedoTheAcceptance();
  void exportsEveryFormat();
  void workspaceRestoresTheSession();
  void runnerUpButtonPreviewsTheSecondPose();
  void icpRefinesTheCurrentAlignment();
  void parenetFillsItsLayers();

private:
  template <typename T>
  T* child(const char* name) {
    return window_->findChild<T*>(QLatin1String(name));
  }
  int nonWinningHypothesis() const;
  /// Saves the window when PARE_TEST_SCREENSHOT_DIR is set (for looking at it).
  void saveScreenshot(const QString& name) {
    const QString folder = qEnvironmentVariable("PARE_TEST_SCREENSHOT_DIR");
    if (!folder.isEmpty()) {
      QTest::qWait(100);  // let the layouts follow the new texts
      window_->grab().save(QDir(folder).filePath(name));
    }
  }

  std::unique_ptr<pare::ui::MainWindow> window_;
  QTemporaryDir dir_;
  pare::RegistrationResult fpfh_;
  int accepted_ = -1;
};

void TestWorkbenchE2e::initTestCase() {
  QVERIFY(dir_.isValid());
  window_ = std::make_unique<pare::ui::MainWindow>();
  window_->setErrorDialogsEnabled(false);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  window_->loadSource(samplePath("src.npy"));
  window_->loadTarget(samplePath("ref.npy"));
  window_->loadGroundTruth(samplePath("gt.npy"));
}

void TestWorkbenchE2e::cleanupTestCase() { window_.reset(); }

int TestWorkbenchE2e::nonWinningHypothesis() const {
  // The best-supported hypothesis of another candidate pose when there is one, else #1.
  const auto& session = window_->session();
  const auto& clusters = session.poseClusters();
  return clusters.size() > 1 ? clusters[1].representative : 1;
}

void TestWorkbenchE2e::runsFpfhOnTheSample() {
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  child<QAction>("actionRunFpfh")->trigger();
  QVERIFY(ended.wait(300000));
  QCOMPARE(ended.takeFirst().at(0).toBool(), true);
  fpfh_ = *window_->lastResult();
  QCOMPARE(fpfh_.status, pare::RegistrationStatus::Ok);
  QVERIFY(fpfh_.hypotheses.size() > 10);
  const auto& session = window_->session();
  QVERIFY(identical(session.alignment(), fpfh_.T_target_source));
  QCOMPARE(session.undoStack().count(), 1);
  const Eigen::Isometry3d T_gt = pare::io::readTransform(samplePath("gt.npy").toStdString());
  PARE_EXPECT_POSE_NEAR(T_gt, session.alignment(), 15.0, 0.3);
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("confidence")),
           qPrintable(window_->resultStatusText()));
}

void TestWorkbenchE2e::panelsShowTheResult() {
  auto* table = child<QTableView>("hypothesisTable");
  QVERIFY(table != nullptr);
  QCOMPARE(table->model()->rowCount(), static_cast<int>(fpfh_.hypotheses.size()));
  // RE / TE columns are filled (ground truth is loaded).
  QVERIFY(!table->model()->index(0, 4).data().toString().isEmpty());
  auto* layers = child<QListView>("layerList");
  QStringList names;
  for (int row = 0; row < layers->model()->rowCount(); ++row) {
    names << layers->model()->index(row, 0).data().toString();
  }
  QVERIFY2(names.join(QLatin1Char('|')).contains(QStringLiteral("Point matches")),
           qPrintable(names.join(QLatin1Char('|'))));
  QVERIFY(!names.join(QLatin1Char('|')).contains(QStringLiteral("Superpoint")));  // FPFH has none
  QVERIFY(child<QLabel>("metric_re")->text().endsWith(QStringLiteral("\u00b0")));
  QVERIFY(QRegularExpression(QStringLiteral("^[0-9.]+ (mm|cm|m)$"))
              .match(child<QLabel>("metric_rmse")->text())
              .hasMatch());
  QVERIFY(child<QLabel>("metric_inlierRatio")->text().contains(QStringLiteral("%")));
  QVERIFY(child<QLabel>("metric_timings")->text().contains(QStringLiteral("ransac")));
  QVERIFY(child<QLabel>("confidenceLabel")->text().startsWith(QStringLiteral("Confidence: ")));
}

void TestWorkbenchE2e::previewAndAcceptAHypothesis() {
  accepted_ = nonWinningHypothesis();
  const Eigen::Isometry3d T_h =
      fpfh_.hypotheses[static_cast<std::size_t>(accepted_)].T_target_source;
  auto* table = child<QTableView>("hypothesisTable");
  // Find the row of the hypothesis in the (sorted) view and select it as a user would.
  const QModelIndexList rows = table->model()->match(table->model()->index(0, 0), Qt::UserRole + 1,
                                                     accepted_, 1, Qt::MatchExactly);
  QCOMPARE(rows.size(), 1);
  table->selectionModel()->select(rows.first(),
                                  QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  auto& session = window_->session();
  QCOMPARE(session.previewHypothesis(), accepted_);
  QVERIFY(identical(window_->cloudView().sourcePose(), T_h));      // previewed
  QVERIFY(identical(session.alignment(), fpfh_.T_target_source));  // not yet accepted
  QVERIFY(child<QLabel>("metric_pose")->text().contains(QStringLiteral("preview")));
  saveScreenshot(QStringLiteral("e2e_preview.png"));
  auto* accept = child<QPushButton>("acceptHypothesis");
  QVERIFY(accept->isEnabled());
  accept->click();
  QVERIFY(identical(session.alignment(), T_h));
  QCOMPARE(session.state().acceptedHypothesis, accepted_);
  QCOMPARE(session.undoStack().count(), 2);
  // Accepting ends the preview: the view shows the (new) alignment, the table has no selection.
  QCOMPARE(session.previewHypothesis(), -1);
  QVERIFY(table->selectionModel()->selectedRows().isEmpty());
  QVERIFY(identical(window_->cloudView().sourcePose(), T_h));
  QVERIFY(!accept->isEnabled());
}

void TestWorkbenchE2e::undoAndRedoTheAcceptance() {
  auto& session = window_->session();
  const Eigen::Isometry3d T_h =
      fpfh_.hypotheses[static_cast<std::size_t>(accepted_)].T_target_source;
  auto* undo = child<QAction>("actionUndo");
  auto* redo = child<QAction>("actionRedo");
  QVERIFY(undo != nullptr && redo != nullptr && undo->isEnabled());
  // Preview another hypothesis, then undo: the preview ends and the view shows the alignment.
  auto* table = child<QTableView>("hypothesisTable");
  table->selectRow(0);
  QVERIFY(session.previewHypothesis() >= 0);
  undo->trigger();
  QCOMPARE(session.previewHypothesis(), -1);
  QVERIFY(identical(session.alignment(), fpfh_.T_target_source));
  QVERIFY(identical(window_->cloudView().sourcePose(), fpfh_.T_target_source));
  redo->trigger();
  QVERIFY(identical(session.alignment(), T_h));
  undo->trigger();  // leave the engine result as the alignment for the exports
  QVERIFY(identical(session.alignment(), fpfh_.T_target_source));
}

void TestWorkbenchE2e::exportsEveryFormat() {
  using pare::ui::ExportKind;
  const auto& session = window_->session();
  const auto path = [this](const char* name) { return dir_.filePath(QLatin1String(name)); };
  pare::ui::exportSession(session, ExportKind::TransformText, path("T.txt").toStdString());
  pare::ui::exportSession(session, ExportKind::TransformJson, path("T.json").toStdString());
  pare::ui::exportSession(session, ExportKind::ResultJson, path("result.json").toStdString());
  pare::ui::exportSession(session, ExportKind::AlignedSourcePly, path("aligned.ply").toStdString());
  pare::ui::exportSession(session, ExportKind::MergedPlyDisplayColors,
                          path("merged.ply").toStdString());
  pare::ui::exportSession(session, ExportKind::LogEntry, path("est.log").toStdString(), {0, 6, 60});
  QVERIFY(identical(pare::io::readTransform(path("T.txt").toStdString()), fpfh_.T_target_source));
  QVERIFY(identical(pare::io::readTransform(path("T.json").toStdString()), fpfh_.T_target_source));
  QCOMPARE(pare::io::readPly(path("aligned.ply").toStdString()).size(), std::size_t{15953});
  const pare::PointCloud merged = pare::io::readPly(path("merged.ply").toStdString());
  QCOMPARE(merged.size(), std::size_t{15953 + 18977});
  QCOMPARE(merged.colors.size(), merged.size());
  const auto log = pare::eval::readGtLog(path("est.log").toStdString());
  QCOMPARE(log.size(), std::size_t{1});
  QVERIFY(identical(log[0].T_target_source, fpfh_.T_target_source));
  QStringList files = QDir(dir_.path()).entryList(QDir::Files);
  files.sort();
  QCOMPARE(files, (QStringList{QStringLiteral("T.json"), QStringLiteral("T.txt"),
                               QStringLiteral("aligned.ply"), QStringLiteral("est.log"),
                               QStringLiteral("merged.ply"), QStringLiteral("result.json")}));
}

void TestWorkbenchE2e::workspaceRestoresTheSession() {
  const QString file = dir_.filePath(QStringLiteral("ws/workspace.json"));
  QVERIFY(QDir().mkpath(QFileInfo(file).absolutePath()));
  QVERIFY(window_->saveWorkspace(file));
  const auto expected = window_->session().history();
  pare::ui::MainWindow other;
  other.setErrorDialogsEnabled(false);
  QVERIFY(other.openWorkspace(file));
  const auto& session = other.session();
  QCOMPARE(session.source()->size(), std::size_t{15953});
  QVERIFY(session.groundTruth().has_value());
  QCOMPARE(session.historyIndex(), 1);  // the acceptance was undone
  QVERIFY(identical(session.alignment(), fpfh_.T_target_source));
  const auto history = session.history();
  QCOMPARE(history.size(), expected.size());
  for (std::size_t i = 0; i < history.size(); ++i) {
    QVERIFY(identical(history[i].T_target_source, expected[i].T_target_source));
  }
  QVERIFY(!other.openWorkspace(dir_.filePath(QStringLiteral("missing.json"))));
  QVERIFY(other.resultStatusText().contains(QStringLiteral("missing.json")));
}

void TestWorkbenchE2e::runnerUpButtonPreviewsTheSecondPose() {
  auto& session = window_->session();
  auto* button = child<QPushButton>("showRunnerUp");
  const int expected = session.runnerUpHypothesis();
  if (expected < 0) {
    QVERIFY(!button->isEnabled());
    QSKIP("this run found a single candidate pose");
  }
  button->click();
  QCOMPARE(session.previewHypothesis(), expected);
  qInfo("runner-up pose has %.0f%% of the winner's support", 100.0 * session.ambiguity()->ratio);
}

void TestWorkbenchE2e::icpRefinesTheCurrentAlignment() {
  auto& session = window_->session();
  session.setPreviewHypothesis(-1);
  const int before = session.undoStack().index();
  const Eigen::Isometry3d T_gt = pare::io::readTransform(samplePath("gt.npy").toStdString());
  const double reBefore = pare::test::rotationErrorDeg(T_gt, session.alignment());
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  child<QAction>("actionRunIcp")->trigger();
  QVERIFY(ended.wait(300000));
  QCOMPARE(ended.takeFirst().at(0).toBool(), true);
  QCOMPARE(window_->lastResult()->engine, std::string("icp"));
  // One step on top (after a step back in History, the later entries stay: a "back to" step
  // comes first).
  QVERIFY(session.undoStack().index() > before);
  QCOMPARE(session.undoStack().index(), session.undoStack().count());
  QVERIFY(
      session.undoStack().text(session.undoStack().count() - 1).startsWith(QStringLiteral("icp")));
  // ICP starts from the FPFH alignment on screen and stays at (or moves closer to) the truth.
  PARE_EXPECT_POSE_NEAR(T_gt, session.alignment(), std::max(reBefore, 5.0), 0.2);
}

void TestWorkbenchE2e::parenetFillsItsLayers() {
  auto& session = window_->session();
  pare::ui::EngineSettings settings = session.engineSettings();
  const bool bundled = !pare::ui::parenetModelFile(settings).empty();
  if (!bundled) {
    pare::ui::engineCatalogue().set(
        settings, "parenet", "weights",
        std::string("random"));  // the layers do not need a trained model
    qInfo("no bundled PARE-Net model: untrained weights, no pose check");
  }
  session.setEngineSettings(settings);
  // Stage by stage: partial results (superpoints, then superpoint matches) are shown while the
  // job runs, without touching the history.
  struct Shown {
    bool partial;
    std::size_t superpoints;
    std::size_t superpointMatches;
  };
  std::vector<Shown> shown;
  const int historyBefore = session.undoStack().count();
  auto watch = connect(&session, &pare::ui::Session::resultChanged, this, [&] {
    const pare::RegistrationResult* r = session.result();
    shown.push_back({session.showsPartialResult(),
                     r ? r->sourceSuperpoints.size() + r->targetSuperpoints.size() : 0,
                     r ? r->superpointMatches.size() : 0});
    if (session.showsPartialResult()) QCOMPARE(session.undoStack().count(), historyBefore);
  });
  QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
  child<QAction>("actionRunParenet")->trigger();
  QVERIFY(ended.wait(300000));
  disconnect(watch);
  QVERIFY2(ended.first().at(0).toBool(), qPrintable(ended.first().at(1).toString()));
  QVERIFY2(shown.size() >= 3, qPrintable(QString::number(shown.size())));
  QVERIFY(shown[0].partial && shown[0].superpoints > 0 && shown[0].superpointMatches == 0);
  QVERIFY(shown[1].partial && shown[1].superpointMatches == 256);
  QVERIFY(!shown.back().partial);
  QVERIFY(!session.showsPartialResult());
  QCOMPARE(session.undoStack().count(), historyBefore + 1);
  const pare::RegistrationResult& r = *window_->lastResult();
  QCOMPARE(r.engine, std::string("parenet"));
  QVERIFY(!r.sourceSuperpoints.empty() && !r.targetSuperpoints.empty());
  QCOMPARE(r.superpointMatches.size(), std::size_t{256});  // 3dmatch: 256 coarse matches
  if (bundled) {
    const Eigen::Isometry3d T_gt = pare::io::readTransform(samplePath("gt.npy").toStdString());
    PARE_EXPECT_POSE_NEAR(T_gt, session.alignment(), 15.0, 0.3);
  }
  // The legend counts what the engine produced, and the PARE-Net layers are listed.
  auto* layers = child<QListView>("layerList");
  QStringList names;
  for (int row = 0; row < layers->model()->rowCount(); ++row) {
    names << layers->model()->index(row, 0).data().toString();
  }
  const QString all = names.join(QLatin1Char('|'));
  QVERIFY2(all.contains(QStringLiteral("Superpoints (%1)")
                            .arg(r.sourceSuperpoints.size() + r.targetSuperpoints.size())),
           qPrintable(all));
  QVERIFY2(all.contains(QStringLiteral("Superpoint matches (256)")), qPrintable(all));
  auto* table = child<QTableView>("hypothesisTable");
  QCOMPARE(table->model()->rowCount(), static_cast<int>(r.hypotheses.size()));
  QVERIFY(child<QLabel>("metric_timings")->text().contains(QStringLiteral("backbone")));
  saveScreenshot(QStringLiteral("e2e_parenet.png"));
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestWorkbenchE2e test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_workbench_e2e.moc"
