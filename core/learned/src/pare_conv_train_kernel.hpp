#pragma once
// Private: the PARE-Conv kernel assembly for training, forward and backward as plain CPU loops.
//
// Per query q and neighbour j the assembly computes the responses
//     y_j = S[n_j] − Q_q + E_qj · B_e                  (3 × kernels·h; the S/Q term is optional)
//     z_j = Σ_k γ_jk y_jk,   u_j = z_j / max(|z_j|, 1e-12) per channel,   out_q = mean_j u_j.
// The torch formulation materialises y, z and u for every edge (memory-bound); these kernels
// keep them in per-query scratch and recompute them in the backward, which is
//     du_j = dout/K;  dz_j = (du_j − u_j (u_j·du_j)) / |z_j|  (du_j / 1e-12 when clamped);
//     dγ_jk = <y_jk, dz_j>;  dy_jk = γ_jk dz_j;
//     dS[n_j] += dy_j,  dQ_q −= Σ_j dy_j,  dB_e += Σ_j E_qjᵀ dy_j.

#include <torch/torch.h>

namespace pare::learned {

struct TrainKernelInputs {
  torch::Tensor supportProj;  ///< [Ns, 3, cols] or empty (geometric block)
  torch::Tensor queryProj;    ///< [Nq, 3, cols] or empty
  torch::Tensor edge;         ///< [Nq, K, 3, G] per-edge channels (descriptors or p_ij)
  torch::Tensor edgeBank;     ///< [G, cols]
  torch::Tensor scores;       ///< [Nq, K, kernels]
  torch::Tensor neighbors;    ///< [Nq, K] int64 into supportProj
  int64_t kernels = 4;
};

/// out [Nq, 3, h] (h = cols / kernels). Float or double CPU tensors of one dtype.
torch::Tensor trainKernelForward(const TrainKernelInputs& in);

struct TrainKernelGrads {
  torch::Tensor supportProj, queryProj, edgeBank, scores;  ///< undefined where not applicable
};

/// Gradients of sum(out · gradOut) with respect to the differentiable inputs.
TrainKernelGrads trainKernelBackward(const TrainKernelInputs& in, const torch::Tensor& gradOut);

}  // namespace pare::learned
