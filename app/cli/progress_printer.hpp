#pragma once
// Progress lines on stderr for long runs (only when stderr is a terminal or --progress is set).

#include <pare/progress.hpp>

#include <string>

namespace pare::cli {

/// A ProgressFn printing "<prefix> <stage> NN%" on stderr, rewriting the line on a terminal.
/// Returns a no-op function when @p enabled is false.
[[nodiscard]] ProgressFn stderrProgress(const std::string& prefix, bool enabled);
/// Ends the current progress line (if any).
void endProgressLine(bool enabled);

}  // namespace pare::cli
