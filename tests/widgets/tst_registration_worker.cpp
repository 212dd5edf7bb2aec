// The registration worker thread: results on the GUI thread, progress, cancel, errors, teardown.

#include <pare/error.hpp>
#include <pare/widgets/registration_controller.hpp>
#include <pare/widgets/registration_worker.hpp>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QThread>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "test_support.hpp"

namespace {

using namespace std::chrono_literals;

/// Sleeps in small steps, reporting progress; honours cancel; optionally throws at the end.
class FakeEngine final : public pare::Engine {
public:
  FakeEngine(int steps, std::chrono::milliseconds stepTime, bool throws = false)
      : steps_(steps), stepTime_(stepTime), throws_(throws) {}

  [[nodiscard]] std::string name() const override { return "fake"; }

  [[nodiscard]] pare::RegistrationResult run(const pare::RegistrationInput& input,
                                             const pare::ProgressFn& progress) const override {
    ranOn = QThread::currentThread();
    running = true;
    pare::RegistrationResult result;
    result.engine = name();
    for (int i = 0; i <= steps_; ++i) {
      if (progress && !progress(static_cast<float>(i) / static_cast<float>(steps_), "step")) {
        sawCancel = true;
        result.status = pare::RegistrationStatus::Cancelled;
        running = false;
        return result;
      }
      std::this_thread::sleep_for(stepTime_);
    }
    running = false;
    if (throws_) {
      throw pare::InvalidInput("fake engine exploded");
    }
    result.T_target_source = input.T_initial * Eigen::Translation3d(1.0, 2.0, 3.0);
    result.numInliers = 42;
    return result;
  }

  mutable std::atomic<QThread*> ranOn{nullptr};
  mutable std::atomic<bool> running{false};
  mutable std::atomic<bool> sawCancel{false};

private:
  int steps_;
  std::chrono::milliseconds stepTime_;
  bool throws_;
};

pare::RegistrationInput smallInput() {
  auto cloud = std::make_shared<pare::PointCloud>();
  cloud->points = {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
  pare::RegistrationInput input;
  input.source = cloud;
  input.target = cloud;
  input.T_initial = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0));
  return input;
}

}  // namespace

class TestRegistrationWorker : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void resultArrivesOnGuiThread();
  void progressSignalsArrive();
  void cancelGivesCancelledPromptly();
  void throwingEngineGivesFailed();
  void startWhileRunningIsRefused();
  void newJobFromFinishedSlot();
  void destroyingControllerDuringRunIsSafe();
  void shutdownDropsThePendingResult();
  void workerOnPlainThread();
};

void TestRegistrationWorker::resultArrivesOnGuiThread() {
  auto engine = std::make_shared<FakeEngine>(5, 5ms);
  pare::ui::RegistrationController controller;
  QThread* receivedOn = nullptr;
  pare::RegistrationResult received;
  connect(&controller, &pare::ui::RegistrationController::finished, this,
          [&](const pare::RegistrationResult& result) {
            receivedOn = QThread::currentThread();
            received = result;
          });
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QVERIFY(controller.start(engine, smallInput()));
  QVERIFY(controller.isRunning());
  QVERIFY(finished.wait(10000));

  QCOMPARE(receivedOn, QCoreApplication::instance()->thread());
  QVERIFY(engine->ranOn.load() != nullptr);
  QVERIFY(engine->ranOn.load() != QCoreApplication::instance()->thread());
  QVERIFY(!controller.isRunning());
  // The result crossed the thread boundary intact.
  QCOMPARE(received.status, pare::RegistrationStatus::Ok);
  QCOMPARE(received.numInliers, std::size_t{42});
  QCOMPARE(received.engine, std::string("fake"));
  QVERIFY(received.T_target_source.translation().isApprox(Eigen::Vector3d(1.5, 2.0, 3.0)));
}

void TestRegistrationWorker::progressSignalsArrive() {
  auto engine = std::make_shared<FakeEngine>(10, 5ms);
  pare::ui::RegistrationController controller;
  QList<int> percents;
  connect(&controller, &pare::ui::RegistrationController::progressed, this,
          [&](int percent, const QString& stage) {
            QCOMPARE(stage, QStringLiteral("step"));
            percents << percent;
          });
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QVERIFY(controller.start(engine, smallInput()));
  QVERIFY(finished.wait(10000));
  // 11 calls (0 %, 10 %, ... 100 %), all delivered before finished().
  QCOMPARE(percents.size(), 11);
  QCOMPARE(percents.front(), 0);
  QCOMPARE(percents.back(), 100);
  for (int i = 1; i < percents.size(); ++i) {
    QVERIFY(percents[i] > percents[i - 1]);
  }
}

void TestRegistrationWorker::cancelGivesCancelledPromptly() {
  auto engine = std::make_shared<FakeEngine>(1000, 10ms);  // 10 s unless cancelled
  pare::ui::RegistrationController controller;
  QSignalSpy progressed(&controller, &pare::ui::RegistrationController::progressed);
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QVERIFY(controller.start(engine, smallInput()));
  QVERIFY(progressed.wait(5000));
  QElapsedTimer clock;
  clock.start();
  controller.cancel();
  QVERIFY(finished.wait(5000));
  QVERIFY2(clock.elapsed() < 1000, qPrintable(QString::number(clock.elapsed())));
  const auto result = finished.takeFirst().at(0).value<pare::RegistrationResult>();
  QCOMPARE(result.status, pare::RegistrationStatus::Cancelled);
  QVERIFY(engine->sawCancel);
  QVERIFY(!controller.isRunning());
}

void TestRegistrationWorker::throwingEngineGivesFailed() {
  auto engine = std::make_shared<FakeEngine>(3, 1ms, /*throws=*/true);
  pare::ui::RegistrationController controller;
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QSignalSpy failed(&controller, &pare::ui::RegistrationController::failed);
  QVERIFY(controller.start(engine, smallInput()));
  QVERIFY(failed.wait(10000));
  QCOMPARE(failed.takeFirst().at(0).toString(), QStringLiteral("fake engine exploded"));
  QCOMPARE(finished.count(), 0);
  QVERIFY(!controller.isRunning());
}

void TestRegistrationWorker::startWhileRunningIsRefused() {
  auto engine = std::make_shared<FakeEngine>(1000, 10ms);
  pare::ui::RegistrationController controller;
  QSignalSpy started(&controller, &pare::ui::RegistrationController::started);
  QVERIFY(controller.start(engine, smallInput()));
  QVERIFY(!controller.start(engine, smallInput()));
  QCOMPARE(started.count(), 1);
  QCOMPARE(started.first().at(0).toString(), QStringLiteral("fake"));
  controller.cancel();
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QVERIFY(finished.wait(5000));
}

void TestRegistrationWorker::newJobFromFinishedSlot() {
  auto engine = std::make_shared<FakeEngine>(2, 1ms);
  pare::ui::RegistrationController controller;
  int jobs = 0;
  connect(&controller, &pare::ui::RegistrationController::finished, this,
          [&](const pare::RegistrationResult&) {
            // The controller is idle when finished() is emitted: a new job may start here.
            if (++jobs < 3) {
              QVERIFY(controller.start(engine, smallInput()));
            }
          });
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QVERIFY(controller.start(engine, smallInput()));
  QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 3, 10000);
  QVERIFY(!controller.isRunning());
}

void TestRegistrationWorker::destroyingControllerDuringRunIsSafe() {
  auto engine = std::make_shared<FakeEngine>(1000, 10ms);
  auto controller = std::make_unique<pare::ui::RegistrationController>();
  QSignalSpy progressed(controller.get(), &pare::ui::RegistrationController::progressed);
  QVERIFY(controller->start(engine, smallInput()));
  QVERIFY(progressed.wait(5000));
  QElapsedTimer clock;
  clock.start();
  controller.reset();  // cancels and joins the thread
  QVERIFY2(clock.elapsed() < 1000, qPrintable(QString::number(clock.elapsed())));
  QVERIFY(engine->sawCancel);
  QVERIFY(!engine->running);
  // Whatever the worker queued for the dead controller is dropped with it.
  QTest::qWait(50);
}

void TestRegistrationWorker::shutdownDropsThePendingResult() {
  auto engine = std::make_shared<FakeEngine>(1000, 10ms);
  pare::ui::RegistrationController controller;
  QSignalSpy progressed(&controller, &pare::ui::RegistrationController::progressed);
  QSignalSpy finished(&controller, &pare::ui::RegistrationController::finished);
  QVERIFY(controller.start(engine, smallInput()));
  QVERIFY(progressed.wait(5000));
  controller.shutdown();
  QVERIFY(!controller.isRunning());
  QVERIFY(!engine->running);
  QTest::qWait(100);
  QCOMPARE(finished.count(), 0);
}

void TestRegistrationWorker::workerOnPlainThread() {
  // The worker on its own, wired the way architecture.md section 3b describes.
  auto engine = std::make_shared<FakeEngine>(3, 1ms);
  auto* worker = new pare::ui::RegistrationWorker(engine, smallInput());
  QThread thread;
  worker->moveToThread(&thread);
  connect(&thread, &QThread::started, worker, &pare::ui::RegistrationWorker::run);
  connect(&thread, &QThread::finished, worker, &QObject::deleteLater);
  QThread* receivedOn = nullptr;
  connect(worker, &pare::ui::RegistrationWorker::finished, this,
          [&](const pare::RegistrationResult&) { receivedOn = QThread::currentThread(); });
  thread.start();
  QTRY_VERIFY_WITH_TIMEOUT(receivedOn != nullptr, 10000);
  thread.quit();
  QVERIFY(thread.wait(5000));
  QCOMPARE(receivedOn, QCoreApplication::instance()->thread());
  QCOMPARE(engine->ranOn.load(), &thread);
}

QTEST_GUILESS_MAIN(TestRegistrationWorker)

#include "tst_registration_worker.moc"
