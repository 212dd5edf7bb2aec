#include "attention.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pare::learned {

MultiHeadAttentionImpl::MultiHeadAttentionImpl(int64_t dim, int64_t numHeads, bool relative)
    : dim_(dim), numHeads_(numHeads), relative_(relative) {
  TORCH_CHECK(numHeads > 0 && dim % numHeads == 0, "attention: dim ", dim,
              " is not a multiple of the head count ", numHeads);
  // Declaration order Q, Q', K, V, P (spec §9: order of a converted checkpoint).
  projQ = register_module("proj_q", torch::nn::Linear(dim, dim));
  if (relative_) projQ1 = register_module("proj_q1", torch::nn::Linear(dim, dim));
  projK = register_module("proj_k", torch::nn::Linear(dim, dim));
  projV = register_module("proj_v", torch::nn::Linear(dim, dim));
  if (relative_) projP = register_module("proj_p", torch::nn::Linear(dim, dim));
}

torch::Tensor RelativeEmbedding::contract(const torch::Tensor& queries) const {
  const int64_t m = rows();
  const int64_t chunk = std::max<int64_t>(1, chunkRows());
  const auto fetch = [&](int64_t n0, int64_t n1) {
    const torch::Tensor block = this->block(n0, n1);
    TORCH_CHECK(block.dim() == 3 && block.size(0) == n1 - n0 && block.size(2) == queries.size(2),
                "relative embedding: blocks must be [rows, N, d]");
    return block.transpose(1, 2);  // [rows, d, N]
  };
  if (chunk >= m) return torch::bmm(queries, fetch(0, m));
  std::vector<torch::Tensor> parts;  // autograd path
  torch::Tensor out;                 // inference path: written block by block, no concatenation
  if (!torch::GradMode::is_enabled())
    out = torch::empty({m, queries.size(1), cols()}, queries.options());
  for (int64_t n0 = 0; n0 < m; n0 += chunk) {
    const int64_t n1 = std::min(m, n0 + chunk);
    const torch::Tensor blockT = fetch(n0, n1);
    if (out.defined()) {
      torch::Tensor target = out.slice(0, n0, n1);
      torch::bmm_out(target, queries.slice(0, n0, n1), blockT);
    } else {
      parts.push_back(torch::bmm(queries.slice(0, n0, n1), blockT));
    }
  }
  return out.defined() ? out : torch::cat(parts, 0);
}

torch::Tensor MultiHeadAttentionImpl::positionalScores(const torch::Tensor& x,
                                                       const RelativeEmbedding& embedding) {
  const int64_t m = x.size(0);
  const int64_t c = dim_ / numHeads_;
  TORCH_CHECK(embedding.rows() == m, "attention: embedding has ", embedding.rows(), " rows for ", m,
              " queries");
  const torch::Tensor q1 = projQ1->forward(x).view({m, numHeads_, c}).transpose(0, 1);  // [H,M,c]
  const torch::Tensor wp = projP->weight.view({numHeads_, c, dim_});                    // [H,c,d]
  const torch::Tensor bp = projP->bias.view({numHeads_, c, 1});                         // [H,c,1]
  // Folded query: folded[n, h, :] = W_p,h^T q1_h[n]; constant term q1_h[n] . b_p,h.
  const torch::Tensor folded = torch::bmm(q1, wp).transpose(0, 1).contiguous();  // [M,H,d]
  const torch::Tensor constant = torch::bmm(q1, bp).transpose(0, 1);             // [M,H,1]
  return embedding.contract(folded).add_(constant).transpose(0, 1);              // [H, M, N]
}

torch::Tensor MultiHeadAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& memory,
                                              const RelativeEmbedding* embedding,
                                              torch::Tensor* weightsOut) {
  const int64_t m = x.size(0);
  const int64_t n = memory.size(0);
  const int64_t c = dim_ / numHeads_;
  const torch::Tensor q = projQ->forward(x).view({m, numHeads_, c}).transpose(0, 1);  // [H,M,c]
  const torch::Tensor k =
      projK->forward(memory).view({n, numHeads_, c}).transpose(0, 1);  // [H,N,c]
  const torch::Tensor v =
      projV->forward(memory).view({n, numHeads_, c}).transpose(0, 1);  // [H,N,c]
  torch::Tensor scores = torch::bmm(q, k.transpose(1, 2));             // [H,M,N]
  if (relative_) {
    TORCH_CHECK(embedding != nullptr, "attention: relative layer needs the geometric embedding");
    scores.add_(positionalScores(x, *embedding));
  }
  scores.div_(std::sqrt(static_cast<double>(c)));  // in place: fewer [H, M, N] temporaries
  const torch::Tensor weights = torch::softmax(scores, -1);
  if (weightsOut != nullptr) *weightsOut = weights;
  return torch::bmm(weights, v).transpose(0, 1).reshape({m, dim_});
}

AttentionLayerImpl::AttentionLayerImpl(int64_t dim, int64_t numHeads, bool relative) {
  attention = register_module("attention", MultiHeadAttention(dim, numHeads, relative));
  linear = register_module("linear", torch::nn::Linear(dim, dim));
  norm = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
}

torch::Tensor AttentionLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& memory,
                                          const RelativeEmbedding* embedding,
                                          torch::Tensor* weightsOut) {
  const torch::Tensor hidden =
      linear->forward(attention->forward(x, memory, embedding, weightsOut));
  return norm->forward(hidden + x);
}

AttentionOutputImpl::AttentionOutputImpl(int64_t dim) {
  expand = register_module("expand", torch::nn::Linear(dim, 2 * dim));
  squeeze = register_module("squeeze", torch::nn::Linear(2 * dim, dim));
  norm = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
}

torch::Tensor AttentionOutputImpl::forward(const torch::Tensor& x) {
  const torch::Tensor hidden = squeeze->forward(torch::relu(expand->forward(x)));
  return norm->forward(x + hidden);
}

TransformerLayerImpl::TransformerLayerImpl(int64_t dim, int64_t numHeads, bool relative)
    : relative_(relative) {
  attention = register_module("attention", AttentionLayer(dim, numHeads, relative));
  output = register_module("output", AttentionOutput(dim));
}

torch::Tensor TransformerLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& memory,
                                            const RelativeEmbedding* embedding,
                                            torch::Tensor* weightsOut) {
  return output->forward(attention->forward(x, memory, embedding, weightsOut));
}

torch::Tensor TransformerLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& memory,
                                            const torch::Tensor& embedding,
                                            torch::Tensor* weightsOut) {
  if (!embedding.defined())
    return forward(x, memory, static_cast<const RelativeEmbedding*>(nullptr), weightsOut);
  const MaterialisedEmbedding full(embedding);
  return forward(x, memory, &full, weightsOut);
}

}  // namespace pare::learned
