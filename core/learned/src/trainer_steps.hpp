#pragma once
// One training step over several pairs: moving each pair's gradients and BatchNorm statistics
// out of its model, combining them, and the moving average of the weights. Private to
// pare_learned.

#include "parenet_model.hpp"

#include <torch/torch.h>

#include <vector>

namespace pare::trainer_detail {

/// What one pair of a step leaves in the model it ran on: its gradients (undefined for parameters
/// it did not reach) and the BatchNorm statistics after its forward pass.
struct PairTrace {
  std::vector<torch::Tensor> gradients, buffers;
};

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

}  // namespace pare::trainer_detail
