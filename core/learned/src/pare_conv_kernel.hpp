#pragma once
// Private: fused CPU kernels of the PARE-Conv blocks (inference only, no autograd).
//
// The reference builds the edge tensor E_ij = [F_j - F_j1; F_j; p_ij] for every (query,
// neighbour) pair and multiplies it by the weight bank B. Because that product is linear in E it
// factors exactly into per-point GEMMs done once per block,
//     E_ij B = F_j (B_a + B_b) - F_j1 B_a + p_ij B_p      (B_a, B_b, B_p = row blocks of B),
// so the per-edge work shrinks to a gather plus a 4-term weighted sum. The kernel below does, per
// query and without materialising any [N, C, 3, K] tensor: descriptors G_ij (spec §3.5), the
// correlation net (§3.6), Z_ij = Σ_k γ_ijk (rows of the support/query projections + G_ij B_geo),
// unit normalisation of every vector and the mean over the neighbours (§3.7, §3.8).

#include <torch/torch.h>

#include "correlation_net.hpp"

namespace pare::learned {

/// Inputs of fusedPareConvAggregate(). All float tensors float32 on the CPU.
struct FusedConvInputs {
  torch::Tensor queries;      ///< [Nq, 3]
  torch::Tensor support;      ///< [Ns, 3]
  torch::Tensor neighbors;    ///< [Nq, K] int64, every entry in [0, Ns)
  torch::Tensor geoBank;      ///< [G, 4h]: weight-bank rows acting on descriptor channels 0..G-1
                              ///<   (G = 3 for the geometric block: p, m, p x m; G = 1 for a
                              ///<   ResBlock: its relative-position row p)
  torch::Tensor supportProj;  ///< optional [Ns, 3, 4h]: F_s (B_a + B_b), channel-last
  torch::Tensor queryProj;    ///< optional [Nq, 3, 4h]: F_j1 B_a (required with supportProj)
};

/// Pooled, normalised kernel responses P [Nq, 3, h] (channel-last) of one conv block.
/// Runs in parallel over queries with at::parallel_for (torch's thread count).
/// @throws pare::InvalidInput on inconsistent shapes or out-of-range neighbour indices.
torch::Tensor fusedPareConvAggregate(const FusedConvInputs& in, const CorrelationWeights& weights);

/// The per-edge correlation-net routine of the kernel on channel-last descriptors [M, 3, 3]
/// -> scores [M, 4] (exposed for tests).
torch::Tensor correlationScoresFused(const torch::Tensor& descriptors,
                                     const CorrelationWeights& weights);

}  // namespace pare::learned
