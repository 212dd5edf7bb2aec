// The GSE's tabulated projection: the Hermite tables and their SIMD evaluation kernels.
#include "interpolation_kernel.hpp"

#include <ATen/Parallel.h>

#include "cpu_dispatch.hpp"
#include "geometric_transformer.hpp"  // GeometricIndices

namespace pare::learned {

namespace {

/// Bound on the cubic-Hermite interpolation error of a tabulated projection (absolute, in the
/// units of the projected values, which are O(1)); float32 rounding of the GEMM itself is larger.
constexpr double kTableTolerance = 1e-9;

/// Inputs of the tabulated GSE kernels; row r is the pair (i, j) = (r / N, r % N).
struct TabulatedRows {
  const SinusoidTable* tableD;
  const SinusoidTable* tableA;
  const float* dist;   ///< [rows]
  const float* angle;  ///< [rows, k]
  const float* biasD;  ///< [d]
  const float* biasA;  ///< [d]
  int64_t k;
  int64_t dim;
  float* out;            ///< tabulatedRows: [rows, d]; contractRows: [M, H, N]
  const float* queries;  ///< contractRows: [M, H, d]
  int64_t heads;         ///< contractRows: H
  int64_t cols;          ///< contractRows: N
};

/// e = (f_d(rho_r) + b_d) + (max_x f_a(theta_rx) + b_a), the reference's sum order; a: scratch [d].
PARE_ALWAYS_INLINE void embedRow(const TabulatedRows& job, int64_t r, float* e, float* a) {
  const int64_t d = job.dim;
  float w[4];
  const float* t = job.tableD->locate(job.dist[r], w);
  for (int64_t c = 0; c < d; ++c)
    e[c] = w[0] * t[c] + w[1] * t[d + c] + w[2] * t[2 * d + c] + w[3] * t[3 * d + c];
  t = job.tableA->locate(job.angle[r * job.k], w);
  for (int64_t c = 0; c < d; ++c)
    a[c] = w[0] * t[c] + w[1] * t[d + c] + w[2] * t[2 * d + c] + w[3] * t[3 * d + c];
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
PARE_ALWAYS_INLINE float dot(const float* x, const float* y, int64_t n) {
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
PARE_ALWAYS_INLINE void embedRows(const TabulatedRows& job, int64_t begin, int64_t end) {
  std::vector<float> scratch(static_cast<size_t>(job.dim));
  for (int64_t r = begin; r < end; ++r) embedRow(job, r, job.out + r * job.dim, scratch.data());
}

/// out[i, h, j] = queries[i, h, :] . R[i, j, :] without storing R.
PARE_ALWAYS_INLINE void contractEmbeddedRows(const TabulatedRows& job, int64_t begin, int64_t end) {
  const int64_t d = job.dim;
  std::vector<float> scratch(static_cast<size_t>(2 * d));
  float* e = scratch.data();
  for (int64_t r = begin; r < end; ++r) {
    embedRow(job, r, e, e + d);
    const int64_t i = r / job.cols;
    const int64_t j = r % job.cols;
    const float* q = job.queries + i * job.heads * d;
    for (int64_t h = 0; h < job.heads; ++h)
      job.out[(i * job.heads + h) * job.cols + j] = dot(q + h * d, e, d);
  }
}

// Two builds picked by cpuHasAvx2(), not GCC's target_clones("arch=haswell"), whose resolver
// tests the CPU model and so picks the AVX2 clone on Haswell CPUs only.
void tabulatedRowsDefault(const TabulatedRows& job, int64_t begin, int64_t end) {
  embedRows(job, begin, end);
}
void contractRowsDefault(const TabulatedRows& job, int64_t begin, int64_t end) {
  contractEmbeddedRows(job, begin, end);
}

#ifdef PARE_SIMD_X86
PARE_TARGET_AVX2 void tabulatedRowsAvx2(const TabulatedRows& job, int64_t begin, int64_t end) {
  embedRows(job, begin, end);
}
PARE_TARGET_AVX2 void contractRowsAvx2(const TabulatedRows& job, int64_t begin, int64_t end) {
  contractEmbeddedRows(job, begin, end);
}
#endif

void tabulatedRows(const TabulatedRows& job, int64_t begin, int64_t end) {
#ifdef PARE_SIMD_X86
  if (cpuHasAvx2()) return tabulatedRowsAvx2(job, begin, end);
#endif
  tabulatedRowsDefault(job, begin, end);
}

void contractRows(const TabulatedRows& job, int64_t begin, int64_t end) {
#ifdef PARE_SIMD_X86
  if (cpuHasAvx2()) return contractRowsAvx2(job, begin, end);
#endif
  contractRowsDefault(job, begin, end);
}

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
    at::parallel_for(0, (end - begin) * n, 64,
                     [&job](int64_t b, int64_t e) { tabulatedRows(job, b, e); });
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
    at::parallel_for(0, rows() * cols(), 64,
                     [&job](int64_t b, int64_t e) { contractRows(job, b, e); });
    return out;
  }

private:
  std::shared_ptr<const GseTables> tables_;
  torch::Tensor dist_;   ///< [M, N]
  torch::Tensor angle_;  ///< [M, N, k]
  torch::Tensor biasD_, biasA_;
  int64_t dim_;

  [[nodiscard]] TabulatedRows rowsJob() const {
    return {&tables_->distance,
            &tables_->angle,
            dist_.data_ptr<float>(),
            angle_.data_ptr<float>(),
            biasD_.data_ptr<float>(),
            biasA_.data_ptr<float>(),
            angle_.size(2),
            dim_,
            nullptr,
            nullptr,
            0,
            0};
  }
};

}  // namespace

double SinusoidTable::stepFor(const torch::Tensor& weight, const torch::Tensor& divTerm) {
  const torch::Tensor w = weight.detach().to(torch::kDouble);
  const torch::Tensor omega4 = divTerm.to(torch::kDouble).pow(4);
  const torch::Tensor amplitude =
      (w.slice(1, 0, w.size(1), 2).square() + w.slice(1, 1, w.size(1), 2).square())
          .sqrt();  // [d, d/2]
  const double bound = (amplitude * omega4.unsqueeze(0)).sum(1).max().item<double>();
  double step = 0.25;
  while (step > 1.0 / 4096 && std::pow(step, 4) * bound / 384.0 > kTableTolerance) step *= 0.5;
  return step;
}

SinusoidTable::SinusoidTable(const torch::Tensor& weight, const torch::Tensor& divTerm, double step,
                             int64_t cells)
    : dim_(weight.size(0)), cells_(cells), invStep_(static_cast<float>(1.0 / step)) {
  torch::NoGradGuard noGrad;
  const auto f64 = torch::TensorOptions().dtype(torch::kDouble);
  const torch::Tensor omega = divTerm.to(torch::kDouble);
  const torch::Tensor nodes = torch::arange(cells + 1, f64) * step;
  const torch::Tensor arg = nodes.unsqueeze(1) * omega.unsqueeze(0);  // [G, d/2]
  const torch::Tensor code = torch::stack({arg.sin(), arg.cos()}, 2).view({cells + 1, -1});
  const torch::Tensor slope =
      torch::stack({omega * arg.cos(), -omega * arg.sin()}, 2).view({cells + 1, -1});
  const torch::Tensor wt = weight.detach().to(torch::kDouble).t();
  const torch::Tensor table =
      torch::cat({code.mm(wt), slope.mm(wt) * step}, 1).to(torch::kFloat).contiguous();
  table_.assign(table.data_ptr<float>(), table.data_ptr<float>() + table.numel());
}

std::shared_ptr<const RelativeEmbedding> tabulatedEmbedding(std::shared_ptr<const GseTables> tables,
                                                            const GeometricIndices& idx,
                                                            const torch::Tensor& biasD,
                                                            const torch::Tensor& biasA) {
  return std::make_shared<const TabulatedEmbedding>(std::move(tables), idx, biasD, biasA);
}

}  // namespace pare::learned
