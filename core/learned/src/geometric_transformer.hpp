#pragma once
// Private: the PARE-Net Geometric Transformer (parenet-spec.md §4.1-§4.4): geometric structure
// embedding (GSE), input projection, 6 layers (self, cross) x 3, output projection, L2 normalise.
// Parameter/buffer keys equal the reference keys without the "transformer." prefix:
//   embedding.embedding.div_term (buffer), embedding.proj_{d,a}, in_proj,
//   transformer.layers.{0..5}.{attention,output}..., out_proj.

#include <pare/learned/parenet_config.hpp>

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "attention.hpp"

namespace pare::learned {

/// How the GSE evaluates max_x (W S(s_x) + b) over its [M, M, 1 + k] scalars.
enum class GseProjection {
  kAuto,       ///< tabulated when autograd is off and the table is cheaper, else exact
  kExact,      ///< sinusoid + one GEMM per row chunk (reference arithmetic, autograd-capable)
  kTabulated,  ///< cubic Hermite tables of s -> W S(s) (inference only; interpolation error
               ///< bounded by 1e-9, below float32 rounding; R is evaluated on the fly)
};

/// Interleaved sinusoidal code S(s)[2i] = sin(s w_i), S(s)[2i+1] = cos(s w_i) (spec §4.1.4).
class SinusoidalEmbeddingImpl : public torch::nn::Module {
public:
  explicit SinusoidalEmbeddingImpl(int64_t dim);
  /// values [...] -> [..., dim] (no gradient: the code is fixed).
  torch::Tensor forward(const torch::Tensor& values) const;
  torch::Tensor divTerm;  ///< buffer "div_term" [dim / 2], w_i = exp(-2i ln(1e4) / dim)
};
TORCH_MODULE(SinusoidalEmbedding);

/// Distance and angle indices of one cloud (spec §4.1.1-3, fixtures README §5.4).
struct GeometricIndices {
  torch::Tensor distance;  ///< [M, M] rho_ij = |n_i - n_j| / sigma_d (expanded formula)
  torch::Tensor angle;     ///< [M, M, k] theta_ijx = angle * 180 / (sigma_a * pi)
};

struct GseTables;  // tabulated projections (interpolation_kernel.hpp)

/// Geometric structure embedding R [M, M, d] of one cloud's nodes.
class GeometricStructureEmbeddingImpl : public torch::nn::Module {
public:
  GeometricStructureEmbeddingImpl(int64_t dim, double sigmaD, double sigmaA, int64_t angleK);
  /// points [M, 3] (M > angleK) -> indices. @throws pare::InvalidInput for too few points.
  [[nodiscard]] GeometricIndices indices(const torch::Tensor& points) const;
  /// r_ij = proj_d(S(rho_ij)) + max_x proj_a(S(theta_ijx)) -> [M, M, d] (materialised).
  torch::Tensor project(const GeometricIndices& idx);
  /// indices + project.
  torch::Tensor forward(const torch::Tensor& points);
  /// Embeddings of several clouds for the attention layers. Tabulated ones share one pair of
  /// tables (cached across calls while the weights are unchanged) and are evaluated on demand,
  /// fused with the attention's positional product (no [M, M, d] tensor is kept); exact ones
  /// are materialised.
  std::vector<std::shared_ptr<const RelativeEmbedding>> embed(
      const std::vector<torch::Tensor>& pointSets);
  void setProjectionMode(GseProjection mode) { mode_ = mode; }
  [[nodiscard]] GseProjection projectionMode() const { return mode_; }

  SinusoidalEmbedding embedding{nullptr};
  torch::nn::Linear projD{nullptr};
  torch::nn::Linear projA{nullptr};

private:
  /// Exact: max over the last axis of proj(S(values)), values [M, N, k] -> [M, N, d] (+ bias).
  torch::Tensor projectMaxExact(const torch::Tensor& values, const torch::nn::Linear& proj);
  torch::Tensor projectExact(const GeometricIndices& idx);
  /// Shared Hermite tables for these clouds, or null when the exact path is required
  /// (autograd, kExact) or cheaper.
  [[nodiscard]] std::shared_ptr<const GseTables> tablesFor(
      const std::vector<GeometricIndices>& clouds) const;

  int64_t dim_;
  double sigmaD_;
  double factorA_;
  int64_t angleK_;
  GseProjection mode_ = GseProjection::kAuto;
  mutable std::mutex cacheMutex_;
  mutable std::shared_ptr<const GseTables>
      cachedTables_;  ///< reused while the weights are unchanged
};
TORCH_MODULE(GeometricStructureEmbedding);

/// Intermediate tensors of one forward pass (parity tests); all [M, .] per cloud.
struct TransformerTrace {
  torch::Tensor refEmbedding, srcEmbedding;         ///< [M, M, h] (materialised for the trace)
  torch::Tensor refInProj, srcInProj;               ///< [M, h]
  std::vector<torch::Tensor> refLayers, srcLayers;  ///< output of each of the 6 layers
  torch::Tensor refOutProj, srcOutProj;             ///< [M, o] before normalisation
};

/// The 6 layers (self, cross, self, cross, self, cross) under the key "layers".
class ConditionalTransformerImpl : public torch::nn::Module {
public:
  ConditionalTransformerImpl(int64_t dim, int64_t numHeads);
  /// Self layers update each cloud with its own embedding; cross layers update ref first, then
  /// src attends to the updated ref (spec §4.4).
  std::pair<torch::Tensor, torch::Tensor> forward(torch::Tensor ref, torch::Tensor src,
                                                  const RelativeEmbedding& refEmbedding,
                                                  const RelativeEmbedding& srcEmbedding,
                                                  TransformerTrace* trace = nullptr);
  torch::nn::ModuleList layers{nullptr};
};
TORCH_MODULE(ConditionalTransformer);

struct TransformerOutput {
  torch::Tensor refFeats;  ///< [M_ref, o] L2-normalised rows
  torch::Tensor srcFeats;  ///< [M_src, o] L2-normalised rows
};

/// The coarse-matching Geometric Transformer (spec §4.4).
class GeometricTransformerImpl : public torch::nn::Module {
public:
  explicit GeometricTransformerImpl(const ParenetConfig& config);
  /// @param refPoints, srcPoints [M, 3] float L3 nodes of each cloud (M > angleK)
  /// @param refFeats, srcFeats [M, inputDim] rows of ri_feats_c of that cloud
  /// @param trace optional intermediates
  /// @throws pare::InvalidInput on bad shapes or fewer than angleK + 1 nodes in a cloud
  TransformerOutput forward(const torch::Tensor& refPoints, const torch::Tensor& srcPoints,
                            const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                            TransformerTrace* trace = nullptr);
  /// GSE evaluation strategy (default kAuto).
  void setProjectionMode(GseProjection mode) { embedding->setProjectionMode(mode); }
  /// Total number of learnable parameters (div_term is a buffer, not counted).
  [[nodiscard]] int64_t parameterCount() const;
  /// Parameters per part, keyed like the state dict: embedding, in_proj, transformer.layers.0..5
  /// (even = self/RPE, odd = cross), out_proj. Sums to parameterCount().
  [[nodiscard]] std::vector<std::pair<std::string, int64_t>> parameterBreakdown() const;

  GeometricStructureEmbedding embedding{nullptr};
  torch::nn::Linear inProj{nullptr};
  ConditionalTransformer transformer{nullptr};
  torch::nn::Linear outProj{nullptr};

private:
  int64_t inputDim_;
};
TORCH_MODULE(GeometricTransformer);

}  // namespace pare::learned
