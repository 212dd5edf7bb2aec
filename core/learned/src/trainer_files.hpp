#pragma once
// The trainer's run folder: checkpoint file names, the resumable state, the CSV logs.
// Private to pare_learned.

#include <pare/learned/trainer.hpp>

#include <filesystem>
#include <string>
#include <utility>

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

/// A run folder's CSV logs: log.csv (one row per iteration), validation.csv and monitor.csv (one
/// row per pass over the validation or monitor set).
class RunLog {
public:
  explicit RunLog(std::filesystem::path dir) : dir_(std::move(dir)) {}
  /// Drops the rows after iteration @p last from every log (a resumed run rewrites them).
  void truncate(long last) const;
  void append(const TrainerIteration& row) const;
  void append(const TrainerValidation& v) const;

private:
  std::filesystem::path dir_;
};

}  // namespace pare::trainer_detail
