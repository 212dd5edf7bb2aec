#pragma once
// One training step over several pairs: the workers that train them in parallel, moving each
// pair's gradients and BatchNorm statistics out of its model, combining them, and the moving
// average of the weights. Private to pare_learned.

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "parenet_model.hpp"
#include "trainer_pairs.hpp"

namespace pare::trainer_detail {

/// What one pair of a step leaves in the model it ran on: its gradients (undefined for parameters
/// it did not reach) and the BatchNorm statistics after its forward pass.
struct PairTrace {
  std::vector<torch::Tensor> gradients, buffers;
};

/// Copies @p from's parameters and buffers into @p to (same network, matched by name).
void copyParameters(ParenetModel& to, const ParenetModel& from);
std::vector<torch::Tensor> cloneAll(const std::vector<torch::Tensor>& tensors);
void assignAll(const std::vector<torch::Tensor>& to, const std::vector<torch::Tensor>& from);
/// Moves the model's gradients out (the model is left without any) and copies its buffers.
PairTrace takeTrace(ParenetModel& m);
/// The step's result in the model: the sum of the pairs' gradients, and the mean of the pairs'
/// BatchNorm statistics (one update of the running averages with the step's mean batch
/// statistics; counters from the first pair), each summed in pair order. Consumes the traces:
/// the sums are made in the first pair's tensors.
void combineTraces(ParenetModel& model, std::vector<PairTrace>& traces);
/// ema = decay * ema + (1 - decay) * model for the parameters; the buffers (BatchNorm running
/// statistics, already averages) are copied.
void updateAverage(ParenetModel& ema, const ParenetModel& model, double decay);

/// The workers that train the pairs of one step, one torch thread each: that trains more pairs
/// per second than one pair on every thread, whose intra-op parallelism is poor at these sizes.
/// Worker 0 uses the model itself, the others replicas that get its parameters and buffers
/// before every step: min(accumulate, threads) workers.
class StepWorkers {
public:
  StepWorkers(const ParenetConfig& netConfig, const TrainerConfig& config, int threads);
  [[nodiscard]] int count() const { return workers_; }
  /// Trains one pair per seed (trainOnePair with @p share) and leaves their combined gradients
  /// and BatchNorm statistics in @p model (combineTraces); the outcomes are in seed order.
  std::vector<PairOutcome> train(ParenetModel& model, PairSource& data,
                                 const std::vector<std::uint64_t>& seeds, double share);

private:
  const ParenetConfig& netConfig_;
  const TrainerConfig& config_;
  int threads_;
  int workers_;
  std::vector<std::shared_ptr<ParenetModel>> replicas_;
};

}  // namespace pare::trainer_detail
