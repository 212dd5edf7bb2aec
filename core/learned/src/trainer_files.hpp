#pragma once
// The trainer's run folder: checkpoint file names, the resumable state, the CSV logs.
// Private to pare_learned.

#include <pare/learned/trainer.hpp>

#include <filesystem>
#include <string>

namespace pare::trainer_detail {

struct RunState {
  long iteration = 0;
  double bestTr = -1.0, bestRe = 0.0;
  std::string rng;  ///< std::mt19937_64 text state
  std::string config;
};

std::filesystem::path modelFile(const std::filesystem::path& dir, long it);
std::filesystem::path optimFile(const std::filesystem::path& dir, long it);
std::filesystem::path emaFile(const std::filesystem::path& dir, long it);
void writeState(const std::filesystem::path& dir, const RunState& s);
bool readState(const std::filesystem::path& dir, RunState& s);
/// Keeps the header and rows whose first field (iteration) is <= @p last.
void truncateCsv(const std::filesystem::path& file, long last);
void appendLine(const std::filesystem::path& file, const std::string& header, const std::string& line);
std::string csvIteration(const TrainerIteration& r);
std::string csvValidation(const TrainerValidation& v);
extern const char* const kIterationHeader;
extern const char* const kValidationHeader;

}  // namespace pare::trainer_detail
