#pragma once
// The trainer's resumable state: how a run starts or resumes, and its checkpoints. Private to
// pare_learned.

#include <pare/learned/trainer.hpp>

#include <torch/torch.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>

#include "parenet_model.hpp"
#include "trainer_files.hpp"

namespace pare::trainer_detail {

using Say = std::function<void(const std::string&)>;

/// What a run carries from step to step and over a resume: the weights, Adam's state, the
/// run's generator, the weight average and checkpoint.state's fields.
class TrainingState {
public:
  /// A new run (seeded weights, or TrainerConfig::initWeights), or the run in
  /// TrainerConfig::outDir resumed from its checkpoint, with @p log cut back to it. The weight
  /// average comes from the checkpoint when it has one, else from the weights the run starts with.
  /// @throws pare::InvalidInput when the checkpoint is of another configuration.
  TrainingState(const TrainerConfig& config, const ParenetConfig& netConfig, const RunLog& log,
                const Say& say);

  /// checkpoint-it.pt, .optim (and .ema.pt) and checkpoint.state; the previous checkpoint's
  /// files are removed once the state names the new one.
  void saveCheckpoint(long it);
  /// last.pt, and ema.pt with the weight average.
  void saveFinal() const;
  /// The weights validation measures (and best.pt keeps): the average when there is one.
  [[nodiscard]] const std::shared_ptr<ParenetModel>& validated() const {
    return average ? average : model;
  }

  std::shared_ptr<ParenetModel> model;
  torch::optim::Adam optimizer;
  std::mt19937_64 rng;
  RunState state;
  std::shared_ptr<ParenetModel> average;  ///< TrainerConfig::emaDecay > 0 only

private:
  std::filesystem::path outDir_;
  Say say_;
};

}  // namespace pare::trainer_detail
