// One training step over several pairs: the pairs trained in parallel, their gradients and
// statistics combined, weights averaged.
#include "trainer_steps.hpp"

#include <pare/learned/parenet.hpp>

#include <algorithm>
#include <atomic>
#include <exception>
#include <numeric>
#include <thread>

namespace pare::trainer_detail {

void copyParameters(ParenetModel& to, const ParenetModel& from) {
  torch::NoGradGuard noGrad;
  const auto a = to.net->named_parameters(true), b = from.net->named_parameters(true);
  for (const auto& item : b) a[item.key()].copy_(item.value());
  const auto c = to.net->named_buffers(true), d = from.net->named_buffers(true);
  for (const auto& item : d) c[item.key()].copy_(item.value());
}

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

StepWorkers::StepWorkers(const ParenetConfig& netConfig, const TrainerConfig& config, int threads)
    : netConfig_(netConfig),
      config_(config),
      threads_(threads),
      workers_(std::max(1, std::min(config.accumulate, threads))) {
  for (int w = 1; w < workers_; ++w) {
    replicas_.push_back(makeParenetModel(netConfig, config.seed));
    replicas_.back()->net->train();
  }
}

std::vector<PairOutcome> StepWorkers::train(ParenetModel& model, PairSource& data,
                                            const std::vector<std::uint64_t>& seeds, double share) {
  const auto pairs = static_cast<int>(seeds.size());
  std::vector<PairOutcome> outcomes(seeds.size());
  // The workers take the step's pairs in turn as they become free (pairs differ in size by 2x
  // and more, so a fixed split leaves one core idle). What a pair leaves behind does not depend
  // on the worker or on the order: each pair starts from the step's BatchNorm statistics, and
  // its gradients and statistics are kept apart and combined in pair order afterwards.
  std::vector<PairTrace> traces(seeds.size());
  const std::vector<torch::Tensor> stepBuffers = cloneAll(model.net->buffers(true));
  // Largest first (by file size): the step waits for its last pair, and a large pair started
  // last leaves the other worker idle for its whole length.
  std::vector<std::size_t> order(seeds.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (workers_ > 1) {
    std::vector<std::uintmax_t> cost(seeds.size());
    for (std::size_t k = 0; k < seeds.size(); ++k) cost[k] = data.expectedCost(seeds[k]);
    std::stable_sort(order.begin(), order.end(),
                     [&cost](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  }
  std::atomic<int> nextPair{0};
  const auto work = [&](int w) {
    ParenetModel& m = w == 0 ? model : *replicas_[static_cast<std::size_t>(w - 1)];
    for (int k = nextPair++; k < pairs; k = nextPair++) {
      const std::size_t at = order[static_cast<std::size_t>(k)];
      assignAll(m.net->buffers(true), stepBuffers);
      outcomes[at] = trainOnePair(m, data, seeds[at], netConfig_, config_, share);
      traces[at] = takeTrace(m);
    }
  };
  for (auto& r : replicas_) copyParameters(*r, model);
  if (workers_ == 1) {
    work(0);
  } else {
    configureTorchThreads(1);
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers_));
    std::vector<std::thread> pool;
    for (int w = 0; w < workers_; ++w) {
      pool.emplace_back([&, w] {
        try {
          configureTorchThreads(1);  // OpenMP's thread count is per calling thread
          work(w);
        } catch (...) {
          errors[static_cast<std::size_t>(w)] = std::current_exception();
        }
      });
    }
    for (auto& t : pool) t.join();
    configureTorchThreads(threads_);  // validation and inference use all threads
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  }
  combineTraces(model, traces);
  return outcomes;
}

}  // namespace pare::trainer_detail
