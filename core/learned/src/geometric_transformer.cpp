#include "geometric_transformer.hpp"

#include <pare/error.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "interpolation_kernel.hpp"

namespace pare::learned {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Largest table (nodes) before the exact path is used instead.
constexpr int64_t kMaxTableNodes = int64_t{1} << 16;
/// Floats per exact-path chunk of the sinusoid tensor [rows, M, k, d] (16 MB).
constexpr int64_t kExactChunkFloats = int64_t{1} << 22;
/// Elements per row block of the angle computation ([rows, M, k, 3] temporaries).
constexpr int64_t kAngleChunkElements = int64_t{1} << 16;

}  // namespace

// ------------------------------------------------------------------------------------------------

SinusoidalEmbeddingImpl::SinusoidalEmbeddingImpl(int64_t dim) {
  TORCH_CHECK(dim > 0 && dim % 2 == 0, "sinusoidal embedding: dim must be even, got ", dim);
  const torch::Tensor indices = torch::arange(0, dim, 2, torch::kLong).to(torch::kFloat);
  divTerm = register_buffer("div_term",
                            torch::exp(indices * (-std::log(10000.0) / static_cast<double>(dim))));
}

torch::Tensor SinusoidalEmbeddingImpl::forward(const torch::Tensor& values) const {
  torch::NoGradGuard noGrad;
  const torch::Tensor omegas = values.reshape({-1, 1, 1}) * divTerm.view({1, -1, 1});
  std::vector<int64_t> shape = values.sizes().vec();
  shape.push_back(2 * divTerm.size(0));
  return torch::cat({omegas.sin(), omegas.cos()}, 2).view(shape);
}

// ------------------------------------------------------------------------------------------------

GeometricStructureEmbeddingImpl::GeometricStructureEmbeddingImpl(int64_t dim, double sigmaD,
                                                                 double sigmaA, int64_t angleK)
    : dim_(dim), sigmaD_(sigmaD), factorA_(180.0 / (sigmaA * kPi)), angleK_(angleK) {
  TORCH_CHECK(sigmaD > 0.0 && sigmaA > 0.0 && angleK > 0,
              "GSE: sigma_d, sigma_a, angle_k must be positive");
  embedding = register_module("embedding", SinusoidalEmbedding(dim));
  projD = register_module("proj_d", torch::nn::Linear(dim, dim));
  projA = register_module("proj_a", torch::nn::Linear(dim, dim));
}

GeometricIndices GeometricStructureEmbeddingImpl::indices(const torch::Tensor& points) const {
  if (points.dim() != 2 || points.size(1) != 3)
    throw InvalidInput("geometric embedding: points must be [M, 3]");
  const int64_t m = points.size(0);
  if (m <= angleK_) {
    throw InvalidInput("geometric embedding: a cloud has " + std::to_string(m) +
                       " coarse nodes, needs at least " + std::to_string(angleK_ + 1));
  }
  torch::NoGradGuard noGrad;
  // Same operations and shapes as the reference (batch of one) so the bits agree.
  const torch::Tensor p = points.to(torch::kFloat).contiguous().unsqueeze(0);  // [1, M, 3]
  const torch::Tensor sq = p.pow(2).sum(-1);
  const torch::Tensor xy = torch::matmul(p, p.transpose(-1, -2));
  const torch::Tensor dist =
      (sq.unsqueeze(-1) - 2 * xy + sq.unsqueeze(-2)).clamp_min(0.0).sqrt();  // [1,M,M]
  const torch::Tensor knn =
      std::get<1>(dist.topk(angleK_ + 1, 2, false, true)).slice(2, 1)[0];  // [M, k]
  const torch::Tensor pts = p[0];
  const torch::Tensor refVectors =
      pts.index_select(0, knn.reshape(-1)).view({m, angleK_, 3}) - pts.unsqueeze(1);
  // Row blocks keep the [rows, M, k, 3] temporaries small; a multiple of 16 rows keeps every
  // element at the same vector-lane position as in the reference's single pass.
  const int64_t chunk = std::max<int64_t>(16, kAngleChunkElements / (m * angleK_) / 16 * 16);
  torch::Tensor angle = torch::empty({m, m, angleK_}, p.options());
  for (int64_t i0 = 0; i0 < m; i0 += chunk) {
    const int64_t rows = std::min(chunk, m - i0);
    const torch::Tensor anc =
        pts.unsqueeze(0) - pts.slice(0, i0, i0 + rows).unsqueeze(1);  // [i, j] = p_j - p_i
    const torch::Tensor r =
        refVectors.slice(0, i0, i0 + rows).unsqueeze(1).expand({rows, m, angleK_, 3});
    const torch::Tensor a = anc.unsqueeze(2).expand({rows, m, angleK_, 3});
    const torch::Tensor sinValues =
        torch::linalg_vector_norm(torch::cross(r, a, -1), 2, c10::IntArrayRef{-1});
    const torch::Tensor cosValues = (r * a).sum(-1);
    angle.slice(0, i0, i0 + rows).copy_(torch::atan2(sinValues, cosValues).mul_(factorA_));
  }
  return {dist[0] / sigmaD_, angle};
}

torch::Tensor GeometricStructureEmbeddingImpl::projectMaxExact(const torch::Tensor& values,
                                                               const torch::nn::Linear& proj) {
  const int64_t m = values.size(0);
  const int64_t n = values.size(1);
  const int64_t k = values.size(2);
  const int64_t rowsPerChunk =
      std::max<int64_t>(1, kExactChunkFloats / std::max<int64_t>(1, n * k * dim_));
  std::vector<torch::Tensor> parts;
  for (int64_t i0 = 0; i0 < m; i0 += rowsPerChunk) {
    const int64_t rows = std::min(rowsPerChunk, m - i0);
    const torch::Tensor code =
        embedding->forward(values.slice(0, i0, i0 + rows));  // [rows, N, k, d]
    const torch::Tensor projected = torch::mm(code.view({-1, dim_}), proj->weight.t());
    parts.push_back(k == 1 ? projected.view({rows, n, dim_})
                           : projected.view({rows, n, k, dim_}).amax(2));
  }
  // max_x (y_x + b) == max_x (y_x) + b exactly (rounding is monotonic).
  return torch::cat(parts, 0) + proj->bias;
}

std::shared_ptr<const GseTables> GeometricStructureEmbeddingImpl::tablesFor(
    const std::vector<GeometricIndices>& clouds) const {
  const bool needsGrad = torch::GradMode::is_enabled() &&
                         (projD->weight.requires_grad() || projA->weight.requires_grad());
  if (needsGrad || mode_ == GseProjection::kExact || clouds.empty()) return nullptr;
  torch::NoGradGuard noGrad;
  double maxD = 0.0;
  double maxA = 0.0;
  int64_t pairs = 0;
  for (const auto& idx : clouds) {
    if (idx.distance.numel() == 0) return nullptr;
    maxD = std::max(maxD, idx.distance.max().item<double>());
    maxA = std::max(maxA, idx.angle.max().item<double>());
    pairs += idx.distance.numel();
  }
  const torch::Tensor& div = embedding->divTerm;
  const std::lock_guard<std::mutex> lock(cacheMutex_);
  std::shared_ptr<const GseTables> cached = cachedTables_;
  if (cached && !cached->key.matches(GseTables::keyOf(projD, projA, div))) cached.reset();
  const double stepD = cached ? cached->stepD : SinusoidTable::stepFor(projD->weight, div);
  const double stepA = cached ? cached->stepA : SinusoidTable::stepFor(projA->weight, div);
  const int64_t cellsD = SinusoidTable::cellsFor(maxD, stepD);
  const int64_t cellsA = SinusoidTable::cellsFor(maxA, stepA);
  if (!std::isfinite(maxD) || cellsD >= kMaxTableNodes || cellsA >= kMaxTableNodes) return nullptr;
  if (cached && cached->distance.cells() >= cellsD && cached->angle.cells() >= cellsA)
    return cached;
  // Building a table costs about as much as projecting 4 scalars per node directly.
  if (mode_ != GseProjection::kTabulated && 4 * (cellsD + cellsA + 2) >= pairs) return nullptr;
  cachedTables_ =
      std::make_shared<const GseTables>(projD, projA, div, stepD, cellsD, stepA, cellsA);
  return cachedTables_;
}

torch::Tensor GeometricStructureEmbeddingImpl::projectExact(const GeometricIndices& idx) {
  return projectMaxExact(idx.distance.unsqueeze(-1), projD) + projectMaxExact(idx.angle, projA);
}

torch::Tensor GeometricStructureEmbeddingImpl::project(const GeometricIndices& idx) {
  const auto tables = tablesFor({idx});
  if (!tables) return projectExact(idx);
  const auto tabulated = tabulatedEmbedding(tables, idx, projD->bias, projA->bias);
  return tabulated->block(0, tabulated->rows());
}

std::vector<std::shared_ptr<const RelativeEmbedding>> GeometricStructureEmbeddingImpl::embed(
    const std::vector<torch::Tensor>& pointSets) {
  std::vector<GeometricIndices> clouds;
  for (const auto& points : pointSets) clouds.push_back(indices(points));
  const auto tables = tablesFor(clouds);
  std::vector<std::shared_ptr<const RelativeEmbedding>> out;
  for (const auto& idx : clouds) {
    if (tables) {
      out.push_back(tabulatedEmbedding(tables, idx, projD->bias, projA->bias));
    } else {
      out.push_back(std::make_shared<const MaterialisedEmbedding>(projectExact(idx)));
    }
  }
  return out;
}

torch::Tensor GeometricStructureEmbeddingImpl::forward(const torch::Tensor& points) {
  return project(indices(points));
}

// ------------------------------------------------------------------------------------------------

ConditionalTransformerImpl::ConditionalTransformerImpl(int64_t dim, int64_t numHeads) {
  layers = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < 6; ++i)
    layers->push_back(TransformerLayer(dim, numHeads, /*relative=*/i % 2 == 0));
}

std::pair<torch::Tensor, torch::Tensor> ConditionalTransformerImpl::forward(
    torch::Tensor ref, torch::Tensor src, const RelativeEmbedding& refEmbedding,
    const RelativeEmbedding& srcEmbedding, TransformerTrace* trace) {
  for (size_t i = 0; i < layers->size(); ++i) {
    const auto layer = layers->ptr<TransformerLayerImpl>(i);
    if (layer->relative()) {
      ref = layer->forward(ref, ref, &refEmbedding);
      src = layer->forward(src, src, &srcEmbedding);
    } else {
      ref = layer->forward(ref, src);
      src = layer->forward(src, ref);  // attends to the updated ref (sequential, spec §4.4)
    }
    if (trace != nullptr) {
      trace->refLayers.push_back(ref);
      trace->srcLayers.push_back(src);
    }
  }
  return {ref, src};
}

// ------------------------------------------------------------------------------------------------

GeometricTransformerImpl::GeometricTransformerImpl(const ParenetConfig& config)
    : inputDim_(config.transformerInputDim) {
  const int64_t h = config.transformerHiddenDim;
  embedding = register_module(
      "embedding", GeometricStructureEmbedding(h, config.sigmaD, config.sigmaA, config.angleK));
  inProj = register_module("in_proj", torch::nn::Linear(config.transformerInputDim, h));
  transformer = register_module("transformer", ConditionalTransformer(h, config.numHeads));
  outProj = register_module("out_proj", torch::nn::Linear(h, config.transformerOutputDim));
}

TransformerOutput GeometricTransformerImpl::forward(const torch::Tensor& refPoints,
                                                    const torch::Tensor& srcPoints,
                                                    const torch::Tensor& refFeats,
                                                    const torch::Tensor& srcFeats,
                                                    TransformerTrace* trace) {
  const auto checkFeats = [this](const torch::Tensor& feats, const torch::Tensor& points,
                                 const char* which) {
    if (feats.dim() != 2 || feats.size(1) != inputDim_ || points.dim() != 2 ||
        feats.size(0) != points.size(0)) {
      throw InvalidInput(std::string("geometric transformer: ") + which + " features must be [M, " +
                         std::to_string(inputDim_) + "] with one row per node");
    }
  };
  checkFeats(refFeats, refPoints, "ref");
  checkFeats(srcFeats, srcPoints, "src");
  const auto embeddings = embedding->embed({refPoints, srcPoints});
  const torch::Tensor refIn = inProj->forward(refFeats.to(torch::kFloat).contiguous());
  const torch::Tensor srcIn = inProj->forward(srcFeats.to(torch::kFloat).contiguous());
  auto [ref, src] = transformer->forward(refIn, srcIn, *embeddings[0], *embeddings[1], trace);
  ref = outProj->forward(ref);
  src = outProj->forward(src);
  if (trace != nullptr) {
    trace->refEmbedding = embeddings[0]->block(0, embeddings[0]->rows());
    trace->srcEmbedding = embeddings[1]->block(0, embeddings[1]->rows());
    trace->refInProj = refIn;
    trace->srcInProj = srcIn;
    trace->refOutProj = ref;
    trace->srcOutProj = src;
  }
  namespace F = torch::nn::functional;
  const auto unit = F::NormalizeFuncOptions().p(2.0).dim(1).eps(1e-12);
  return {F::normalize(ref, unit), F::normalize(src, unit)};
}

int64_t GeometricTransformerImpl::parameterCount() const {
  int64_t total = 0;
  for (const auto& p : parameters()) total += p.numel();
  return total;
}

std::vector<std::pair<std::string, int64_t>> GeometricTransformerImpl::parameterBreakdown() const {
  const auto count = [](const torch::nn::Module& module) {
    int64_t n = 0;
    for (const auto& p : module.parameters()) n += p.numel();
    return n;
  };
  std::vector<std::pair<std::string, int64_t>> out;
  out.emplace_back("embedding", count(*embedding));
  out.emplace_back("in_proj", count(*inProj));
  for (size_t i = 0; i < transformer->layers->size(); ++i) {
    const auto layer = transformer->layers->ptr<TransformerLayerImpl>(i);
    out.emplace_back("transformer.layers." + std::to_string(i), count(*layer));
  }
  out.emplace_back("out_proj", count(*outProj));
  return out;
}

}  // namespace pare::learned
