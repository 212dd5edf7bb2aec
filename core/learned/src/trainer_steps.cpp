// One training step over several pairs: gradients and statistics combined, weights averaged.
#include "trainer_steps.hpp"

namespace pare::trainer_detail {

std::vector<torch::Tensor> cloneAll(const std::vector<torch::Tensor>& tensors) {
  std::vector<torch::Tensor> out;
  out.reserve(tensors.size());
  for (const torch::Tensor& t : tensors) out.push_back(t.detach().clone());
  return out;
}

void assignAll(const std::vector<torch::Tensor>& to, const std::vector<torch::Tensor>& from) {
  torch::NoGradGuard noGrad;
  for (std::size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
}

PairTrace takeTrace(ParenetModel& m) {
  PairTrace trace;
  for (torch::Tensor& p : m.net->parameters(true)) {
    trace.gradients.push_back(p.grad());
    p.mutable_grad() = torch::Tensor();
  }
  trace.buffers = cloneAll(m.net->buffers(true));
  return trace;
}

void combineTraces(ParenetModel& model, std::vector<PairTrace>& traces) {
  torch::NoGradGuard noGrad;
  auto params = model.net->parameters(true);
  for (std::size_t i = 0; i < params.size(); ++i) {
    torch::Tensor sum;
    for (PairTrace& t : traces) {
      torch::Tensor& g = t.gradients[i];
      if (!g.defined()) continue;
      if (sum.defined()) {
        sum.add_(g);
      } else {
        sum = std::move(g);
      }
    }
    params[i].mutable_grad() = sum;
  }
  auto buffers = model.net->buffers(true);
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    torch::Tensor& sum = traces.front().buffers[i];
    if (buffers[i].is_floating_point()) {
      for (std::size_t k = 1; k < traces.size(); ++k) sum.add_(traces[k].buffers[i]);
      sum.div_(static_cast<double>(traces.size()));
    }
    buffers[i].copy_(sum);
  }
}

void updateAverage(ParenetModel& ema, const ParenetModel& model, double decay) {
  torch::NoGradGuard noGrad;
  const auto a = ema.net->named_parameters(true), b = model.net->named_parameters(true);
  for (const auto& item : b) a[item.key()].mul_(decay).add_(item.value(), 1.0 - decay);
  const auto c = ema.net->named_buffers(true), d = model.net->named_buffers(true);
  for (const auto& item : d) c[item.key()].copy_(item.value());
}

}  // namespace pare::trainer_detail
