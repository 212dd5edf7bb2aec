#pragma once
// The pare verbs. Each returns the process exit code; UsageError and pare::Error propagate to
// main(), which prints them as one line and exits 2.

#include <string>
#include <vector>

namespace pare::cli {

int runRegister(const std::vector<std::string>& args);
int runEval(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
int runModelInfo(const std::vector<std::string>& args);
int runConvertWeights(const std::vector<std::string>& args);
int runEngines(const std::vector<std::string>& args);
int runSim(const std::vector<std::string>& args);
int runTrain(const std::vector<std::string>& args);

}  // namespace pare::cli
