#pragma once
// Private: appends per-stage wall times to a RegistrationResult.

#include <pare/registration/result.hpp>

#include <chrono>
#include <string>

namespace pare::detail {

class StageTimer {
public:
  explicit StageTimer(RegistrationResult& result) : result_(result) {}
  /// Records the time since construction or the previous stop() under @p stage.
  void stop(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    result_.timings.push_back({stage, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

private:
  RegistrationResult& result_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace pare::detail
