#include "progress_printer.hpp"

#include <cstdio>
#include <unistd.h>

namespace pare::cli {

ProgressFn stderrProgress(const std::string& prefix, bool enabled) {
  if (!enabled) return {};
  const bool tty = isatty(STDERR_FILENO) != 0;
  return [prefix, tty, lastPercent = -10, lastStage = std::string()](
             float fraction, const std::string& stage) mutable {
    const int percent = static_cast<int>(fraction * 100.0f);
    // On a terminal rewrite one line; in a log print only stage changes and every 25 %.
    if (!tty && stage == lastStage && percent - lastPercent < 25) return true;
    lastPercent = percent;
    lastStage = stage;
    std::fprintf(stderr, tty ? "\r\033[K%s %s %3d%%" : "%s %s %d%%\n", prefix.c_str(),
                 stage.c_str(), percent);
    std::fflush(stderr);
    return true;
  };
}

void endProgressLine(bool enabled) {
  if (enabled && isatty(STDERR_FILENO) != 0) std::fprintf(stderr, "\r\033[K");
}

}  // namespace pare::cli
