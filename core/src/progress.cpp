#include <pare/progress.hpp>

#include <algorithm>

namespace pare {

bool ProgressScope::report(float local, const std::string& stage) {
  if (*cancelled_) return false;
  if (!*fn_) return true;
  const float overall = begin_ + (end_ - begin_) * std::clamp(local, 0.0f, 1.0f);
  // Throttle: at most ~100 calls over [0, 1], but always pass stage starts and ends.
  if (overall - *last_ < 0.01f && local > 0.0f && local < 1.0f) return true;
  *last_ = overall;
  if (!(*fn_)(overall, stage)) *cancelled_ = true;
  return !*cancelled_;
}

ProgressScope ProgressScope::sub(float a, float b) const {
  const float span = end_ - begin_;
  return ProgressScope(fn_, begin_ + span * a, begin_ + span * b, cancelled_, last_);
}

}  // namespace pare
