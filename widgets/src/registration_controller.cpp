#include <pare/widgets/registration_controller.hpp>

#include <QThread>

#include <utility>

namespace pare::ui {

RegistrationController::RegistrationController(QObject* parent) : QObject(parent) {
  qRegisterMetaType<pare::RegistrationResult>("pare::RegistrationResult");
}

RegistrationController::~RegistrationController() { shutdown(); }

bool RegistrationController::start(std::shared_ptr<const Engine> engine, RegistrationInput input) {
  if (isRunning()) {
    return false;
  }
  const QString engineName = engine ? QString::fromStdString(engine->name()) : QString();
  thread_ = new QThread();
  thread_->setObjectName(QStringLiteral("registration"));
  worker_ = new RegistrationWorker(std::move(engine), std::move(input));
  worker_->moveToThread(thread_);
  // The worker lives in thread_: run() is called there; its signals are queued to this object.
  // Events still queued from an abandoned job (see shutdown()) carry an old job number.
  const std::uint64_t job = ++currentJob_;
  connect(thread_, &QThread::started, worker_, &RegistrationWorker::run);
  connect(worker_, &RegistrationWorker::progressed, this, [this, job](int percent, QString stage) {
    if (job == currentJob_) {
      Q_EMIT progressed(percent, stage);
    }
  });
  connect(worker_, &RegistrationWorker::partialResult, this,
          [this, job](const pare::RegistrationResult& partial) {
            if (job == currentJob_) {
              Q_EMIT partialResult(partial);
            }
          });
  connect(worker_, &RegistrationWorker::finished, this,
          [this, job](const pare::RegistrationResult& result) {
            if (job == currentJob_) {
              onWorkerFinished(result);
            }
          });
  connect(worker_, &RegistrationWorker::failed, this, [this, job](const QString& message) {
    if (job == currentJob_) {
      onWorkerFailed(message);
    }
  });
  thread_->start();
  Q_EMIT started(engineName);
  return true;
}

void RegistrationController::cancel() {
  if (worker_ != nullptr) {
    worker_->requestCancel();
  }
}

void RegistrationController::shutdown() {
  if (worker_ == nullptr) {
    return;
  }
  ++currentJob_;  // drop whatever the worker still emits or has already queued
  worker_->requestCancel();
  joinThread();
}

void RegistrationController::onWorkerFinished(const pare::RegistrationResult& result) {
  joinThread();
  Q_EMIT finished(result);
}

void RegistrationController::onWorkerFailed(const QString& message) {
  joinThread();
  Q_EMIT failed(message);
}

void RegistrationController::joinThread() {
  if (thread_ == nullptr) {
    return;
  }
  // run() has returned (or returns soon after a cancel); then the thread's event loop quits.
  thread_->quit();
  thread_->wait();
  delete worker_;  // its thread has ended, so nothing else can touch it
  delete thread_;
  worker_ = nullptr;
  thread_ = nullptr;
}

}  // namespace pare::ui
