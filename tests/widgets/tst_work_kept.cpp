// Work is never lost (issue 27, item 11): no open action silently drops a running registration,
// ground truth belongs to its pair, unsaved changes are known (quit asks), and a change made after
// going back in History keeps the later entries reachable.

#include <pare/io/pairs_file.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QApplication>
#include <QTemporaryDir>
#include <QUndoStack>

#include <memory>

#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

namespace {

Eigen::Isometry3d shifted(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x;
  return T;
}

}  // namespace

class TestWorkKept : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void openingDuringARunIsRefused();
  void groundTruthBelongsToItsPair();
  void unsavedChangesAreKnown();
  void aChangeAfterGoingBackKeepsTheLaterEntries();

private:
  void loadSample();
  std::unique_ptr<pare::ui::MainWindow> window_;
};

void TestWorkKept::init() {
  window_ = std::make_unique<pare::ui::MainWindow>();
  window_->setErrorDialogsEnabled(false);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void TestWorkKept::cleanup() { window_.reset(); }

void TestWorkKept::loadSample() { pare::test::loadSample(*window_); }

void TestWorkKept::openingDuringARunIsRefused() {
  loadSample();
  const int history = window_->session().undoStack().count();
  QVERIFY(window_->runRegistration(QStringLiteral("fpfh")));
  QVERIFY(window_->isRegistrationRunning());
  // Open recent, a drop, File > Open: all go through the open functions, which refuse while the
  // run goes on (with dialogs they ask), and say why.
  QVERIFY(!window_->openSource(samplePath("ref.npy")));
  QVERIFY(!window_->openWorkspace(samplePath("missing.json")));
  QVERIFY(!window_->openDroppedFiles({samplePath("ref.npy"), samplePath("src.npy")}));
  QVERIFY(window_->isRegistrationRunning());
  QVERIFY2(window_->resultStatusText().contains(QStringLiteral("registration is running")),
           qPrintable(window_->resultStatusText()));
  QVERIFY(window_->session().sourcePath().endsWith(QStringLiteral("src.npy")));
  QVERIFY(window_->session().groundTruth().has_value());
  QTRY_VERIFY_WITH_TIMEOUT(!window_->isRegistrationRunning(), 120000);
  QCOMPARE(window_->session().undoStack().count(), history + 1);  // the run's result landed
  QVERIFY(window_->openSource(samplePath("ref.npy")));            // and now it opens
}

void TestWorkKept::groundTruthBelongsToItsPair() {
  loadSample();
  QVERIFY(window_->session().groundTruth().has_value());
  window_->loadSource(samplePath("ref.npy"));  // another cloud: the old truth would mislead
  QVERIFY(!window_->session().groundTruth().has_value());
  QVERIFY(window_->session().groundTruthPath().isEmpty());
  // A pair with its own ground truth brings it.
  pare::io::PairEntry pair;
  pair.source = samplePath("src.npy").toStdString();
  pair.target = samplePath("ref.npy").toStdString();
  pair.hasGroundTruth = true;
  pair.T_target_source = shifted(0.25);
  QVERIFY(window_->openPair(pair));
  QVERIFY(window_->session().groundTruth().has_value());
  QCOMPARE(window_->session().groundTruth()->translation().x(), 0.25);
}

void TestWorkKept::unsavedChangesAreKnown() {
  loadSample();
  QVERIFY(!window_->hasUnsavedChanges());
  window_->session().setManualAlignment(shifted(0.1), QStringLiteral("nudge"));
  QVERIFY(window_->hasUnsavedChanges());
  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("w.json"));
  QVERIFY(window_->saveWorkspace(file));
  QVERIFY(!window_->hasUnsavedChanges());
  window_->session().undoStack().undo();
  QVERIFY(window_->hasUnsavedChanges());
  QVERIFY(window_->openWorkspace(file));
  QVERIFY(!window_->hasUnsavedChanges());
}

void TestWorkKept::aChangeAfterGoingBackKeepsTheLaterEntries() {
  loadSample();
  pare::ui::Session& session = window_->session();
  session.setManualAlignment(shifted(1.0), QStringLiteral("A"));
  session.setManualAlignment(shifted(2.0), QStringLiteral("B"));
  session.setManualAlignment(shifted(3.0), QStringLiteral("C"));
  session.undoStack().setIndex(1);  // back to A in History
  QCOMPARE(session.alignment().translation().x(), 1.0);
  session.setManualAlignment(shifted(4.0), QStringLiteral("D"));
  QCOMPARE(session.alignment().translation().x(), 4.0);
  // initial, A, B, C, back to: A, D: B and C are still there.
  const std::vector<pare::ui::HistoryEntry> history = session.history();
  QStringList labels;
  for (const auto& entry : history) labels << entry.label;
  QCOMPARE(labels,
           (QStringList{QStringLiteral("initial"), QStringLiteral("A"), QStringLiteral("B"),
                        QStringLiteral("C"), QStringLiteral("back to: A"), QStringLiteral("D")}));
  session.undoStack().setIndex(3);  // C is reachable
  QCOMPARE(session.alignment().translation().x(), 3.0);
  // The status bar names what is shown, not an older run.
  QCOMPARE(window_->resultStatusText(), QStringLiteral("showing: C"));
  session.undoStack().setIndex(4);
  QCOMPARE(session.alignment().translation().x(), 1.0);
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestWorkKept test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_work_kept.moc"
