#pragma once
// pare-workbench --batch SET [--engine A[,B]] --run --report DIR: one or two engines over every
// pair of a set, without a window, written by ui::writeBatchReport() (the window's report). The
// per-pair numbers come from the same code as `pare eval` (pare::eval::runSetPair).

#include <pare/engines/catalogue.hpp>

#include <QString>

#include <string>
#include <vector>

namespace pare::app {

/// Runs each of @p engineNames (one or two, with @p settings; "" = the default) over @p set (a
/// pairs file or a 3DMatch folder), progress on stderr, and writes the report into @p reportDir
/// (made when absent; each file written whole or not at all). Each pair's result is stored beside
/// the set (eval::BatchCache) as it comes, and a stored result of the same files and setup is used
/// instead of running again (unless @p rerun): a stopped run resumes. Returns the exit code: 0
/// when the set ran (failed pairs are results), 2 with a one-line error when it could not.
int runBatchReport(const QString& set, const std::vector<std::string>& engineNames,
                   const EngineSettings& settings, const QString& reportDir, bool rerun);

}  // namespace pare::app
