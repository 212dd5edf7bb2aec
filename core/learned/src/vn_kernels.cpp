#include "vn_kernels.hpp"

#include <pare/error.hpp>

#include <ATen/Parallel.h>

#include <vector>

namespace pare::learned {

namespace {

constexpr float kEps = 1e-9f;

/// Rows of a channel-last VN tensor: row r, component x, channel c at base + r·row + x·xyz + c.
struct RowView {
  const float* base;
  int64_t row;
  int64_t xyz;
};

struct LeakyArgs {
  RowView p;
  RowView d;
  int64_t channels;
  bool normalize;
  float slope;
  float* out;                  // [M, 3, C] contiguous
  const float* addRows;        // optional (block tail only): rows added to `both` before the tail,
  const int64_t* addIndex;     //   row r gets addRows[addIndex[r]] (same [3, 2C] row layout)
};

PARE_ALWAYS_INLINE void leakyRows(const LeakyArgs& a, int64_t begin, int64_t end) {
  const int64_t c = a.channels;
  std::vector<float> buf(static_cast<size_t>(5 * c + (a.addRows != nullptr ? 6 * c : 0)));
  float* t0 = buf.data();
  float* t1 = t0 + c;
  float* t2 = t1 + c;
  float* n2 = t2 + c;
  float* nrm = n2 + c;
  float* sumRow = nrm + c;  // [3, 2C] when addRows
  const float keep = 1.0f - a.slope;
  for (int64_t r = begin; r < end; ++r) {
    const float* p0 = a.p.base + r * a.p.row;
    const float* d0 = a.d.base + r * a.d.row;
    if (a.addRows != nullptr) {  // both[r] + addRows[index[r]]: the decoder's gathered coarse part
      const float* __restrict x = a.p.base + r * 6 * c;
      const float* __restrict y = a.addRows + a.addIndex[r] * 6 * c;
      for (int64_t e = 0; e < 6 * c; ++e) sumRow[e] = x[e] + y[e];
      p0 = sumRow;
      d0 = sumRow + c;
    }
    const float* p1 = p0 + a.p.xyz;
    const float* p2 = p1 + a.p.xyz;
    const float* d1 = d0 + a.d.xyz;
    const float* d2 = d1 + a.d.xyz;
    if (a.normalize) {  // F.normalize(p + EPS) over xyz
      for (int64_t o = 0; o < c; ++o) {
        t0[o] = p0[o] + kEps;
        t1[o] = p1[o] + kEps;
        t2[o] = p2[o] + kEps;
        n2[o] = t0[o] * t0[o] + t1[o] * t1[o] + t2[o] * t2[o];
      }
      sqrtClamp(n2, nrm, c, 1e-12f);
      for (int64_t o = 0; o < c; ++o) {
        t0[o] /= nrm[o];
        t1[o] /= nrm[o];
        t2[o] /= nrm[o];
      }
    } else {
      for (int64_t o = 0; o < c; ++o) {
        t0[o] = p0[o];
        t1[o] = p1[o];
        t2[o] = p2[o];
      }
    }
    float* __restrict o0 = a.out + 3 * c * r;
    float* __restrict o1 = o0 + c;
    float* __restrict o2 = o1 + c;
    for (int64_t o = 0; o < c; ++o) {
      const float dot = t0[o] * d0[o] + t1[o] * d1[o] + t2[o] * d2[o];
      const float dn = d0[o] * d0[o] + d1[o] * d1[o] + d2[o] * d2[o];
      const float coef = dot / (dn + kEps);
      // Both branches computed, then selected: keeps the loop branch-free (vectorisable).
      const float q0 = t0[o] - coef * d0[o], q1 = t1[o] - coef * d1[o], q2 = t2[o] - coef * d2[o];
      const bool pos = dot >= 0.0f;
      const float s0 = pos ? t0[o] : q0;
      const float s1 = pos ? t1[o] : q1;
      const float s2 = pos ? t2[o] : q2;
      o0[o] = a.slope * t0[o] + keep * s0;
      o1[o] = a.slope * t1[o] + keep * s1;
      o2[o] = a.slope * t2[o] + keep * s2;
    }
  }
}

void leakyDefault(const LeakyArgs& a, int64_t b, int64_t e) { leakyRows(a, b, e); }
#ifdef PARE_SIMD_X86
PARE_TARGET_AVX2 void leakyAvx2(const LeakyArgs& a, int64_t b, int64_t e) { leakyRows(a, b, e); }
#endif

torch::Tensor runLeaky(const LeakyArgs& args, int64_t rows, const torch::Tensor& out) {
  at::parallel_for(0, rows, std::max<int64_t>(1, 8192 / std::max<int64_t>(1, args.channels)),
                   [&](int64_t b, int64_t e) {
#ifdef PARE_SIMD_X86
                     if (cpuHasAvx2()) return leakyAvx2(args, b, e);
#endif
                     leakyDefault(args, b, e);
                   });
  return out;
}

/// Contiguous float32 view [M, 3, C'] of a channel-last tensor.
torch::Tensor rowsOf(const torch::Tensor& t) {
  if (t.dim() < 2 || t.size(-2) != 3) throw InvalidInput("VN kernel: tensor must be channel-last [..., 3, C]");
  return t.to(torch::kFloat).contiguous().view({-1, 3, t.size(-1)});
}

std::vector<int64_t> withChannels(const torch::Tensor& t, int64_t c) {
  std::vector<int64_t> s(t.sizes().begin(), t.sizes().end());
  s.back() = c;
  return s;
}

}  // namespace

bool cpuHasAvx2() {
#ifdef PARE_SIMD_X86
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

torch::Tensor vnLeakyFused(const torch::Tensor& x, const torch::Tensor& d, double slope) {
  if (x.sizes() != d.sizes()) throw InvalidInput("VN leaky: features and directions differ in shape");
  const torch::Tensor xr = rowsOf(x);
  const torch::Tensor dr = rowsOf(d);
  const int64_t c = xr.size(2);
  torch::Tensor out = torch::empty(xr.sizes(), torch::kFloat);
  const LeakyArgs args{{xr.data_ptr<float>(), 3 * c, c}, {dr.data_ptr<float>(), 3 * c, c}, c, false,
                       static_cast<float>(slope), out.data_ptr<float>(), nullptr, nullptr};
  return runLeaky(args, xr.size(0), out).view(x.sizes());
}

torch::Tensor vnBlockTailFused(const torch::Tensor& both, double slope, const torch::Tensor& addRows,
                               const torch::Tensor& addIndex) {
  const torch::Tensor br = rowsOf(both);
  if (br.size(2) % 2 != 0) throw InvalidInput("VN block: stacked GEMM output needs 2C channels");
  const int64_t c = br.size(2) / 2;
  torch::Tensor add;
  torch::Tensor index;
  if (addRows.defined()) {
    add = rowsOf(addRows);
    index = addIndex.to(torch::kLong).contiguous();
    if (add.size(2) != 2 * c || index.dim() != 1 || index.size(0) != br.size(0)) {
      throw InvalidInput("VN block: added rows / index do not match the stacked GEMM output");
    }
    if (index.numel() > 0 && (index.min().item<int64_t>() < 0 || index.max().item<int64_t>() >= add.size(0))) {
      throw InvalidInput("VN block: added-row index out of range");
    }
  }
  torch::Tensor out = torch::empty({br.size(0), 3, c}, torch::kFloat);
  const float* base = br.data_ptr<float>();
  const LeakyArgs args{{base, 6 * c, 2 * c}, {base + c, 6 * c, 2 * c}, c, true, static_cast<float>(slope),
                       out.data_ptr<float>(), add.defined() ? add.data_ptr<float>() : nullptr,
                       index.defined() ? index.data_ptr<int64_t>() : nullptr};
  return runLeaky(args, br.size(0), out).view(withChannels(both, c));
}

}  // namespace pare::learned
