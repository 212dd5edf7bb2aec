#pragma once
/// @file progress.hpp
/// @brief Progress reporting and cancellation contract of long-running core functions.

#include <functional>
#include <memory>
#include <string>

namespace pare {

/// @brief Called with the overall fraction done in [0, 1] and the current stage name.
///        Returning false asks the callee to stop: it then returns promptly with a Cancelled
///        status. Called on the calling thread, at most about 100 times per call.
using ProgressFn = std::function<bool(float fraction, const std::string& stage)>;

/// @brief Helper for implementers: maps stage-local fractions onto a [begin, end) slice of the
///        overall range, throttles calls, and remembers a cancel request.
class ProgressScope {
public:
  /// The callback is copied once and shared by all sub-scopes, so a temporary is fine here.
  ProgressScope(const ProgressFn& fn, float begin = 0.0f, float end = 1.0f)
      : fn_(std::make_shared<const ProgressFn>(fn)), begin_(begin), end_(end) {}

  /// @brief Reports @p local in [0,1] of this scope; returns false once cancel was requested.
  bool report(float local, const std::string& stage);
  /// @brief A sub-scope covering [a, b] of this scope (local fractions).
  [[nodiscard]] ProgressScope sub(float a, float b) const;
  [[nodiscard]] bool cancelled() const noexcept { return *cancelled_; }

private:
  ProgressScope(std::shared_ptr<const ProgressFn> fn, float begin, float end,
                std::shared_ptr<bool> cancelled, std::shared_ptr<float> last)
      : fn_(std::move(fn)),
        begin_(begin),
        end_(end),
        cancelled_(std::move(cancelled)),
        last_(std::move(last)) {}
  std::shared_ptr<const ProgressFn> fn_;
  float begin_;
  float end_;
  std::shared_ptr<bool> cancelled_ = std::make_shared<bool>(false);
  std::shared_ptr<float> last_ = std::make_shared<float>(-1.0f);
};

}  // namespace pare
