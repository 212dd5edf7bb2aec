#include <pare/error.hpp>
#include <pare/widgets/registration_worker.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

namespace pare::ui {

RegistrationWorker::RegistrationWorker(std::shared_ptr<const Engine> engine,
                                       RegistrationInput input)
    : engine_(std::move(engine)), input_(std::move(input)) {}

void RegistrationWorker::run() {
  try {
    if (!engine_) {
      throw InvalidInput("no registration engine was given");
    }
    const ProgressFn progress = [this](float fraction, const std::string& stage) {
      return onProgress(fraction, stage);
    };
    RegistrationInput input = input_;
    input.onPartialResult = [this](const RegistrationResult& partial) {
      if (!cancelRequested_) Q_EMIT partialResult(partial);
    };
    Q_EMIT finished(engine_->run(input, progress));
  } catch (const std::exception& error) {
    Q_EMIT failed(QString::fromUtf8(error.what()));
  } catch (...) {
    Q_EMIT failed(QStringLiteral("unknown error in the registration engine"));
  }
}

bool RegistrationWorker::onProgress(float fraction, const std::string& stage) {
  const float clamped = std::isfinite(fraction) ? std::clamp(fraction, 0.0f, 1.0f) : 0.0f;
  const int percent = static_cast<int>(std::lround(clamped * 100.0f));
  if (percent != lastPercent_ || stage != lastStage_) {
    lastPercent_ = percent;
    lastStage_ = stage;
    Q_EMIT progressed(percent, QString::fromStdString(stage));
  }
  return !cancelRequested_;
}

}  // namespace pare::ui
