#pragma once
/// @file registration_controller.hpp
/// @brief Owns the thread and worker of the current registration job (at most one at a time).

#include <pare/registration/engine.hpp>
#include <pare/registration/result.hpp>
#include <pare/widgets/registration_worker.hpp>

#include <QObject>
#include <QString>

#include <cstdint>
#include <memory>

class QThread;

namespace pare::ui {

/// @brief Starts one RegistrationWorker on its own QThread per job and relays its signals on
///        the GUI thread. Destroying the controller during a job requests cancel and waits for
///        the thread, so it is always safe.
class RegistrationController final : public QObject {
  Q_OBJECT

public:
  explicit RegistrationController(QObject* parent = nullptr);
  ~RegistrationController() override;

  RegistrationController(const RegistrationController&) = delete;
  RegistrationController& operator=(const RegistrationController&) = delete;

  /// @brief Starts a job. Returns false, and does nothing, while another job is running.
  bool start(std::shared_ptr<const Engine> engine, RegistrationInput input);
  /// @brief True from start() until finished() or failed() has been emitted.
  [[nodiscard]] bool isRunning() const noexcept { return thread_ != nullptr; }
  /// @brief Requests cancel and blocks until the worker thread has ended. The pending result
  ///        is dropped: neither finished() nor failed() follows.
  void shutdown();

public Q_SLOTS:
  /// @brief Asks the running engine to stop; finished() then arrives with status Cancelled.
  void cancel();

Q_SIGNALS:
  void started(QString engineName);
  void progressed(int percent, QString stage);
  /// @brief The running job's result so far (see RegistrationInput::onPartialResult).
  void partialResult(pare::RegistrationResult partial);
  /// @brief The job ended with a result. The controller is idle again when this is emitted.
  void finished(pare::RegistrationResult result);
  /// @brief The engine threw. The controller is idle again when this is emitted.
  void failed(QString message);

private:
  void onWorkerFinished(const pare::RegistrationResult& result);
  void onWorkerFailed(const QString& message);
  void joinThread();

  std::uint64_t currentJob_ = 0;  ///< number of the job whose signals are relayed
  QThread* thread_ = nullptr;
  RegistrationWorker* worker_ = nullptr;
};

}  // namespace pare::ui
