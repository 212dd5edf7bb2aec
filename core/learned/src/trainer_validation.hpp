#pragma once
// The trainer's held-out sets: the validation set (whose best TR picks best.pt) and the monitor
// set, each registered with the weights being validated. Private to pare_learned.

#include <pare/io/pairs_file.hpp>
#include <pare/learned/trainer.hpp>
#include <pare/point_cloud.hpp>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "parenet_model.hpp"
#include "trainer_files.hpp"

namespace pare::trainer_detail {

class HeldOutSets {
public:
  /// Reads TrainerConfig::validation and ::monitor (each "" = none), the first
  /// TrainerConfig::validationLimit pairs of each when that is set.
  explicit HeldOutSets(const TrainerConfig& config);

  /// Registers the validation set, then the monitor set (an empty set is skipped), with
  /// @p weights and passes each pass to @p report as it ends. A validation TR above @p state's
  /// best (ties: a lower median RE) becomes the best, and @p weights are saved as best.pt.
  /// @p trained is put back into training mode after each pass.
  void validate(long it, const std::shared_ptr<ParenetModel>& weights, ParenetModel& trained,
                RunState& state, const std::function<void(const TrainerValidation&)>& report);

private:
  /// One pass over @p pairs (no best yet).
  TrainerValidation evaluate(const std::vector<io::PairEntry>& pairs, long it, bool isMonitor,
                             const std::shared_ptr<ParenetModel>& weights, ParenetModel& trained);

  std::filesystem::path outDir_;
  int threads_ = 0;  ///< TrainerConfig::numThreads: the engine must not take more than the run
  std::vector<io::PairEntry> validation_, monitor_;
  std::map<std::filesystem::path, std::shared_ptr<const PointCloud>>
      clouds_;  // read once, kept for the run
};

}  // namespace pare::trainer_detail
