#include "vn_layers.hpp"

#include <pare/error.hpp>

#include <limits>

#include "vn_kernels.hpp"

namespace pare::learned {

namespace {

torch::nn::Linear linearNoBias(int64_t in, int64_t out) {
  return torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(false));
}

/// Runs a channel-last function on a channel-first tensor ([N, C, 3] or [N, C, 3, K]).
template <typename Fn>
torch::Tensor onChannelFirst(const torch::Tensor& x, Fn&& fn) {
  return swapChannelLayout(fn(swapChannelLayout(x)));
}

/// The fused element-wise kernels serve float32 CPU inference (no autograd graph needed).
bool fusedVn(const torch::Tensor& t) {
  return !torch::GradMode::is_enabled() && t.scalar_type() == torch::kFloat && t.device().is_cpu();
}

/// Their differentiable versions serve float32/float64 CPU tensors with autograd on (training).
bool fusedVnTrain(const torch::Tensor& t) {
  return torch::GradMode::is_enabled() && t.device().is_cpu() &&
         (t.scalar_type() == torch::kFloat || t.scalar_type() == torch::kDouble);
}

}  // namespace

torch::Tensor swapChannelLayout(const torch::Tensor& x) {
  if (x.dim() == 3) return x.transpose(1, 2);
  if (x.dim() == 4) return x.permute({0, 3, 2, 1});
  throw InvalidInput("VN tensor must be 3-D [N, C, 3] or 4-D [N, C, 3, K]");
}

torch::Tensor vnLinearCl(const torch::Tensor& x, const torch::Tensor& weight) {
  // A contiguous [Cin, Cout] operand: OpenBLAS was several times slower on the transposed view
  // for the narrow (Cin = 32) maps of the first stage.
  return torch::matmul(x, weight.t().contiguous());
}

torch::Tensor vnLeakyCl(const torch::Tensor& x, const torch::Tensor& d, double slope) {
  if (fusedVn(x) && fusedVn(d)) return vnLeakyFused(x, d, slope);
  if (fusedVnTrain(x) && d.scalar_type() == x.scalar_type() && d.device().is_cpu())
    return vnLeakyTrain(x, d, slope);
  return vnLeakyReference(x, d, slope);
}

torch::Tensor vnLeakyReference(const torch::Tensor& x, const torch::Tensor& d, double slope) {
  const torch::Tensor dot = (x * d).sum(-2, /*keepdim=*/true);
  const torch::Tensor dNormSq = (d * d).sum(-2, /*keepdim=*/true);
  const torch::Tensor projected = x - (dot / (dNormSq + kVnEps)) * d;
  return slope * x + (1.0 - slope) * torch::where(dot >= 0, x, projected);
}

torch::Tensor vnNormCl(const torch::Tensor& x) {
  const torch::Tensor sq =
      x.select(-2, 0).square() + x.select(-2, 1).square() + x.select(-2, 2).square();
  return sq.clamp_min(std::numeric_limits<float>::min()).sqrt();
}

torch::Tensor vnNormalizeCl(const torch::Tensor& x, double addEps) {
  const torch::Tensor p = addEps != 0.0 ? x + addEps : x;
  return p / vnNormCl(p).unsqueeze(-2).clamp_min(kNormalizeEps);
}

// ---------------------------------------------------------------------------------------------

VNLinearImpl::VNLinearImpl(int64_t inChannels, int64_t outChannels)
    : map_to_feat(register_module("map_to_feat", linearNoBias(inChannels, outChannels))) {}

torch::Tensor VNLinearImpl::forward(const torch::Tensor& x) {
  return onChannelFirst(x, [this](const torch::Tensor& t) { return forwardCl(t); });
}

torch::Tensor VNLinearImpl::forwardCl(const torch::Tensor& x) {
  return vnLinearCl(x, map_to_feat->weight);
}

VNLeakyReLUImpl::VNLeakyReLUImpl(int64_t channels)
    : map_to_dir(register_module("map_to_dir", linearNoBias(channels, channels))) {}

torch::Tensor VNLeakyReLUImpl::forward(const torch::Tensor& x) {
  return onChannelFirst(x, [this](const torch::Tensor& t) { return forwardCl(t); });
}

torch::Tensor VNLeakyReLUImpl::forwardCl(const torch::Tensor& x) {
  return vnLeakyCl(x, vnLinearCl(x, map_to_dir->weight));
}

VNLinearLeakyReLUImpl::VNLinearLeakyReLUImpl(int64_t inChannels, int64_t outChannels)
    : map_to_feat(register_module("map_to_feat", linearNoBias(inChannels, outChannels))),
      map_to_dir(register_module("map_to_dir", linearNoBias(inChannels, outChannels))) {}

torch::Tensor VNLinearLeakyReLUImpl::forward(const torch::Tensor& x) {
  return onChannelFirst(x, [this](const torch::Tensor& t) { return forwardCl(t); });
}

torch::Tensor VNLinearLeakyReLUImpl::forwardCl(const torch::Tensor& x) {
  // One GEMM for both maps: columns [0, C) are the features, [C, 2C) the directions.
  return tailCl(vnLinearCl(x, stackedWeight()));
}

torch::Tensor VNLinearLeakyReLUImpl::forwardUpsampledCl(const torch::Tensor& coarse,
                                                        const torch::Tensor& index,
                                                        const torch::Tensor& skip) {
  const int64_t ca = coarse.size(-1);
  const int64_t cb = skip.size(-1);
  const torch::Tensor w = stackedWeight();
  if (ca + cb != w.size(1))
    throw InvalidInput("VN block: concatenated widths do not match the weights");
  const torch::Tensor coarseProj = vnLinearCl(coarse, w.narrow(1, 0, ca));  // [Nc, 3, 2C]
  const torch::Tensor skipProj = vnLinearCl(skip, w.narrow(1, ca, cb));     // [N, 3, 2C]
  if (fusedVn(skipProj)) return vnBlockTailFused(skipProj, kVnSlope, coarseProj, index);
  return tailCl(coarseProj.index_select(0, index) + skipProj);
}

torch::Tensor VNLinearLeakyReLUImpl::stackedWeight() const {
  return torch::cat({map_to_feat->weight, map_to_dir->weight}, 0);
}

torch::Tensor VNLinearLeakyReLUImpl::tailCl(const torch::Tensor& both) {
  if (fusedVn(both)) return vnBlockTailFused(both, kVnSlope);
  if (fusedVnTrain(both)) return vnBlockTailTrain(both, kVnSlope);
  return vnBlockTailReference(both);
}

torch::Tensor vnBlockTailReference(const torch::Tensor& both, double slope) {
  const int64_t c = both.size(-1) / 2;
  const torch::Tensor p = vnNormalizeCl(both.narrow(-1, 0, c), kVnEps);
  return vnLeakyReference(p, both.narrow(-1, c, c), slope);
}

VNStdFeatureImpl::VNStdFeatureImpl(int64_t channels)
    : vn1(register_module("vn1", VNLinearLeakyReLU(channels, channels / 2))),
      vn2(register_module("vn2", VNLinearLeakyReLU(channels / 2, channels / 4))),
      vn_lin(register_module("vn_lin", linearNoBias(channels / 4, 2))) {}

VnStdResult VNStdFeatureImpl::forward(const torch::Tensor& x) {
  if (x.dim() != 3) throw InvalidInput("VNStdFeature expects [N, C, 3]");
  return forwardCl(x.transpose(1, 2));
}

VnStdResult VNStdFeatureImpl::forwardCl(const torch::Tensor& x) {
  if (x.dim() != 3 || x.size(1) != 3)
    throw InvalidInput("VNStdFeature expects channel-last [N, 3, C]");
  const torch::Tensor v =
      vnLinearCl(vn2->forwardCl(vn1->forwardCl(x)), vn_lin->weight);  // [N, 3, 2]
  // Gram-Schmidt with the reference epsilons (EPS inside the sum per component, then + EPS).
  const torch::Tensor v1 = v.select(2, 0);
  const torch::Tensor u1 = v1 / (torch::sqrt((v1 * v1 + kVnEps).sum(1, true)) + kVnEps);
  torch::Tensor v2 = v.select(2, 1);
  v2 = v2 - (v2 * u1).sum(1, true) * u1;
  const torch::Tensor u2 = v2 / (torch::sqrt((v2 * v2 + kVnEps).sum(1, true)) + kVnEps);
  const torch::Tensor u3 = torch::cross(u1, u2, /*dim=*/1);
  VnStdResult r;
  r.frame = torch::stack({u1, u2, u3}, 2);  // [N, xyz, k]
  // xStd[n, c, k] = sum_i x[n, i, c] frame[n, i, k], as three broadcast products: torch's bmm
  // runs a loop over the N tiny 3x3 products (and twice more in its backward).
  torch::Tensor xStd = x.select(1, 0).unsqueeze(2) * r.frame.select(1, 0).unsqueeze(1);
  xStd = xStd + x.select(1, 1).unsqueeze(2) * r.frame.select(1, 1).unsqueeze(1);
  r.xStd = xStd + x.select(1, 2).unsqueeze(2) * r.frame.select(1, 2).unsqueeze(1);  // [N, C, 3]
  return r;
}

int64_t countParameters(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters(/*recurse=*/true)) n += p.numel();
  return n;
}

}  // namespace pare::learned
