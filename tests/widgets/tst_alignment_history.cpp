// The undo history of the alignment: engine result -> accept hypothesis -> manual, undo / redo
// restore the exact transforms, history() / restoreHistory() for workspaces.

#include <pare/widgets/session.hpp>

#include <QApplication>
#include <QSignalSpy>
#include <QUndoStack>

#include <cstring>

#include "test_support.hpp"

namespace {

Eigen::Isometry3d pose(double angleDeg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(angleDeg * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized()));
  T.pretranslate(t);
  return T;
}

pare::RegistrationResult engineResult() {
  pare::RegistrationResult r;
  r.engine = "fpfh";
  // Refined winner differs slightly from its raw hypothesis, as with FPFH + ICP.
  r.T_target_source = pose(12.345678901234, {0.1234567890123, -0.2, 0.3});
  for (int i = 0; i < 3; ++i) {
    pare::Hypothesis h;
    h.T_target_source = pose(12.0 + 40.0 * i, {0.1 * i, 1.0 / 3.0, -2.0 / 7.0});
    h.numInliers = 100 - 10 * i;
    h.fromMatches = {i};
    r.hypotheses.push_back(h);
  }
  r.winningHypothesis = 0;
  return r;
}

/// Bitwise equality of two transforms (QCOMPARE on doubles is fuzzy).
bool identical(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

}  // namespace

class TestAlignmentHistory : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void startsAtIdentityWithNoHistory();
  void engineAcceptUndoRedoAreExact();
  void failedRunKeepsTheAlignment();
  void manualAlignmentKeepsTheResult();
  void newChangeAfterUndoKeepsTheLaterEntries();
  void undoEndsThePreview();
  void loadingACloudClearsHistory();
  void historyListsEveryTransform();
  void restoreHistoryRebuildsTheStack();

private:
  std::unique_ptr<pare::ui::Session> session_;
};

void TestAlignmentHistory::init() { session_ = std::make_unique<pare::ui::Session>(); }
void TestAlignmentHistory::cleanup() { session_.reset(); }

void TestAlignmentHistory::startsAtIdentityWithNoHistory() {
  QVERIFY(identical(session_->alignment(), Eigen::Isometry3d::Identity()));
  QCOMPARE(session_->result(), nullptr);
  QCOMPARE(session_->undoStack().count(), 0);
  QVERIFY(!session_->undoStack().canUndo());
}

void TestAlignmentHistory::engineAcceptUndoRedoAreExact() {
  QSignalSpy alignmentChanged(session_.get(), &pare::ui::Session::alignmentChanged);
  QSignalSpy resultChanged(session_.get(), &pare::ui::Session::resultChanged);
  const pare::RegistrationResult result = engineResult();
  session_->applyEngineResult(result);
  QVERIFY(identical(session_->alignment(), result.T_target_source));
  QVERIFY(session_->acceptHypothesis(2));
  const Eigen::Isometry3d accepted = result.hypotheses[2].T_target_source;
  QVERIFY(identical(session_->alignment(), accepted));
  QCOMPARE(alignmentChanged.count(), 2);
  QCOMPARE(resultChanged.count(), 1);

  QUndoStack& stack = session_->undoStack();
  stack.undo();  // back to the engine's refined transform, bit for bit
  QVERIFY(identical(session_->alignment(), result.T_target_source));
  QCOMPARE(session_->state().acceptedHypothesis, -1);
  QVERIFY(session_->result() != nullptr);
  QCOMPARE(resultChanged.count(), 1);  // same result object: no reset of the tables
  stack.redo();
  QVERIFY(identical(session_->alignment(), accepted));
  QCOMPARE(session_->state().acceptedHypothesis, 2);
  stack.undo();
  stack.undo();  // before the engine ran
  QVERIFY(identical(session_->alignment(), Eigen::Isometry3d::Identity()));
  QCOMPARE(session_->result(), nullptr);
  QCOMPARE(resultChanged.count(), 2);
  stack.redo();
  stack.redo();
  QVERIFY(identical(session_->alignment(), accepted));
  QCOMPARE(session_->result()->hypotheses.size(), std::size_t{3});
}

void TestAlignmentHistory::failedRunKeepsTheAlignment() {
  session_->applyEngineResult(engineResult());
  const Eigen::Isometry3d before = session_->alignment();
  pare::RegistrationResult failed;
  failed.engine = "fpfh";
  failed.status = pare::RegistrationStatus::TooFewMatches;
  failed.T_target_source = pose(90.0, {5, 5, 5});
  session_->applyEngineResult(failed);
  QVERIFY(identical(session_->alignment(), before));
  QCOMPARE(session_->result()->status, pare::RegistrationStatus::TooFewMatches);
  QCOMPARE(session_->undoStack().undoText(), QStringLiteral("fpfh: too-few-matches"));
}

void TestAlignmentHistory::manualAlignmentKeepsTheResult() {
  session_->applyEngineResult(engineResult());
  QVERIFY(session_->acceptHypothesis(1));
  const Eigen::Isometry3d manual = pose(-3.0, {0.5, 0.25, 0.125});
  session_->setManualAlignment(manual, QStringLiteral("manual transform"));
  QVERIFY(identical(session_->alignment(), manual));
  QCOMPARE(session_->state().acceptedHypothesis, -1);
  QVERIFY(session_->result() != nullptr);
  session_->undoStack().undo();
  QCOMPARE(session_->state().acceptedHypothesis, 1);
}

void TestAlignmentHistory::newChangeAfterUndoKeepsTheLaterEntries() {
  session_->applyEngineResult(engineResult());
  QVERIFY(session_->acceptHypothesis(1));
  session_->undoStack().undo();
  QVERIFY(session_->acceptHypothesis(2));
  // The undone step stays in the history: result, accept #1, back to the result, accept #2.
  QCOMPARE(session_->undoStack().count(), 4);
  QVERIFY(!session_->undoStack().canRedo());
  QCOMPARE(session_->undoStack().text(1), QStringLiteral("accept hypothesis #1"));
  QVERIFY(session_->undoStack().text(2).startsWith(QStringLiteral("back to: ")));
  QCOMPARE(session_->state().acceptedHypothesis, 2);
  session_->undoStack().setIndex(2);
  QCOMPARE(session_->state().acceptedHypothesis, 1);
}

void TestAlignmentHistory::undoEndsThePreview() {
  session_->applyEngineResult(engineResult());
  QVERIFY(session_->acceptHypothesis(1));
  session_->setPreviewHypothesis(2);
  QSignalSpy previewChanged(session_.get(), &pare::ui::Session::previewChanged);
  session_->undoStack().undo();
  QCOMPARE(session_->previewHypothesis(), -1);
  QCOMPARE(previewChanged.count(), 1);
  QVERIFY(identical(session_->displayedPose(), session_->alignment()));
}

void TestAlignmentHistory::loadingACloudClearsHistory() {
  session_->applyEngineResult(engineResult());
  auto cloud = std::make_shared<pare::PointCloud>();
  cloud->points.emplace_back(0.0f, 0.0f, 0.0f);
  session_->setSource(cloud, QStringLiteral("a.ply"));
  QCOMPARE(session_->undoStack().count(), 0);
  QVERIFY(identical(session_->alignment(), Eigen::Isometry3d::Identity()));
  QCOMPARE(session_->result(), nullptr);
}

void TestAlignmentHistory::historyListsEveryTransform() {
  const pare::RegistrationResult result = engineResult();
  session_->applyEngineResult(result);
  QVERIFY(session_->acceptHypothesis(2));
  session_->undoStack().undo();
  const auto history = session_->history();
  QCOMPARE(history.size(), std::size_t{3});  // initial + 2 commands (one undone)
  QCOMPARE(history[0].label, QStringLiteral("initial"));
  QCOMPARE(history[1].label, QStringLiteral("fpfh: ok"));
  QVERIFY(identical(history[1].T_target_source, result.T_target_source));
  QCOMPARE(history[2].label, QStringLiteral("accept hypothesis #2"));
  QVERIFY(identical(history[2].T_target_source, result.hypotheses[2].T_target_source));
  QCOMPARE(session_->historyIndex(), 1);
}

void TestAlignmentHistory::restoreHistoryRebuildsTheStack() {
  const std::vector<pare::ui::HistoryEntry> entries{
      {QStringLiteral("initial"), pose(1.0, {0, 0, 1}), nullptr, -1},
      {QStringLiteral("fpfh: ok"), pose(2.0, {0, 1, 0}), nullptr, -1},
      {QStringLiteral("accept hypothesis #7"), pose(3.0, {1, 0, 0}), nullptr, -1}};
  session_->restoreHistory(entries, 1);
  QCOMPARE(session_->undoStack().count(), 2);
  QCOMPARE(session_->historyIndex(), 1);
  QVERIFY(identical(session_->alignment(), entries[1].T_target_source));
  session_->undoStack().undo();
  QVERIFY(identical(session_->alignment(), entries[0].T_target_source));
  session_->undoStack().setIndex(2);
  QVERIFY(identical(session_->alignment(), entries[2].T_target_source));
  QCOMPARE(session_->undoStack().undoText(), QStringLiteral("accept hypothesis #7"));
  const auto again = session_->history();
  QCOMPARE(again.size(), entries.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    QCOMPARE(again[i].label, entries[i].label);
    QVERIFY(identical(again[i].T_target_source, entries[i].T_target_source));
  }
}

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QApplication app(argc, argv);
  TestAlignmentHistory test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_alignment_history.moc"
