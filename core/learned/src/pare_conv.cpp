#include "pare_conv.hpp"

#include "pare_conv_kernel.hpp"

#include <pare/error.hpp>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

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
  if (nbr.numel() > 0 && (s.size(0) == 0 || nbr.min().item<int64_t>() < 0 || nbr.max().item<int64_t>() >= s.size(0))) {
    throw InvalidInput("PARE-Conv: neighbor index out of range");
  }
}

/// Reference kernel assembly (spec §3.7/§3.8): for query rows [b, e) of the edge features
/// edgeFeats(b, e) [c, K, 3, Cin] and scores [Nq, K, kernels]: Σ_k γ_k (E B)_k, unit-normalise
/// every vector, mean over neighbours -> [Nq, 3, h]. Chunked over queries.
torch::Tensor poolKernelResponses(const std::function<torch::Tensor(int64_t, int64_t)>& edgeFeats,
                                  const torch::Tensor& scores, const torch::Tensor& bank,
                                  int64_t kernels, int64_t half, int64_t chunk) {
  const int64_t nq = scores.size(0);
  const int64_t k = scores.size(1);
  if (nq == 0) return torch::zeros({0, 3, half}, bank.options());
  std::vector<torch::Tensor> parts;
  for (int64_t b = 0; b < nq; b += chunk) {
    const int64_t e = std::min(nq, b + chunk);
    const torch::Tensor y = torch::matmul(edgeFeats(b, e), bank).view({e - b, k, 3, kernels, half});
    const torch::Tensor z = (y * scores.slice(0, b, e).view({e - b, k, 1, kernels, 1})).sum(3);
    parts.push_back(vnNormalizeCl(z, 0.0).mean(1));  // [c, 3, h]
  }
  return torch::cat(parts, 0);
}

}  // namespace

bool PareConvBase::usesFused() const {
  switch (impl_) {
    case ConvImplementation::Fused: return true;
    case ConvImplementation::Reference: return false;
    case ConvImplementation::Auto: break;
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

torch::Tensor PareConvBlockImpl::forwardCl(const torch::Tensor& queries, const torch::Tensor& support,
                                           const torch::Tensor& neighbors) {
  checkGeometry(queries, support, neighbors);
  torch::Tensor pooled;
  if (usesFused()) {
    torch::NoGradGuard noGrad;
    pooled = fusedPareConvAggregate({queries, support, neighbors, weightbank, {}, {}}, score_net->foldedWeights());
  } else {
    const torch::Tensor g = localDescriptorsCl(queries, support, neighbors);  // [Nq, K, 3, 3]
    const torch::Tensor scores = score_net->scoresCl(g.view({-1, 3, 3})).view({g.size(0), g.size(1), kernels_});
    const auto feats = [&g](int64_t b, int64_t e) { return g.slice(0, b, e); };
    pooled = poolKernelResponses(feats, scores, weightbank, kernels_, half_, queryChunk_);
  }
  return unary->forwardCl(relu->forwardCl(pooled));
}

// ---------------------------------------------------------------------------------------------

PareConvResBlockImpl::PareConvResBlockImpl(int64_t inChannels, int64_t outChannels, bool linearShortcut,
                                           int64_t kernels)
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

torch::Tensor PareConvResBlockImpl::forward(const torch::Tensor& queries, const torch::Tensor& support,
                                            const torch::Tensor& supportFeats, const torch::Tensor& neighbors) {
  return forwardCl(queries, support, supportFeats.transpose(1, 2), neighbors).transpose(1, 2);
}

torch::Tensor PareConvResBlockImpl::forwardCl(const torch::Tensor& queries, const torch::Tensor& support,
                                              const torch::Tensor& supportFeats, const torch::Tensor& neighbors) {
  checkGeometry(queries, support, neighbors);
  if (supportFeats.dim() != 3 || supportFeats.size(0) != support.size(0) || supportFeats.size(1) != 3 ||
      supportFeats.size(2) != in_) {
    throw InvalidInput("PARE-ResBlock: support features must be [Ns, 3, " + std::to_string(in_) + "]");
  }
  // F_j1: feature of the first (nearest) neighbour: the query itself for self tables.
  const torch::Tensor nearest = supportFeats.index_select(0, neighbors.select(1, 0));  // [Nq, 3, D]
  const torch::Tensor pooled = usesFused() ? aggregateFused(queries, support, supportFeats, neighbors, nearest)
                                           : aggregateReference(queries, support, supportFeats, neighbors);
  const torch::Tensor y = unary->forwardCl(relu->forwardCl(pooled));
  return y + (shortcut_proj ? shortcut_proj->forwardCl(nearest) : nearest);
}

torch::Tensor PareConvResBlockImpl::aggregateFused(const torch::Tensor& queries, const torch::Tensor& support,
                                                   const torch::Tensor& feats, const torch::Tensor& neighbors,
                                                   const torch::Tensor& nearest) {
  torch::NoGradGuard noGrad;
  // E B = F_j (B_a + B_b) - F_j1 B_a + p B_p: two GEMMs on points instead of one on edges.
  // (Computing the projections in double changes nothing measurable at the fixtures' outliers,
  // which are conditioning-limited, and doubles the cost; float it is.)
  const torch::Tensor bankA = weightbank.narrow(0, 0, in_);
  const torch::Tensor bankB = weightbank.narrow(0, in_, in_);
  const int64_t cols = kernels_ * half_;
  const torch::Tensor supportProj =
      torch::matmul(feats.reshape({-1, in_}), (bankA + bankB).contiguous()).view({feats.size(0), 3, cols});
  const torch::Tensor queryProj =
      torch::matmul(nearest.reshape({-1, in_}), bankA.contiguous()).view({nearest.size(0), 3, cols});
  return fusedPareConvAggregate({queries, support, neighbors, weightbank.narrow(0, 2 * in_, 1), supportProj, queryProj},
                                score_net->foldedWeights());
}

torch::Tensor PareConvResBlockImpl::aggregateReference(const torch::Tensor& queries, const torch::Tensor& support,
                                                       const torch::Tensor& feats, const torch::Tensor& neighbors) {
  const int64_t nq = neighbors.size(0);
  const int64_t k = neighbors.size(1);
  const torch::Tensor g = localDescriptorsCl(queries, support, neighbors);  // [Nq, K, 3, 3]
  const torch::Tensor scores = score_net->scoresCl(g.view({-1, 3, 3})).view({nq, k, kernels_});
  const auto edgeFeats = [&](int64_t b, int64_t e) {
    const torch::Tensor idx = neighbors.slice(0, b, e);
    const torch::Tensor nb = feats.index_select(0, idx.reshape({-1})).view({e - b, k, 3, in_});
    const torch::Tensor rel = g.slice(0, b, e).select(3, 0).unsqueeze(-1);  // p_ij [c, K, 3, 1]
    return torch::cat({nb - nb.narrow(1, 0, 1), nb, rel}, 3);              // [c, K, 3, 2D+1]
  };
  return poolKernelResponses(edgeFeats, scores, weightbank, kernels_, half_, queryChunk_);
}

}  // namespace pare::learned
