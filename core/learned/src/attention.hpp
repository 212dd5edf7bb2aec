#pragma once
// Private: attention layers of the PARE-Net Geometric Transformer (parenet-spec.md §4.2, §4.3).
// Module and parameter names equal the reference state-dict keys (fixtures README §5.4):
//   <layer>.attention.attention.{proj_q, proj_q1, proj_k, proj_v, proj_p}   (q1/p: RPE layers only)
//   <layer>.attention.{linear, norm}, <layer>.output.{expand, squeeze, norm}
// Tensors have no batch axis: features [M, d], geometric embeddings [M, M, d].

#include <torch/torch.h>

#include <algorithm>
#include <cstdint>
#include <utility>

namespace pare::learned {

/// Source of the rows of a relative (geometric) embedding R [M, N, d] for RPE attention. Lets
/// the embedding be evaluated block by block instead of materialising M * N * d floats.
class RelativeEmbedding {
public:
  virtual ~RelativeEmbedding() = default;
  [[nodiscard]] virtual int64_t rows() const = 0;       ///< M
  [[nodiscard]] virtual int64_t cols() const = 0;       ///< N
  [[nodiscard]] virtual int64_t chunkRows() const = 0;  ///< preferred block height
  /// R[begin:end] as [end - begin, N, d]. May alias a buffer that the next call overwrites.
  [[nodiscard]] virtual torch::Tensor block(int64_t begin, int64_t end) const = 0;
  /// out[n, h, m] = sum_j queries[n, h, j] R[n, m, j] for queries [M, H, d] -> [M, H, N].
  /// The default multiplies blocks (autograd-capable when the blocks are).
  [[nodiscard]] virtual torch::Tensor contract(const torch::Tensor& queries) const;
};

/// A relative embedding held as one tensor [M, N, d] (autograd-capable).
class MaterialisedEmbedding final : public RelativeEmbedding {
public:
  explicit MaterialisedEmbedding(torch::Tensor full) : full_(std::move(full)) {}
  [[nodiscard]] int64_t rows() const override { return full_.size(0); }
  [[nodiscard]] int64_t cols() const override { return full_.size(1); }
  [[nodiscard]] int64_t chunkRows() const override { return std::max<int64_t>(1, full_.size(0)); }
  [[nodiscard]] torch::Tensor block(int64_t begin, int64_t end) const override {
    return full_.slice(0, begin, end);
  }

private:
  torch::Tensor full_;
};

/// Multi-head attention (H heads split head-major: channel = head * c + i, c = d / H). With
/// `relative`, the score gets the geometric term of §4.2: (q.k + q1.p) / sqrt(c), p = proj_p(R).
/// The positional projection is folded exactly (spec §4.2 "optional exact speed-up"):
/// q1_h . (W_p,h r + b_p,h) = (W_p,h^T q1_h) . r + q1_h . b_p,h, so p [M, M, d] is never formed.
class MultiHeadAttentionImpl : public torch::nn::Module {
public:
  MultiHeadAttentionImpl(int64_t dim, int64_t numHeads, bool relative);

  /// @param x queries [M, d]; @param memory keys/values [N, d] (x itself for self attention)
  /// @param embedding geometric embedding [M, N, d] (relative layers only, else nullptr)
  /// @param weightsOut if set, receives the softmax weights [H, M, N]
  /// @return concatenated head outputs [M, d] (before the layer's output linear)
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& memory,
                        const RelativeEmbedding* embedding, torch::Tensor* weightsOut = nullptr);

  torch::nn::Linear projQ{nullptr}, projQ1{nullptr}, projK{nullptr}, projV{nullptr}, projP{nullptr};

private:
  /// (q1 . p) scores [H, M, N] via the folded projection.
  torch::Tensor positionalScores(const torch::Tensor& x, const RelativeEmbedding& embedding);

  int64_t dim_;
  int64_t numHeads_;
  bool relative_;
};
TORCH_MODULE(MultiHeadAttention);

/// Attention + output linear + residual + LayerNorm (post-norm).
class AttentionLayerImpl : public torch::nn::Module {
public:
  AttentionLayerImpl(int64_t dim, int64_t numHeads, bool relative);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& memory,
                        const RelativeEmbedding* embedding, torch::Tensor* weightsOut = nullptr);

  MultiHeadAttention attention{nullptr};
  torch::nn::Linear linear{nullptr};
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(AttentionLayer);

/// Feed-forward block: LayerNorm(x + squeeze(ReLU(expand(x)))), expand d -> 2d.
class AttentionOutputImpl : public torch::nn::Module {
public:
  explicit AttentionOutputImpl(int64_t dim);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::Linear expand{nullptr};
  torch::nn::Linear squeeze{nullptr};
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(AttentionOutput);

/// One transformer layer: `relative` = RPE self-attention layer (§4.2), else vanilla (§4.3).
class TransformerLayerImpl : public torch::nn::Module {
public:
  TransformerLayerImpl(int64_t dim, int64_t numHeads, bool relative);
  /// Self layers: memory = x and the cloud's embedding. Cross layers: memory = other cloud,
  /// no embedding. @param weightsOut optional softmax weights [H, M, N].
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& memory,
                        const RelativeEmbedding* embedding = nullptr,
                        torch::Tensor* weightsOut = nullptr);
  /// Same with a materialised embedding [M, M, d] (undefined for cross layers).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& memory,
                        const torch::Tensor& embedding, torch::Tensor* weightsOut = nullptr);
  [[nodiscard]] bool relative() const { return relative_; }

  AttentionLayer attention{nullptr};
  AttentionOutput output{nullptr};

private:
  bool relative_;
};
TORCH_MODULE(TransformerLayer);

}  // namespace pare::learned
