#include "pare_conv.hpp"

#include <pare/error.hpp>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "pare_conv_kernel.hpp"
#include "pare_conv_train_kernel.hpp"

namespace pare::learned {

namespace {

/// Kaiming-normal draw on [kernels, channels, h] (fan_in = channels·h, gain √2), stored as the
/// reference weight bank B [channels, kernels·h] with B[c, k·h + o] = W_k[o, c] (spec §3.10).
torch::Tensor initialWeightBank(int64_t channels, int64_t kernels, int64_t half) {
  torch::NoGradGuard noGrad;
  torch::Tensor w = torch::empty({kernels, channels, half});
  torch::nn::init::kaiming_normal_(w);
  return w.permute({1, 0, 2}).reshape({channels, kernels * half}).contiguous();
}

void checkGeometry(const torch::Tensor& q, const torch::Tensor& s, const torch::Tensor& nbr) {
  if (q.dim() != 2 || q.size(1) != 3 || s.dim() != 2 || s.size(1) != 3) {
    throw InvalidInput("PARE-Conv: points must be [N, 3]");
  }
  if (nbr.dim() != 2 || nbr.size(0) != q.size(0) || nbr.size(1) < 1) {
    throw InvalidInput("PARE-Conv: neighbors must be [Nq, K] with Nq = number of queries");
  }
  if (nbr.numel() > 0 &&
      (s.size(0) == 0 || nbr.min().item<int64_t>() < 0 || nbr.max().item<int64_t>() >= s.size(0))) {
    throw InvalidInput("PARE-Conv: neighbor index out of range");
  }
}

/// Kernel responses of query rows [b, e) (spec §3.7/§3.8): E·B = supportProj[idx] − queryProj
/// + edge·edgeBank, [c, K, 3, kernels·h]. The first term is absent when supportProj is empty.
torch::Tensor chunkResponses(const torch::Tensor& supportProj, const torch::Tensor& queryProj,
                             const torch::Tensor& edge, const torch::Tensor& edgeBank,
                             const torch::Tensor& idx) {
  const int64_t c = edge.size(0), k = edge.size(1);
  torch::Tensor y = torch::matmul(edge, edgeBank);  // [c, K, 3, cols]
  if (supportProj.numel() > 0) {
    y = y + supportProj.index_select(0, idx.reshape({-1})).view({c, k, 3, -1}) -
        queryProj.unsqueeze(1);
  }
  return y;
}

/// Weighted by the CorrelationNet scores [c, K, kernels], summed over kernels, every vector
/// unit-normalised, averaged over the K neighbours -> [c, 3, h].
torch::Tensor poolChunk(const torch::Tensor& y, const torch::Tensor& scores, int64_t kernels,
                        int64_t half) {
  const int64_t c = y.size(0), k = y.size(1);
  const torch::Tensor z =
      (y.view({c, k, 3, kernels, half}) * scores.view({c, k, 1, kernels, 1})).sum(3);
  return vnNormalizeCl(z, 0.0).mean(1);
}

/// The reference kernel assembly as one autograd node that keeps only its inputs: the backward
/// recomputes each query chunk's [c, K, 3, kernels·h] intermediates instead of storing them
/// (activation checkpointing). Memory of a training step drops from all chunks of all blocks to
/// one chunk; the cost is one more forward of the assembly.
class CheckpointedPool : public torch::autograd::Function<CheckpointedPool> {
public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx,
                               const torch::Tensor& supportProj, const torch::Tensor& queryProj,
                               const torch::Tensor& edge, const torch::Tensor& edgeBank,
                               const torch::Tensor& scores, const torch::Tensor& idx,
                               int64_t kernels, int64_t half, int64_t chunk) {
    ctx->save_for_backward({supportProj, queryProj, edge, edgeBank, scores, idx});
    ctx->saved_data["kernels"] = kernels;
    ctx->saved_data["half"] = half;
    ctx->saved_data["chunk"] = chunk;
    return run(supportProj, queryProj, edge, edgeBank, scores, idx, kernels, half, chunk);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list gradOutputs) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &supportProj = saved[0], &queryProj = saved[1], &edge = saved[2],
                        &edgeBank = saved[3], &scores = saved[4], &idx = saved[5];
    const int64_t kernels = ctx->saved_data["kernels"].toInt(),
                  half = ctx->saved_data["half"].toInt(), chunk = ctx->saved_data["chunk"].toInt();
    const torch::Tensor gradOut = gradOutputs[0];
    const bool hasSupport = supportProj.numel() > 0;
    torch::Tensor gSupport = hasSupport ? torch::zeros_like(supportProj) : torch::Tensor();
    torch::Tensor gQuery = hasSupport ? torch::zeros_like(queryProj) : torch::Tensor();
    torch::Tensor gBank = torch::zeros_like(edgeBank), gScores = torch::zeros_like(scores);
    const int64_t nq = scores.size(0);
    for (int64_t b = 0; b < nq; b += chunk) {
      const int64_t e = std::min(nq, b + chunk);
      torch::AutoGradMode enable(true);
      const torch::Tensor sp = supportProj.detach().requires_grad_(hasSupport);
      const torch::Tensor qp = queryProj.slice(0, b, e).detach().requires_grad_(hasSupport);
      const torch::Tensor eb = edgeBank.detach().requires_grad_(true);
      const torch::Tensor sc = scores.slice(0, b, e).detach().requires_grad_(true);
      const torch::Tensor out = poolChunk(
          chunkResponses(sp, qp, edge.slice(0, b, e), eb, idx.slice(0, b, e)), sc, kernels, half);
      torch::autograd::variable_list inputs = {eb, sc};
      if (hasSupport) inputs.insert(inputs.end(), {sp, qp});
      const auto g =
          torch::autograd::grad({out}, inputs, {gradOut.slice(0, b, e)}, false, false, true);
      if (g[0].defined()) gBank += g[0];
      if (g[1].defined()) gScores.slice(0, b, e).copy_(g[1]);
      if (hasSupport) {
        if (g[2].defined()) gSupport += g[2];
        if (g[3].defined()) gQuery.slice(0, b, e).copy_(g[3]);
      }
    }
    return {gSupport,        gQuery,          torch::Tensor(), gBank,          gScores,
            torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }

  static torch::Tensor run(const torch::Tensor& supportProj, const torch::Tensor& queryProj,
                           const torch::Tensor& edge, const torch::Tensor& edgeBank,
                           const torch::Tensor& scores, const torch::Tensor& idx, int64_t kernels,
                           int64_t half, int64_t chunk) {
    const int64_t nq = scores.size(0);
    if (nq == 0) return torch::zeros({0, 3, half}, scores.options());
    std::vector<torch::Tensor> parts;
    for (int64_t b = 0; b < nq; b += chunk) {
      const int64_t e = std::min(nq, b + chunk);
      const torch::Tensor y =
          chunkResponses(supportProj, queryProj.numel() ? queryProj.slice(0, b, e) : queryProj,
                         edge.slice(0, b, e), edgeBank, idx.slice(0, b, e));
      parts.push_back(poolChunk(y, scores.slice(0, b, e), kernels, half));
    }
    return torch::cat(parts, 0);
  }
};

/// The same assembly through the training kernels (pare_conv_train_kernel.hpp): no per-edge
/// tensors at all, forward or backward.
class KernelPool : public torch::autograd::Function<KernelPool> {
public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx,
                               const torch::Tensor& supportProj, const torch::Tensor& queryProj,
                               const torch::Tensor& edge, const torch::Tensor& edgeBank,
                               const torch::Tensor& scores, const torch::Tensor& idx,
                               int64_t kernels) {
    ctx->save_for_backward({supportProj, queryProj, edge, edgeBank, scores, idx});
    ctx->saved_data["kernels"] = kernels;
    return trainKernelForward({supportProj, queryProj, edge, edgeBank, scores, idx, kernels});
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list gradOutputs) {
    const auto s = ctx->get_saved_variables();
    const TrainKernelGrads g = trainKernelBackward(
        {s[0], s[1], s[2], s[3], s[4], s[5], ctx->saved_data["kernels"].toInt()}, gradOutputs[0]);
    return {g.supportProj, g.queryProj,     torch::Tensor(), g.edgeBank,
            g.scores,      torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

bool PareConvBase::usesFused() const {
  switch (impl_) {
    case ConvImplementation::Fused:
      return true;
    case ConvImplementation::Reference:
      return false;
    case ConvImplementation::Auto:
      break;
  }
  // The fused kernels are float32 CPU inference code.
  for (const auto& p : parameters()) {
    if (p.scalar_type() != torch::kFloat || !p.device().is_cpu()) return false;
  }
  return !is_training() && !torch::GradMode::is_enabled();
}

// ---------------------------------------------------------------------------------------------

PareConvBlockImpl::PareConvBlockImpl(int64_t outChannels, int64_t kernels)
    : kernels_(kernels), half_(outChannels / 2) {
  weightbank = register_parameter("weightbank", initialWeightBank(3, kernels_, half_));
  score_net = register_module("score_net", CorrelationNet(kernels_));
  relu = register_module("relu", VNLeakyReLU(half_));
  unary = register_module("unary", VNLinearLeakyReLU(half_, outChannels));
}

torch::Tensor PareConvBlockImpl::forward(const torch::Tensor& queries, const torch::Tensor& support,
                                         const torch::Tensor& /*supportFeats*/,
                                         const torch::Tensor& neighbors) {
  return forwardCl(queries, support, neighbors).transpose(1, 2);
}

torch::Tensor PareConvBlockImpl::forwardCl(const torch::Tensor& queries,
                                           const torch::Tensor& support,
                                           const torch::Tensor& neighbors) {
  checkGeometry(queries, support, neighbors);
  torch::Tensor pooled;
  if (usesFused()) {
    torch::NoGradGuard noGrad;
    pooled = fusedPareConvAggregate({queries, support, neighbors, weightbank, {}, {}},
                                    score_net->foldedWeights());
  } else {
    const torch::Tensor g = localDescriptorsCl(queries, support, neighbors);  // [Nq, K, 3, 3]
    const torch::Tensor scores =
        score_net->scoresCl(g.view({-1, 3, 3})).view({g.size(0), g.size(1), kernels_});
    pooled = pooledResponses({}, {}, g, weightbank, scores, neighbors);
  }
  return unary->forwardCl(relu->forwardCl(pooled));
}

// ---------------------------------------------------------------------------------------------

PareConvResBlockImpl::PareConvResBlockImpl(int64_t inChannels, int64_t outChannels,
                                           bool linearShortcut, int64_t kernels)
    : in_(inChannels), out_(outChannels), kernels_(kernels), half_(outChannels / 2) {
  if (!linearShortcut && inChannels != outChannels) {
    throw InvalidInput("PARE-ResBlock: an identity shortcut needs equal input and output widths");
  }
  weightbank = register_parameter("weightbank", initialWeightBank(2 * in_ + 1, kernels_, half_));
  score_net = register_module("score_net", CorrelationNet(kernels_));
  relu = register_module("relu", VNLeakyReLU(half_));
  if (linearShortcut) shortcut_proj = register_module("shortcut_proj", VNLinear(in_, out_));
  unary = register_module("unary", VNLinearLeakyReLU(half_, out_));
}

torch::Tensor PareConvResBlockImpl::forward(const torch::Tensor& queries,
                                            const torch::Tensor& support,
                                            const torch::Tensor& supportFeats,
                                            const torch::Tensor& neighbors) {
  return forwardCl(queries, support, supportFeats.transpose(1, 2), neighbors).transpose(1, 2);
}

torch::Tensor PareConvResBlockImpl::forwardCl(const torch::Tensor& queries,
                                              const torch::Tensor& support,
                                              const torch::Tensor& supportFeats,
                                              const torch::Tensor& neighbors) {
  checkGeometry(queries, support, neighbors);
  if (supportFeats.dim() != 3 || supportFeats.size(0) != support.size(0) ||
      supportFeats.size(1) != 3 || supportFeats.size(2) != in_) {
    throw InvalidInput("PARE-ResBlock: support features must be [Ns, 3, " + std::to_string(in_) +
                       "]");
  }
  // F_j1: feature of the first (nearest) neighbour: the query itself for self tables.
  const torch::Tensor nearest = supportFeats.index_select(0, neighbors.select(1, 0));  // [Nq, 3, D]
  const torch::Tensor pooled =
      usesFused() ? aggregateFused(queries, support, supportFeats, neighbors, nearest)
                  : aggregateReference(queries, support, supportFeats, neighbors);
  const torch::Tensor y = unary->forwardCl(relu->forwardCl(pooled));
  return y + (shortcut_proj ? shortcut_proj->forwardCl(nearest) : nearest);
}

torch::Tensor PareConvResBlockImpl::aggregateFused(const torch::Tensor& queries,
                                                   const torch::Tensor& support,
                                                   const torch::Tensor& feats,
                                                   const torch::Tensor& neighbors,
                                                   const torch::Tensor& nearest) {
  torch::NoGradGuard noGrad;
  // E B = F_j (B_a + B_b) - F_j1 B_a + p B_p: two GEMMs on points instead of one on edges.
  // (Computing the projections in double changes nothing measurable at the fixtures' outliers,
  // which are conditioning-limited, and doubles the cost; float it is.)
  const torch::Tensor bankA = weightbank.narrow(0, 0, in_);
  const torch::Tensor bankB = weightbank.narrow(0, in_, in_);
  const int64_t cols = kernels_ * half_;
  const torch::Tensor supportProj =
      torch::matmul(feats.reshape({-1, in_}), (bankA + bankB).contiguous())
          .view({feats.size(0), 3, cols});
  const torch::Tensor queryProj = torch::matmul(nearest.reshape({-1, in_}), bankA.contiguous())
                                      .view({nearest.size(0), 3, cols});
  return fusedPareConvAggregate(
      {queries, support, neighbors, weightbank.narrow(0, 2 * in_, 1), supportProj, queryProj},
      score_net->foldedWeights());
}

torch::Tensor PareConvResBlockImpl::aggregateReference(const torch::Tensor& queries,
                                                       const torch::Tensor& support,
                                                       const torch::Tensor& feats,
                                                       const torch::Tensor& neighbors) {
  const int64_t nq = neighbors.size(0);
  const int64_t k = neighbors.size(1);
  const torch::Tensor g = localDescriptorsCl(queries, support, neighbors);  // [Nq, K, 3, 3]
  const torch::Tensor scores = score_net->scoresCl(g.view({-1, 3, 3})).view({nq, k, kernels_});
  // The edge features [F_j - F_j1, F_j, p_ij] times the bank, without building them:
  // E B = F_j (B_a + B_b) - F_j1 B_a + p_ij B_p. The two GEMMs run on points (K times fewer rows
  // than edges) and stay differentiable; this is what makes training affordable on a CPU.
  const torch::Tensor bankA = weightbank.narrow(0, 0, in_);
  const torch::Tensor bankB = weightbank.narrow(0, in_, in_);
  const int64_t cols = kernels_ * half_;
  const torch::Tensor supportProj =
      torch::matmul(feats.reshape({-1, in_}), bankA + bankB).view({feats.size(0), 3, cols});
  const torch::Tensor nearest = feats.index_select(0, neighbors.select(1, 0));
  const torch::Tensor queryProj =
      torch::matmul(nearest.reshape({-1, in_}), bankA).view({nq, 3, cols});
  const torch::Tensor rel = g.select(3, 0).unsqueeze(-1);  // p_ij [Nq, K, 3, 1]
  return pooledResponses(supportProj, queryProj, rel, weightbank.narrow(0, 2 * in_, 1), scores,
                         neighbors);
}

torch::Tensor PareConvBase::pooledResponses(const torch::Tensor& supportProj,
                                            const torch::Tensor& queryProj,
                                            const torch::Tensor& edge,
                                            const torch::Tensor& edgeBank,
                                            const torch::Tensor& scores,
                                            const torch::Tensor& neighbors) const {
  const int64_t kernels = scores.size(2), half = edgeBank.size(1) / kernels;
  const torch::Tensor sp =
      supportProj.defined() ? supportProj : torch::empty({0}, scores.options());
  const torch::Tensor qp = queryProj.defined() ? queryProj : torch::empty({0}, scores.options());
  if (torch::GradMode::is_enabled() && impl_ != ConvImplementation::Reference &&
      edge.device().is_cpu()) {
    return KernelPool::apply(sp, qp, edge, edgeBank, scores, neighbors, kernels);
  }
  if (torch::GradMode::is_enabled()) {
    // Reference torch ops (ConvImplementation::Reference), checkpointed: chunks of at most
    // ~16 MB per [c, K, 3, kernels·h] temporary. Below glibc's mmap
    // threshold they are recycled from the heap instead of being mapped and page-faulted in
    // afresh for every operation (that alone cost about half of a training step).
    const int64_t perQuery =
        edge.size(1) * 3 * edgeBank.size(1) * static_cast<int64_t>(sizeof(float));
    const int64_t chunk =
        std::clamp<int64_t>((int64_t(16) << 20) / std::max<int64_t>(perQuery, 1), 8, queryChunk_);
    return CheckpointedPool::apply(sp, qp, edge, edgeBank, scores, neighbors, kernels, half, chunk);
  }
  return CheckpointedPool::run(sp, qp, edge, edgeBank, scores, neighbors, kernels, half,
                               queryChunk_);
}

}  // namespace pare::learned
