#pragma once
/// @file registration_worker.hpp
/// @brief Runs one registration job off the GUI thread.

#include <pare/registration/engine.hpp>
#include <pare/registration/result.hpp>

#include <QMetaType>
#include <QObject>
#include <QString>

#include <atomic>
#include <memory>

namespace pare::ui {

/// @brief One worker per job, moved to a QThread by its owner (see RegistrationController).
///        It reaches the GUI only through signals and never touches a QWidget or a VTK object.
class RegistrationWorker final : public QObject {
  Q_OBJECT

public:
  RegistrationWorker(std::shared_ptr<const Engine> engine, RegistrationInput input);

  /// @brief Thread-safe on purpose: the GUI thread calls it while run() is busy; the engine sees
  ///        it through its progress callback and returns Cancelled.
  void requestCancel() noexcept { cancelRequested_ = true; }
  [[nodiscard]] bool cancelRequested() const noexcept { return cancelRequested_; }

public Q_SLOTS:
  /// @brief Runs the engine once; emits finished() or failed(), never both.
  void run();

Q_SIGNALS:
  /// @brief Whole-percent progress in [0, 100] and the engine's stage name; emitted only when
  ///        either changes.
  void progressed(int percent, QString stage);
  void finished(pare::RegistrationResult result);
  /// @brief What the engine has so far (superpoints, matches), before finished().
  void partialResult(pare::RegistrationResult partial);
  /// @brief The engine threw: the exception's message.
  void failed(QString message);

private:
  bool onProgress(float fraction, const std::string& stage);

  std::shared_ptr<const Engine> engine_;
  RegistrationInput input_;
  std::atomic<bool> cancelRequested_{false};
  int lastPercent_ = -1;
  std::string lastStage_;
};

}  // namespace pare::ui

Q_DECLARE_METATYPE(pare::RegistrationResult)
