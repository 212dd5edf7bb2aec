#pragma once
// pare-workbench --batch SET --run --report DIR: the engine over every pair of a set, without a
// window, written as DIR/report.csv and DIR/report.html. The per-pair numbers come from the same
// code as `pare eval` (pare::eval::runSetPair).

#include <pare/engines/catalogue.hpp>

#include <QString>

#include <string>

namespace pare::app {

/// Runs engine @p engineName (with @p settings) over @p set (a pairs file or a 3DMatch folder),
/// progress on stderr, and writes the report into @p reportDir (made when absent; each file
/// written whole or not at all). Each pair's result is stored beside the set
/// (eval::BatchCache) as it comes, and a stored result of the same files and setup is used
/// instead of running again (unless @p rerun): a stopped run resumes. Returns the exit code: 0
/// when the set ran (failed pairs are results), 2 with a one-line error when it could not.
int runBatchReport(const QString& set, const std::string& engineName,
                   const EngineSettings& settings, const QString& reportDir, bool rerun);

}  // namespace pare::app
