#include "pare_conv_kernel.hpp"

#include <pare/error.hpp>

#include <ATen/Parallel.h>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cpu_dispatch.hpp"
#include "vn_kernels.hpp"  // sqrtClamp

namespace pare::learned {

namespace {

/// Descriptors of a batch of n edges in structure-of-arrays form: g[(3·xyz + channel)·n + j].
/// Scratch for edgeScoresBatch(): 13·n floats.
constexpr int64_t kScoreScratch = 13;

/// First half of the correlation net on n edges, vectorised across the edges (every loop runs
/// over j): VN block 3 -> 8 (p = W g + EPS, unit-normalised; d = U g; leaky rule), its rotation
/// invariant norms, and the first 1x1 conv with folded BatchNorm and ReLU -> hid[k][j].
PARE_ALWAYS_INLINE void correlationHidden(const float* g, int64_t n, const CorrelationWeights& w,
                                          float* const* hid, float* scratch) {
  float* pf[3] = {scratch, scratch + n, scratch + 2 * n};
  float* pd[3] = {scratch + 3 * n, scratch + 4 * n, scratch + 5 * n};
  float* n2 = scratch + 6 * n;
  float* nrm = scratch + 7 * n;
  for (int k = 0; k < kCorrKernels; ++k) std::fill(hid[k], hid[k] + n, 0.0f);
  for (int o = 0; o < kCorrHidden; ++o) {
    // VN block 3 -> 8, channel o: p = W g + EPS, unit-normalised; d = U g; leaky rule; norm.
    for (int x = 0; x < 3; ++x) {
      const float* g0 = g + (3 * x) * n;
      const float* g1 = g0 + n;
      const float* g2 = g1 + n;
      for (int64_t j = 0; j < n; ++j) {
        pf[x][j] = g0[j] * w.feat[0][o] + g1[j] * w.feat[1][o] + g2[j] * w.feat[2][o] + 1e-9f;
        pd[x][j] = g0[j] * w.dir[0][o] + g1[j] * w.dir[1][o] + g2[j] * w.dir[2][o];
      }
    }
    for (int64_t j = 0; j < n; ++j)
      n2[j] = pf[0][j] * pf[0][j] + pf[1][j] * pf[1][j] + pf[2][j] * pf[2][j];
    sqrtClamp(n2, nrm, n, 1e-12f);
    for (int64_t j = 0; j < n; ++j) {
      const float p0 = pf[0][j] / nrm[j], p1 = pf[1][j] / nrm[j], p2 = pf[2][j] / nrm[j];
      const float dot = p0 * pd[0][j] + p1 * pd[1][j] + p2 * pd[2][j];
      const float dn = pd[0][j] * pd[0][j] + pd[1][j] * pd[1][j] + pd[2][j] * pd[2][j];
      const float coef = dot / (dn + 1e-9f);
      // Both branches computed, then selected: keeps the loop branch-free (vectorisable).
      const float q0 = p0 - coef * pd[0][j], q1 = p1 - coef * pd[1][j], q2 = p2 - coef * pd[2][j];
      const bool pos = dot >= 0.0f;
      const float v0 = 0.2f * p0 + 0.8f * (pos ? p0 : q0);
      const float v1 = 0.2f * p1 + 0.8f * (pos ? p1 : q1);
      const float v2 = 0.2f * p2 + 0.8f * (pos ? p2 : q2);
      n2[j] = v0 * v0 + v1 * v1 + v2 * v2;
    }
    sqrtClamp(n2, nrm, n, 0.0f);  // invariant channel o
    for (int k = 0; k < kCorrKernels; ++k) {
      const float wk = w.hidden[o][k];
      for (int64_t j = 0; j < n; ++j) hid[k][j] += nrm[j] * wk;
    }
  }
  for (int k = 0; k < kCorrKernels; ++k) {
    float* __restrict hk = hid[k];
    const float scale = w.bnScale[k], shift = w.bnShift[k];
    for (int64_t j = 0; j < n; ++j) {
      const float v = hk[j] * scale + shift;
      hk[j] = v > 0.0f ? v : 0.0f;
    }
  }
}

/// Second half: logits of the second 1x1 conv and the softmax over the 4 kernels -> gam[k·n + j].
PARE_ALWAYS_INLINE void correlationSoftmax(const float* const* hid, int64_t n,
                                           const CorrelationWeights& w, float* gam, float* mx) {
  const float* __restrict h0 = hid[0];
  const float* __restrict h1 = hid[1];
  const float* __restrict h2 = hid[2];
  const float* __restrict h3 = hid[3];
  for (int k = 0; k < kCorrKernels; ++k) {
    float* __restrict lk = gam + k * n;
    const float b = w.outBias[k], w0 = w.out[0][k], w1 = w.out[1][k], w2 = w.out[2][k],
                w3 = w.out[3][k];
    for (int64_t j = 0; j < n; ++j) lk[j] = b + h0[j] * w0 + h1[j] * w1 + h2[j] * w2 + h3[j] * w3;
  }
  float* __restrict l0 = gam;
  float* __restrict l1 = gam + n;
  float* __restrict l2 = gam + 2 * n;
  float* __restrict l3 = gam + 3 * n;
  for (int64_t j = 0; j < n; ++j) {
    const float a = l0[j] > l1[j] ? l0[j] : l1[j];
    const float b = l2[j] > l3[j] ? l2[j] : l3[j];
    mx[j] = a > b ? a : b;
  }
  for (int64_t j = 0; j < n; ++j) {  // expf does not vectorise: 4 scalar calls per edge
    l0[j] = std::exp(l0[j] - mx[j]);
    l1[j] = std::exp(l1[j] - mx[j]);
    l2[j] = std::exp(l2[j] - mx[j]);
    l3[j] = std::exp(l3[j] - mx[j]);
  }
  for (int64_t j = 0; j < n; ++j) {
    const float total = ((l0[j] + l1[j]) + l2[j]) + l3[j];
    l0[j] /= total;
    l1[j] /= total;
    l2[j] /= total;
    l3[j] /= total;
  }
}

/// Correlation net (spec §3.6) on n edges at once; per edge the arithmetic is the reference's,
/// in its order. gam[k·n + j] receives the softmax weights.
PARE_ALWAYS_INLINE void edgeScoresBatch(const float* g, int64_t n, const CorrelationWeights& w,
                                        float* gam, float* scratch) {
  float* hid[kCorrKernels] = {scratch + 8 * n, scratch + 9 * n, scratch + 10 * n, scratch + 11 * n};
  correlationHidden(g, n, w, hid, scratch);
  correlationSoftmax(hid, n, w, gam, scratch + 12 * n);
}

struct KernelArgs {
  const float* queries;
  const float* support;
  const int64_t* neighbors;
  int64_t k;
  const CorrelationWeights* corr;
  const float* geo;
  int64_t nGeo;
  const float* supportProj;
  const float* queryProj;
  int64_t h;
  float* out;
};

/// z[xyz][o] = Σ_c g_j[xyz][c] beff[c][o] + Σ_k γ_jk (sp[xyz][k][o] - qp[xyz][k][o]) for edge j of
/// the SoA descriptors g (n edges) and scores gam.
PARE_ALWAYS_INLINE void edgeResponse(const KernelArgs& a, const float* g, int64_t n, int64_t j,
                                     const float* gam, const float* beff, const float* sp,
                                     const float* qp, float* z) {
  const int64_t h = a.h;
  const int64_t h4 = 4 * h;
  const float g0 = gam[j], g1 = gam[n + j], g2 = gam[2 * n + j], g3 = gam[3 * n + j];
  for (int x = 0; x < 3; ++x) {
    float* __restrict zx = z + x * h;
    const float gx0 = g[(3 * x) * n + j];
    for (int64_t o = 0; o < h; ++o) zx[o] = gx0 * beff[o];
    for (int64_t c = 1; c < a.nGeo; ++c) {
      const float gxc = g[(3 * x + c) * n + j];
      for (int64_t o = 0; o < h; ++o) zx[o] += gxc * beff[c * h + o];
    }
    if (sp == nullptr) continue;
    const float* __restrict s = sp + x * h4;
    const float* __restrict q = qp + x * h4;
    for (int64_t o = 0; o < h; ++o) {
      zx[o] += g0 * (s[o] - q[o]) + g1 * (s[h + o] - q[h + o]) +
               g2 * (s[2 * h + o] - q[2 * h + o]) + g3 * (s[3 * h + o] - q[3 * h + o]);
    }
  }
}

/// Response of the geometric block (features = the descriptors, G = 3 channels): per kernel
/// Y_k = G_j B_k first, then z = Σ_k γ_jk Y_k. That is the reference's association; at the
/// ill-conditioned points of the first layer (z nearly cancelling) the order is visible.
PARE_ALWAYS_INLINE void geometricResponse(const KernelArgs& a, const float* g, int64_t n, int64_t j,
                                          const float* gam, float* z) {
  const int64_t h = a.h;
  const int64_t h4 = 4 * h;
  for (int x = 0; x < 3; ++x) {
    float* __restrict zx = z + x * h;
    const float gx0 = g[(3 * x) * n + j], gx1 = g[(3 * x + 1) * n + j],
                gx2 = g[(3 * x + 2) * n + j];
    std::fill(zx, zx + h, 0.0f);
    for (int k = 0; k < kCorrKernels; ++k) {
      const float gk = gam[k * n + j];
      const float* __restrict b0 = a.geo + k * h;
      const float* __restrict b1 = b0 + h4;
      const float* __restrict b2 = b1 + h4;
      for (int64_t o = 0; o < h; ++o) zx[o] += gk * (gx0 * b0[o] + gx1 * b1[o] + gx2 * b2[o]);
    }
  }
}

/// SoA descriptors [p; m; p x m] of the K edges of one query (spec §3.5).
PARE_ALWAYS_INLINE void queryDescriptors(const KernelArgs& a, int64_t i, float* g) {
  const int64_t kk = a.k;
  const float* q = a.queries + 3 * i;
  const int64_t* nb = a.neighbors + kk * i;
  float m[3] = {0.0f, 0.0f, 0.0f};
  for (int x = 0; x < 3; ++x) {
    float* px = g + (3 * x) * kk;
    for (int64_t j = 0; j < kk; ++j) {
      px[j] = a.support[3 * nb[j] + x] - q[x];
      m[x] += px[j];
    }
  }
  for (int x = 0; x < 3; ++x) {
    m[x] /= static_cast<float>(kk);
    std::fill(g + (3 * x + 1) * kk, g + (3 * x + 2) * kk, m[x]);
  }
  const float* p0 = g;
  const float* p1 = g + 3 * kk;
  const float* p2 = g + 6 * kk;
  for (int64_t j = 0; j < kk; ++j) {
    g[2 * kk + j] = p1[j] * m[2] - p2[j] * m[1];
    g[5 * kk + j] = p2[j] * m[0] - p0[j] * m[2];
    g[8 * kk + j] = p0[j] * m[1] - p1[j] * m[0];
  }
}

PARE_ALWAYS_INLINE void aggregateQueries(const KernelArgs& a, int64_t begin, int64_t end) {
  const int64_t h = a.h;
  const int64_t h4 = 4 * h;
  const int64_t kk = a.k;
  std::vector<float> buf(static_cast<size_t>((9 + 4 + kScoreScratch) * kk + (5 + a.nGeo) * h));
  float* g = buf.data();                    // [9][K] descriptors
  float* gam = g + 9 * kk;                  // [4][K] scores
  float* scratch = gam + 4 * kk;            // score scratch
  float* z = scratch + kScoreScratch * kk;  // [3][h]
  float* n2 = z + 3 * h;                    // [h]
  float* nrm = n2 + h;                      // [h]
  float* beff = nrm + h;                    // [nGeo][h]
  for (int64_t i = begin; i < end; ++i) {
    queryDescriptors(a, i, g);
    edgeScoresBatch(g, kk, *a.corr, gam, scratch);
    const int64_t* nb = a.neighbors + kk * i;
    float* __restrict acc = a.out + 3 * h * i;
    std::fill(acc, acc + 3 * h, 0.0f);
    const float* qp = a.queryProj != nullptr ? a.queryProj + 3 * h4 * i : nullptr;
    for (int64_t j = 0; j < kk; ++j) {
      if (a.nGeo == 3 && a.supportProj == nullptr) {
        geometricResponse(a, g, kk, j, gam, z);
      } else {
        const float g0 = gam[j], g1 = gam[kk + j], g2 = gam[2 * kk + j], g3 = gam[3 * kk + j];
        for (int64_t c = 0; c < a.nGeo; ++c) {
          const float* __restrict row = a.geo + c * h4;
          float* __restrict be = beff + c * h;
          for (int64_t o = 0; o < h; ++o)
            be[o] = g0 * row[o] + g1 * row[h + o] + g2 * row[2 * h + o] + g3 * row[3 * h + o];
        }
        const float* sp = a.supportProj != nullptr ? a.supportProj + 3 * h4 * nb[j] : nullptr;
        edgeResponse(a, g, kk, j, gam, beff, sp, qp, z);
      }
      for (int64_t o = 0; o < h; ++o)
        n2[o] = z[o] * z[o] + z[h + o] * z[h + o] + z[2 * h + o] * z[2 * h + o];
      sqrtClamp(n2, nrm, h, 1e-12f);
      for (int64_t o = 0; o < h; ++o) nrm[o] = 1.0f / nrm[o];  // one division per vector, not three
      for (int x = 0; x < 3; ++x) {
        for (int64_t o = 0; o < h; ++o) acc[x * h + o] += z[x * h + o] * nrm[o];
      }
    }
    for (int64_t e = 0; e < 3 * h; ++e) acc[e] /= static_cast<float>(kk);
  }
}

/// Scores of AoS descriptors desc [M][3][3] -> out [M][4], in batches of kBatch edges.
PARE_ALWAYS_INLINE void scoreEdges(const float* desc, const CorrelationWeights& w, float* out,
                                   int64_t begin, int64_t end) {
  constexpr int64_t kBatch = 64;
  std::vector<float> buf(static_cast<size_t>((9 + 4 + kScoreScratch) * kBatch));
  float* g = buf.data();
  float* gam = g + 9 * kBatch;
  float* scratch = gam + 4 * kBatch;
  for (int64_t b = begin; b < end; b += kBatch) {
    const int64_t n = std::min(kBatch, end - b);
    for (int64_t j = 0; j < n; ++j) {
      for (int e = 0; e < 9; ++e) g[e * n + j] = desc[9 * (b + j) + e];
    }
    edgeScoresBatch(g, n, w, gam, scratch);
    for (int64_t j = 0; j < n; ++j) {
      for (int k = 0; k < kCorrKernels; ++k) out[kCorrKernels * (b + j) + k] = gam[k * n + j];
    }
  }
}

void aggregateDefault(const KernelArgs& a, int64_t begin, int64_t end) {
  aggregateQueries(a, begin, end);
}
void scoreDefault(const float* d, const CorrelationWeights& w, float* o, int64_t b, int64_t e) {
  scoreEdges(d, w, o, b, e);
}

#ifdef PARE_SIMD_X86
PARE_TARGET_AVX2 void aggregateAvx2(const KernelArgs& a, int64_t begin, int64_t end) {
  aggregateQueries(a, begin, end);
}
PARE_TARGET_AVX2 void scoreAvx2(const float* d, const CorrelationWeights& w, float* o, int64_t b,
                                int64_t e) {
  scoreEdges(d, w, o, b, e);
}
#endif

void aggregate(const KernelArgs& a, int64_t begin, int64_t end) {
#ifdef PARE_SIMD_X86
  if (cpuHasAvx2()) return aggregateAvx2(a, begin, end);
#endif
  aggregateDefault(a, begin, end);
}

void score(const float* d, const CorrelationWeights& w, float* o, int64_t b, int64_t e) {
#ifdef PARE_SIMD_X86
  if (cpuHasAvx2()) return scoreAvx2(d, w, o, b, e);
#endif
  scoreDefault(d, w, o, b, e);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInput("PARE-Conv kernel: " + what);
}

torch::Tensor floatContiguous(const torch::Tensor& t) { return t.to(torch::kFloat).contiguous(); }

}  // namespace

torch::Tensor fusedPareConvAggregate(const FusedConvInputs& in, const CorrelationWeights& weights) {
  const torch::Tensor q = floatContiguous(in.queries);
  const torch::Tensor s = floatContiguous(in.support);
  const torch::Tensor nbr = in.neighbors.to(torch::kLong).contiguous();
  const torch::Tensor geo = floatContiguous(in.geoBank);
  require(q.dim() == 2 && q.size(1) == 3 && s.dim() == 2 && s.size(1) == 3,
          "points must be [N, 3]");
  require(nbr.dim() == 2 && nbr.size(0) == q.size(0) && nbr.size(1) > 0,
          "neighbors must be [Nq, K]");
  require(geo.dim() == 2 && geo.size(1) % 4 == 0 && geo.size(0) >= 1, "geoBank must be [G, 4h]");
  const int64_t nq = q.size(0);
  const int64_t h = geo.size(1) / 4;
  if (nq > 0) {
    require(
        s.size(0) > 0 && nbr.min().item<int64_t>() >= 0 && nbr.max().item<int64_t>() < s.size(0),
        "neighbor index out of range");
  }
  torch::Tensor sp;
  torch::Tensor qp;
  if (in.supportProj.defined()) {
    require(in.queryProj.defined(), "queryProj is required with supportProj");
    sp = floatContiguous(in.supportProj);
    qp = floatContiguous(in.queryProj);
    require(sp.dim() == 3 && sp.size(0) == s.size(0) && sp.size(1) == 3 && sp.size(2) == 4 * h,
            "supportProj must be [Ns, 3, 4h]");
    require(qp.dim() == 3 && qp.size(0) == nq && qp.size(1) == 3 && qp.size(2) == 4 * h,
            "queryProj must be [Nq, 3, 4h]");
  }
  torch::Tensor out = torch::empty({nq, 3, h}, torch::kFloat);
  const KernelArgs args{q.data_ptr<float>(),
                        s.data_ptr<float>(),
                        nbr.data_ptr<int64_t>(),
                        nbr.size(1),
                        &weights,
                        geo.data_ptr<float>(),
                        geo.size(0),
                        sp.defined() ? sp.data_ptr<float>() : nullptr,
                        qp.defined() ? qp.data_ptr<float>() : nullptr,
                        h,
                        out.data_ptr<float>()};
  const int64_t grain = std::max<int64_t>(1, 4096 / nbr.size(1));
  at::parallel_for(0, nq, grain, [&](int64_t begin, int64_t end) { aggregate(args, begin, end); });
  return out;
}

torch::Tensor correlationScoresFused(const torch::Tensor& descriptors,
                                     const CorrelationWeights& weights) {
  const torch::Tensor d = floatContiguous(descriptors);
  require(d.dim() == 3 && d.size(1) == 3 && d.size(2) == 3, "descriptors must be [M, 3, 3]");
  torch::Tensor out = torch::empty({d.size(0), kCorrKernels}, torch::kFloat);
  const float* dp = d.data_ptr<float>();
  float* op = out.data_ptr<float>();
  at::parallel_for(0, d.size(0), 4096, [&](int64_t b, int64_t e) { score(dp, weights, op, b, e); });
  return out;
}

}  // namespace pare::learned
