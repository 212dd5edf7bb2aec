#include "geometric_transformer.hpp"

#include <pare/error.hpp>

#include <ATen/Parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace pare::learned {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Bound on the cubic-Hermite interpolation error of a tabulated projection (absolute, in the
/// units of the projected values, which are O(1)); float32 rounding of the GEMM itself is larger.
constexpr double kTableTolerance = 1e-9;
/// Largest table (nodes) before the exact path is used instead.
constexpr int64_t kMaxTableNodes = int64_t{1} << 16;
/// Floats per exact-path chunk of the sinusoid tensor [rows, M, k, d] (16 MB).
constexpr int64_t kExactChunkFloats = int64_t{1} << 22;
/// Elements per row block of the angle computation ([rows, M, k, 3] temporaries).
constexpr int64_t kAngleChunkElements = int64_t{1} << 16;

/// Table of s -> W S(s) (S = interleaved sinusoid, W = a Linear's weight) at nodes g * step,
/// g = 0..cells, holding values F_g and step-scaled derivatives D_g for cubic Hermite interpolation.
/// Error <= step^4 / 384 * max_c sum_i w_i^4 |(W_c,2i, W_c,2i+1)| (bound of the 4th derivative).
class SinusoidTable {
 public:
  /// Power-of-two step meeting kTableTolerance for @p weight [d, d] and @p divTerm [d/2].
  static double stepFor(const torch::Tensor& weight, const torch::Tensor& divTerm) {
    const torch::Tensor w = weight.detach().to(torch::kDouble);
    const torch::Tensor omega4 = divTerm.to(torch::kDouble).pow(4);
    const torch::Tensor amplitude = (w.slice(1, 0, w.size(1), 2).square() +
                                     w.slice(1, 1, w.size(1), 2).square()).sqrt();  // [d, d/2]
    const double bound = (amplitude * omega4.unsqueeze(0)).sum(1).max().item<double>();
    double step = 0.25;
    while (step > 1.0 / 4096 && std::pow(step, 4) * bound / 384.0 > kTableTolerance) step *= 0.5;
    return step;
  }

  static int64_t cellsFor(double maxValue, double step) {
    return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(maxValue / step)));
  }

  SinusoidTable(const torch::Tensor& weight, const torch::Tensor& divTerm, double step, int64_t cells)
      : dim_(weight.size(0)), cells_(cells), invStep_(static_cast<float>(1.0 / step)) {
    torch::NoGradGuard noGrad;
    const auto f64 = torch::TensorOptions().dtype(torch::kDouble);
    const torch::Tensor omega = divTerm.to(torch::kDouble);
    const torch::Tensor nodes = torch::arange(cells + 1, f64) * step;
    const torch::Tensor arg = nodes.unsqueeze(1) * omega.unsqueeze(0);  // [G, d/2]
    const torch::Tensor code = torch::stack({arg.sin(), arg.cos()}, 2).view({cells + 1, -1});
    const torch::Tensor slope = torch::stack({omega * arg.cos(), -omega * arg.sin()}, 2)
                                    .view({cells + 1, -1});
    const torch::Tensor wt = weight.detach().to(torch::kDouble).t();
    const torch::Tensor table =
        torch::cat({code.mm(wt), slope.mm(wt) * step}, 1).to(torch::kFloat).contiguous();
    table_.assign(table.data_ptr<float>(), table.data_ptr<float>() + table.numel());
  }

  [[nodiscard]] int64_t cells() const { return cells_; }

  /// Cell of @p value: returns the row F_g (then step*D_g, F_g+1, step*D_g+1, each [d]) and the
  /// Hermite weights @p w so that W S(value) = w0 F_g + w1 D_g + w2 F_g+1 + w3 D_g+1.
  const float* locate(float value, float w[4]) const {
    float u = value * invStep_;
    if (!(u > 0.0F)) u = 0.0F;  // also maps NaN to node 0
    const int64_t g = std::min<int64_t>(static_cast<int64_t>(u), cells_ - 1);
    const float t = u - static_cast<float>(g);
    const float t2 = t * t;
    const float t3 = t2 * t;
    w[0] = 2.0F * t3 - 3.0F * t2 + 1.0F;
    w[1] = t3 - 2.0F * t2 + t;
    w[2] = 3.0F * t2 - 2.0F * t3;
    w[3] = t3 - t2;
    return table_.data() + g * 2 * dim_;
  }

 private:
  std::vector<float> table_;  ///< per node: F_g [d], step * D_g [d]
  int64_t dim_;
  int64_t cells_;
  float invStep_;
};

/// Inputs of the tabulated GSE kernels; row r is the pair (i, j) = (r / N, r % N).
struct TabulatedRows {
  const SinusoidTable* tableD;
  const SinusoidTable* tableA;
  const float* dist;     ///< [rows]
  const float* angle;    ///< [rows, k]
  const float* biasD;    ///< [d]
  const float* biasA;    ///< [d]
  int64_t k;
  int64_t dim;
  float* out;            ///< tabulatedRows: [rows, d]; contractRows: [M, H, N]
  const float* queries;  ///< contractRows: [M, H, d]
  int64_t heads;         ///< contractRows: H
  int64_t cols;          ///< contractRows: N
};

// The kernels are also compiled for AVX2/FMA and picked at run time (GCC function multiversioning).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define PARE_GSE_MULTIVERSION __attribute__((target_clones("arch=haswell", "default")))
#define PARE_GSE_INLINE inline __attribute__((always_inline))
#else
#define PARE_GSE_MULTIVERSION
#define PARE_GSE_INLINE inline
#endif

/// e = (f_d(rho_r) + b_d) + (max_x f_a(theta_rx) + b_a), the reference's sum order; a: scratch [d].
PARE_GSE_INLINE void embedRow(const TabulatedRows& job, int64_t r, float* e, float* a) {
  const int64_t d = job.dim;
  float w[4];
  const float* t = job.tableD->locate(job.dist[r], w);
  for (int64_t c = 0; c < d; ++c) e[c] = w[0] * t[c] + w[1] * t[d + c] + w[2] * t[2 * d + c] + w[3] * t[3 * d + c];
  t = job.tableA->locate(job.angle[r * job.k], w);
  for (int64_t c = 0; c < d; ++c) a[c] = w[0] * t[c] + w[1] * t[d + c] + w[2] * t[2 * d + c] + w[3] * t[3 * d + c];
  for (int64_t x = 1; x < job.k; ++x) {
    t = job.tableA->locate(job.angle[r * job.k + x], w);
    for (int64_t c = 0; c < d; ++c) {
      const float v = w[0] * t[c] + w[1] * t[d + c] + w[2] * t[2 * d + c] + w[3] * t[3 * d + c];
      a[c] = a[c] < v ? v : a[c];
    }
  }
  for (int64_t c = 0; c < d; ++c) e[c] = (e[c] + job.biasD[c]) + (a[c] + job.biasA[c]);
}

/// Dot product with 8 independent partial sums (vectorisable without -ffast-math).
PARE_GSE_INLINE float dot(const float* x, const float* y, int64_t n) {
  float acc[8] = {0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F};
  int64_t c = 0;
  for (; c + 8 <= n; c += 8) {
    for (int l = 0; l < 8; ++l) acc[l] += x[c + l] * y[c + l];
  }
  float tail = 0.0F;
  for (; c < n; ++c) tail += x[c] * y[c];
  return (((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]))) + tail;
}

/// Embedding rows into job.out [rows, d].
PARE_GSE_MULTIVERSION void tabulatedRows(const TabulatedRows& job, int64_t begin, int64_t end) {
  std::vector<float> scratch(static_cast<size_t>(job.dim));
  for (int64_t r = begin; r < end; ++r) embedRow(job, r, job.out + r * job.dim, scratch.data());
}

/// out[i, h, j] = queries[i, h, :] . R[i, j, :] without storing R.
PARE_GSE_MULTIVERSION void contractRows(const TabulatedRows& job, int64_t begin, int64_t end) {
  const int64_t d = job.dim;
  std::vector<float> scratch(static_cast<size_t>(2 * d));
  float* e = scratch.data();
  for (int64_t r = begin; r < end; ++r) {
    embedRow(job, r, e, e + d);
    const int64_t i = r / job.cols;
    const int64_t j = r % job.cols;
    const float* q = job.queries + i * job.heads * d;
    for (int64_t h = 0; h < job.heads; ++h) job.out[(i * job.heads + h) * job.cols + j] = dot(q + h * d, e, d);
  }
}

}  // namespace

/// Both GSE tables, shared by the clouds of a pair and cached across calls while the weights
/// (identified by storage and version counter) stay the same.
struct GseTables {
  GseTables(const torch::nn::Linear& projD, const torch::nn::Linear& projA, const torch::Tensor& divTerm,
            double stepD, int64_t cellsD, double stepA, int64_t cellsA)
      : distance(projD->weight, divTerm, stepD, cellsD),
        angle(projA->weight, divTerm, stepA, cellsA),
        stepD(stepD),
        stepA(stepA),
        key(keyOf(projD, projA, divTerm)) {}

  /// The tensors the tables were built from (held, so their identity cannot be reused) and
  /// their version counters at build time.
  struct Key {
    torch::Tensor weightD, weightA, divTerm;
    std::array<int64_t, 3> versions{};
    [[nodiscard]] bool matches(const Key& other) const {
      return weightD.is_same(other.weightD) && weightA.is_same(other.weightA) && divTerm.is_same(other.divTerm) &&
             versions == other.versions;
    }
  };
  static Key keyOf(const torch::nn::Linear& projD, const torch::nn::Linear& projA, const torch::Tensor& divTerm) {
    const auto version = [](const torch::Tensor& t) { return static_cast<int64_t>(t._version()); };
    return {projD->weight, projA->weight, divTerm,
            {version(projD->weight), version(projA->weight), version(divTerm)}};
  }

  SinusoidTable distance;
  SinusoidTable angle;
  double stepD;
  double stepA;
  Key key;
};

/// One cloud's embedding evaluated from the tables on demand: contract() fuses evaluation and
/// the attention's positional product, so R [M, N, d] is never stored; block() materialises rows.
class TabulatedEmbedding final : public RelativeEmbedding {
 public:
  TabulatedEmbedding(std::shared_ptr<const GseTables> tables, const GeometricIndices& idx,
                     const torch::Tensor& biasD, const torch::Tensor& biasA)
      : tables_(std::move(tables)),
        dist_(idx.distance.to(torch::kFloat).contiguous()),
        angle_(idx.angle.to(torch::kFloat).contiguous()),
        biasD_(biasD.detach().to(torch::kFloat).contiguous()),
        biasA_(biasA.detach().to(torch::kFloat).contiguous()),
        dim_(biasD.size(0)) {}
  [[nodiscard]] int64_t rows() const override { return dist_.size(0); }
  [[nodiscard]] int64_t cols() const override { return dist_.size(1); }
  [[nodiscard]] int64_t chunkRows() const override { return rows(); }
  [[nodiscard]] torch::Tensor block(int64_t begin, int64_t end) const override {
    torch::Tensor out = torch::empty({end - begin, cols(), dim_}, torch::kFloat);
    const int64_t n = cols();
    const int64_t k = angle_.size(2);
    TabulatedRows job = rowsJob();
    job.dist += begin * n;
    job.angle += begin * n * k;
    job.out = out.data_ptr<float>();
    at::parallel_for(0, (end - begin) * n, 64, [&job](int64_t b, int64_t e) { tabulatedRows(job, b, e); });
    return out;
  }

  /// Fused evaluation and contraction: R is never stored.
  [[nodiscard]] torch::Tensor contract(const torch::Tensor& queries) const override {
    TORCH_CHECK(queries.dim() == 3 && queries.size(0) == rows() && queries.size(2) == dim_,
                "tabulated embedding: queries must be [M, H, d]");
    const torch::Tensor q = queries.detach().to(torch::kFloat).contiguous();
    torch::Tensor out = torch::empty({rows(), q.size(1), cols()}, torch::kFloat);
    TabulatedRows job = rowsJob();
    job.out = out.data_ptr<float>();
    job.queries = q.data_ptr<float>();
    job.heads = q.size(1);
    job.cols = cols();
    at::parallel_for(0, rows() * cols(), 64, [&job](int64_t b, int64_t e) { contractRows(job, b, e); });
    return out;
  }

 private:
  std::shared_ptr<const GseTables> tables_;
  torch::Tensor dist_;   ///< [M, N]
  torch::Tensor angle_;  ///< [M, N, k]
  torch::Tensor biasD_, biasA_;
  int64_t dim_;

  [[nodiscard]] TabulatedRows rowsJob() const {
    return {&tables_->distance, &tables_->angle, dist_.data_ptr<float>(), angle_.data_ptr<float>(),
            biasD_.data_ptr<float>(), biasA_.data_ptr<float>(), angle_.size(2), dim_, nullptr, nullptr, 0, 0};
  }
};

// ------------------------------------------------------------------------------------------------

SinusoidalEmbeddingImpl::SinusoidalEmbeddingImpl(int64_t dim) {
  TORCH_CHECK(dim > 0 && dim % 2 == 0, "sinusoidal embedding: dim must be even, got ", dim);
  const torch::Tensor indices = torch::arange(0, dim, 2, torch::kLong).to(torch::kFloat);
  divTerm = register_buffer("div_term", torch::exp(indices * (-std::log(10000.0) / static_cast<double>(dim))));
}

torch::Tensor SinusoidalEmbeddingImpl::forward(const torch::Tensor& values) const {
  torch::NoGradGuard noGrad;
  const torch::Tensor omegas = values.reshape({-1, 1, 1}) * divTerm.view({1, -1, 1});
  std::vector<int64_t> shape = values.sizes().vec();
  shape.push_back(2 * divTerm.size(0));
  return torch::cat({omegas.sin(), omegas.cos()}, 2).view(shape);
}

// ------------------------------------------------------------------------------------------------

GeometricStructureEmbeddingImpl::GeometricStructureEmbeddingImpl(int64_t dim, double sigmaD, double sigmaA,
                                                                 int64_t angleK)
    : dim_(dim), sigmaD_(sigmaD), factorA_(180.0 / (sigmaA * kPi)), angleK_(angleK) {
  TORCH_CHECK(sigmaD > 0.0 && sigmaA > 0.0 && angleK > 0, "GSE: sigma_d, sigma_a, angle_k must be positive");
  embedding = register_module("embedding", SinusoidalEmbedding(dim));
  projD = register_module("proj_d", torch::nn::Linear(dim, dim));
  projA = register_module("proj_a", torch::nn::Linear(dim, dim));
}

GeometricIndices GeometricStructureEmbeddingImpl::indices(const torch::Tensor& points) const {
  if (points.dim() != 2 || points.size(1) != 3) throw InvalidInput("geometric embedding: points must be [M, 3]");
  const int64_t m = points.size(0);
  if (m <= angleK_) {
    throw InvalidInput("geometric embedding: a cloud has " + std::to_string(m) + " coarse nodes, needs at least " +
                       std::to_string(angleK_ + 1));
  }
  torch::NoGradGuard noGrad;
  // Same operations and shapes as the reference (batch of one) so the bits agree.
  const torch::Tensor p = points.to(torch::kFloat).contiguous().unsqueeze(0);  // [1, M, 3]
  const torch::Tensor sq = p.pow(2).sum(-1);
  const torch::Tensor xy = torch::matmul(p, p.transpose(-1, -2));
  const torch::Tensor dist = (sq.unsqueeze(-1) - 2 * xy + sq.unsqueeze(-2)).clamp_min(0.0).sqrt();  // [1,M,M]
  const torch::Tensor knn = std::get<1>(dist.topk(angleK_ + 1, 2, false, true)).slice(2, 1)[0];      // [M, k]
  const torch::Tensor pts = p[0];
  const torch::Tensor refVectors = pts.index_select(0, knn.reshape(-1)).view({m, angleK_, 3}) - pts.unsqueeze(1);
  // Row blocks keep the [rows, M, k, 3] temporaries small; a multiple of 16 rows keeps every
  // element at the same vector-lane position as in the reference's single pass.
  const int64_t chunk = std::max<int64_t>(16, kAngleChunkElements / (m * angleK_) / 16 * 16);
  torch::Tensor angle = torch::empty({m, m, angleK_}, p.options());
  for (int64_t i0 = 0; i0 < m; i0 += chunk) {
    const int64_t rows = std::min(chunk, m - i0);
    const torch::Tensor anc = pts.unsqueeze(0) - pts.slice(0, i0, i0 + rows).unsqueeze(1);  // [i, j] = p_j - p_i
    const torch::Tensor r = refVectors.slice(0, i0, i0 + rows).unsqueeze(1).expand({rows, m, angleK_, 3});
    const torch::Tensor a = anc.unsqueeze(2).expand({rows, m, angleK_, 3});
    const torch::Tensor sinValues = torch::linalg_vector_norm(torch::cross(r, a, -1), 2, c10::IntArrayRef{-1});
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
  const int64_t rowsPerChunk = std::max<int64_t>(1, kExactChunkFloats / std::max<int64_t>(1, n * k * dim_));
  std::vector<torch::Tensor> parts;
  for (int64_t i0 = 0; i0 < m; i0 += rowsPerChunk) {
    const int64_t rows = std::min(rowsPerChunk, m - i0);
    const torch::Tensor code = embedding->forward(values.slice(0, i0, i0 + rows));  // [rows, N, k, d]
    const torch::Tensor projected = torch::mm(code.view({-1, dim_}), proj->weight.t());
    parts.push_back(k == 1 ? projected.view({rows, n, dim_}) : projected.view({rows, n, k, dim_}).amax(2));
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
  if (cached && cached->distance.cells() >= cellsD && cached->angle.cells() >= cellsA) return cached;
  // Building a table costs about as much as projecting 4 scalars per node directly.
  if (mode_ != GseProjection::kTabulated && 4 * (cellsD + cellsA + 2) >= pairs) return nullptr;
  cachedTables_ = std::make_shared<const GseTables>(projD, projA, div, stepD, cellsD, stepA, cellsA);
  return cachedTables_;
}

torch::Tensor GeometricStructureEmbeddingImpl::projectExact(const GeometricIndices& idx) {
  return projectMaxExact(idx.distance.unsqueeze(-1), projD) + projectMaxExact(idx.angle, projA);
}

torch::Tensor GeometricStructureEmbeddingImpl::project(const GeometricIndices& idx) {
  const auto tables = tablesFor({idx});
  if (!tables) return projectExact(idx);
  const TabulatedEmbedding tabulated(tables, idx, projD->bias, projA->bias);
  return tabulated.block(0, tabulated.rows());
}

std::vector<std::shared_ptr<const RelativeEmbedding>> GeometricStructureEmbeddingImpl::embed(
    const std::vector<torch::Tensor>& pointSets) {
  std::vector<GeometricIndices> clouds;
  for (const auto& points : pointSets) clouds.push_back(indices(points));
  const auto tables = tablesFor(clouds);
  std::vector<std::shared_ptr<const RelativeEmbedding>> out;
  for (const auto& idx : clouds) {
    if (tables) {
      out.push_back(std::make_shared<const TabulatedEmbedding>(tables, idx, projD->bias, projA->bias));
    } else {
      out.push_back(std::make_shared<const MaterialisedEmbedding>(projectExact(idx)));
    }
  }
  return out;
}

torch::Tensor GeometricStructureEmbeddingImpl::forward(const torch::Tensor& points) { return project(indices(points)); }

// ------------------------------------------------------------------------------------------------

ConditionalTransformerImpl::ConditionalTransformerImpl(int64_t dim, int64_t numHeads) {
  layers = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < 6; ++i) layers->push_back(TransformerLayer(dim, numHeads, /*relative=*/i % 2 == 0));
}

std::pair<torch::Tensor, torch::Tensor> ConditionalTransformerImpl::forward(torch::Tensor ref, torch::Tensor src,
                                                                            const RelativeEmbedding& refEmbedding,
                                                                            const RelativeEmbedding& srcEmbedding,
                                                                            TransformerTrace* trace) {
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
  embedding = register_module("embedding",
                              GeometricStructureEmbedding(h, config.sigmaD, config.sigmaA, config.angleK));
  inProj = register_module("in_proj", torch::nn::Linear(config.transformerInputDim, h));
  transformer = register_module("transformer", ConditionalTransformer(h, config.numHeads));
  outProj = register_module("out_proj", torch::nn::Linear(h, config.transformerOutputDim));
}

TransformerOutput GeometricTransformerImpl::forward(const torch::Tensor& refPoints, const torch::Tensor& srcPoints,
                                                    const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                                                    TransformerTrace* trace) {
  const auto checkFeats = [this](const torch::Tensor& feats, const torch::Tensor& points, const char* which) {
    if (feats.dim() != 2 || feats.size(1) != inputDim_ || points.dim() != 2 || feats.size(0) != points.size(0)) {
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
