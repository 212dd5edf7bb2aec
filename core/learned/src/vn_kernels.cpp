#include "vn_kernels.hpp"

#include <pare/error.hpp>

#include <ATen/Dispatch.h>
#include <ATen/Parallel.h>
#include <algorithm>
#include <type_traits>
#include <utility>
#include <vector>

namespace pare::learned {

namespace {

/// Rows of a channel-last VN tensor: row r, component x, channel c at base + r·row + x·xyz + c.
template <typename T>
struct RowView {
  const T* base;
  int64_t row;
  int64_t xyz;
};

template <typename T>
struct LeakyArgs {
  RowView<T> p;
  RowView<T> d;
  int64_t channels;
  bool normalize;
  T slope;
  T* out;                      // [M, 3, C] contiguous
  const T* addRows = nullptr;  // optional (block tail only): rows added to `both` before the tail,
  const int64_t* addIndex = nullptr;  //   row r gets addRows[addIndex[r]] (same [3, 2C] row layout)
};

/// t = normalize(p + EPS) over xyz (or p itself), per channel; nrm gets the clamped length and n2
/// the squared length (normalising rows only).
template <typename T>
PARE_ALWAYS_INLINE void prepareRow(bool normalize, const T* p0, const T* p1, const T* p2, int64_t c,
                                   T* t0, T* t1, T* t2, T* n2, T* nrm) {
  constexpr T kEps = T(1e-9);
  if (!normalize) {
    for (int64_t o = 0; o < c; ++o) {
      t0[o] = p0[o];
      t1[o] = p1[o];
      t2[o] = p2[o];
    }
    return;
  }
  for (int64_t o = 0; o < c; ++o) {
    t0[o] = p0[o] + kEps;
    t1[o] = p1[o] + kEps;
    t2[o] = p2[o] + kEps;
    n2[o] = t0[o] * t0[o] + t1[o] * t1[o] + t2[o] * t2[o];
  }
  if constexpr (std::is_same_v<T, float>) {
    sqrtClamp(n2, nrm, c, 1e-12f);
  } else {
    for (int64_t o = 0; o < c; ++o) nrm[o] = std::max(std::sqrt(n2[o]), T(1e-12));
  }
  for (int64_t o = 0; o < c; ++o) {
    t0[o] /= nrm[o];
    t1[o] /= nrm[o];
    t2[o] /= nrm[o];
  }
}

template <typename T>
PARE_ALWAYS_INLINE void leakyRows(const LeakyArgs<T>& a, int64_t begin, int64_t end) {
  constexpr T kEps = T(1e-9);
  const int64_t c = a.channels;
  std::vector<T> buf(static_cast<size_t>(5 * c + (a.addRows != nullptr ? 6 * c : 0)));
  T* t0 = buf.data();
  T* t1 = t0 + c;
  T* t2 = t1 + c;
  T* n2 = t2 + c;
  T* nrm = n2 + c;
  T* sumRow = nrm + c;  // [3, 2C] when addRows
  const T keep = T(1) - a.slope;
  for (int64_t r = begin; r < end; ++r) {
    const T* p0 = a.p.base + r * a.p.row;
    const T* d0 = a.d.base + r * a.d.row;
    if (a.addRows != nullptr) {  // both[r] + addRows[index[r]]: the decoder's gathered coarse part
      const T* __restrict x = a.p.base + r * 6 * c;
      const T* __restrict y = a.addRows + a.addIndex[r] * 6 * c;
      for (int64_t e = 0; e < 6 * c; ++e) sumRow[e] = x[e] + y[e];
      p0 = sumRow;
      d0 = sumRow + c;
    }
    const T* d1 = d0 + a.d.xyz;
    const T* d2 = d1 + a.d.xyz;
    prepareRow(a.normalize, p0, p0 + a.p.xyz, p0 + 2 * a.p.xyz, c, t0, t1, t2, n2, nrm);
    T* __restrict o0 = a.out + 3 * c * r;
    T* __restrict o1 = o0 + c;
    T* __restrict o2 = o1 + c;
    for (int64_t o = 0; o < c; ++o) {
      const T dot = t0[o] * d0[o] + t1[o] * d1[o] + t2[o] * d2[o];
      const T dn = d0[o] * d0[o] + d1[o] * d1[o] + d2[o] * d2[o];
      const T coef = dot / (dn + kEps);
      // Both branches computed, then selected: keeps the loop branch-free (vectorisable).
      const T q0 = t0[o] - coef * d0[o], q1 = t1[o] - coef * d1[o], q2 = t2[o] - coef * d2[o];
      const bool pos = dot >= T(0);
      const T s0 = pos ? t0[o] : q0;
      const T s1 = pos ? t1[o] : q1;
      const T s2 = pos ? t2[o] : q2;
      o0[o] = a.slope * t0[o] + keep * s0;
      o1[o] = a.slope * t1[o] + keep * s1;
      o2[o] = a.slope * t2[o] + keep * s2;
    }
  }
}

/// Where the backward of the tail writes: dL/dp and dL/dd, rows laid out like the inputs.
template <typename T>
struct LeakyGrads {
  const T* gradOut;  // [M, 3, C] contiguous
  T* p;
  T* d;
  int64_t row;  // both outputs share the row and component strides
  int64_t xyz;
};

/// Backward of leakyRows (no added rows). With t the (normalised) features, a = (1 - slope) where
/// t·d < 0 and 0 elsewhere, k = t·d / (|d|² + EPS):
///     out = t - a k d,
///     dL/dt = g - a (g·d) d / (|d|² + EPS),
///     dL/dd = -a [k g + (g·d) (t - 2 k d) / (|d|² + EPS)],
/// then through the normalisation t = (p + EPS) / n: dL/dp = (dL/dt - t (t·dL/dt)) / n, or
/// dL/dt / n where the length was clamped (n constant).
template <typename T>
PARE_ALWAYS_INLINE void leakyBackwardRows(const LeakyArgs<T>& a, const LeakyGrads<T>& g,
                                          int64_t begin, int64_t end) {
  constexpr T kEps = T(1e-9);
  const int64_t c = a.channels;
  std::vector<T> buf(static_cast<size_t>(5 * c));
  T* t0 = buf.data();
  T* t1 = t0 + c;
  T* t2 = t1 + c;
  T* n2 = t2 + c;
  T* nrm = n2 + c;
  const T keep = T(1) - a.slope;
  for (int64_t r = begin; r < end; ++r) {
    const T* p0 = a.p.base + r * a.p.row;
    const T* d0 = a.d.base + r * a.d.row;
    const T* d1 = d0 + a.d.xyz;
    const T* d2 = d1 + a.d.xyz;
    prepareRow(a.normalize, p0, p0 + a.p.xyz, p0 + 2 * a.p.xyz, c, t0, t1, t2, n2, nrm);
    const T* g0 = g.gradOut + 3 * c * r;
    const T* g1 = g0 + c;
    const T* g2 = g1 + c;
    T* __restrict gp0 = g.p + r * g.row;
    T* __restrict gp1 = gp0 + g.xyz;
    T* __restrict gp2 = gp1 + g.xyz;
    T* __restrict gd0 = g.d + r * g.row;
    T* __restrict gd1 = gd0 + g.xyz;
    T* __restrict gd2 = gd1 + g.xyz;
    for (int64_t o = 0; o < c; ++o) {
      const T dot = t0[o] * d0[o] + t1[o] * d1[o] + t2[o] * d2[o];
      const T den = d0[o] * d0[o] + d1[o] * d1[o] + d2[o] * d2[o] + kEps;
      const T act = dot >= T(0) ? T(0) : keep;
      const T coef = dot / den;
      const T gd = g0[o] * d0[o] + g1[o] * d1[o] + g2[o] * d2[o];
      const T u = act * gd / den;
      const T w = T(2) * coef;
      gd0[o] = -act * coef * g0[o] - u * (t0[o] - w * d0[o]);
      gd1[o] = -act * coef * g1[o] - u * (t1[o] - w * d1[o]);
      gd2[o] = -act * coef * g2[o] - u * (t2[o] - w * d2[o]);
      const T gt0 = g0[o] - u * d0[o], gt1 = g1[o] - u * d1[o], gt2 = g2[o] - u * d2[o];
      if (!a.normalize) {
        gp0[o] = gt0;
        gp1[o] = gt1;
        gp2[o] = gt2;
        continue;
      }
      const bool clamped = !(n2[o] >= T(1e-24));
      const T proj = clamped ? T(0) : t0[o] * gt0 + t1[o] * gt1 + t2[o] * gt2;
      gp0[o] = (gt0 - t0[o] * proj) / nrm[o];
      gp1[o] = (gt1 - t1[o] * proj) / nrm[o];
      gp2[o] = (gt2 - t2[o] * proj) / nrm[o];
    }
  }
}

template <typename T>
void leakyDefault(const LeakyArgs<T>& a, int64_t b, int64_t e) {
  leakyRows(a, b, e);
}
template <typename T>
void leakyBackwardDefault(const LeakyArgs<T>& a, const LeakyGrads<T>& g, int64_t b, int64_t e) {
  leakyBackwardRows(a, g, b, e);
}
#ifdef PARE_SIMD_X86
PARE_TARGET_AVX2 void leakyAvx2(const LeakyArgs<float>& a, int64_t b, int64_t e) {
  leakyRows(a, b, e);
}
PARE_TARGET_AVX2 void leakyBackwardAvx2(const LeakyArgs<float>& a, const LeakyGrads<float>& g,
                                        int64_t b, int64_t e) {
  leakyBackwardRows(a, g, b, e);
}
#endif

int64_t grainRows(int64_t channels) {
  return std::max<int64_t>(1, 8192 / std::max<int64_t>(1, channels));
}

/// The forward over all rows, on both cores; float rows use the AVX2 clone where the CPU has it.
template <typename T>
void runLeaky(const LeakyArgs<T>& args, int64_t rows) {
  at::parallel_for(0, rows, grainRows(args.channels), [&](int64_t b, int64_t e) {
#ifdef PARE_SIMD_X86
    if constexpr (std::is_same_v<T, float>) {
      if (cpuHasAvx2()) return leakyAvx2(args, b, e);
    }
#endif
    leakyDefault(args, b, e);
  });
}

template <typename T>
void runLeakyBackward(const LeakyArgs<T>& args, const LeakyGrads<T>& grads, int64_t rows) {
  at::parallel_for(0, rows, grainRows(args.channels), [&](int64_t b, int64_t e) {
#ifdef PARE_SIMD_X86
    if constexpr (std::is_same_v<T, float>) {
      if (cpuHasAvx2()) return leakyBackwardAvx2(args, grads, b, e);
    }
#endif
    leakyBackwardDefault(args, grads, b, e);
  });
}

/// Contiguous view [M, 3, C'] of a channel-last tensor, in @p dtype.
torch::Tensor rowsOf(const torch::Tensor& t, torch::ScalarType dtype = torch::kFloat) {
  if (t.dim() < 2 || t.size(-2) != 3)
    throw InvalidInput("VN kernel: tensor must be channel-last [..., 3, C]");
  return t.to(dtype).contiguous().view({-1, 3, t.size(-1)});
}

std::vector<int64_t> withChannels(const torch::Tensor& t, int64_t c) {
  std::vector<int64_t> s(t.sizes().begin(), t.sizes().end());
  s.back() = c;
  return s;
}

/// The leaky rule (features and directions in two tensors) or the block tail (both in one
/// [M, 3, 2C] tensor: features in channels [0, C), directions in [C, 2C)) of contiguous rows.
template <typename T>
LeakyArgs<T> leakyArgs(const torch::Tensor& xOrBoth, const torch::Tensor& d, double slope,
                       const torch::Tensor& out) {
  const T* x = xOrBoth.data_ptr<T>();
  if (d.defined()) {
    const int64_t c = xOrBoth.size(2);
    return {{x, 3 * c, c}, {d.data_ptr<T>(), 3 * c, c}, c,
            false,         static_cast<T>(slope),       out.data_ptr<T>()};
  }
  const int64_t c = xOrBoth.size(2) / 2;
  return {{x, 6 * c, 2 * c},     {x + c, 6 * c, 2 * c}, c, true,
          static_cast<T>(slope), out.data_ptr<T>()};
}

/// The forward on contiguous rows of one dtype (float32 inference, and training in float32 or
/// float64): d undefined = block tail.
torch::Tensor leakyForward(const torch::Tensor& xOrBoth, const torch::Tensor& d, double slope) {
  const int64_t c = d.defined() ? xOrBoth.size(2) : xOrBoth.size(2) / 2;
  torch::Tensor out = torch::empty({xOrBoth.size(0), 3, c}, xOrBoth.options());
  AT_DISPATCH_FLOATING_TYPES(xOrBoth.scalar_type(), "vn_train_forward", [&] {
    runLeaky(leakyArgs<scalar_t>(xOrBoth, d, slope, out), xOrBoth.size(0));
  });
  return out;
}

/// dL/d(xOrBoth) and dL/dd (block tail: both in one [M, 3, 2C] tensor, the second undefined).
std::pair<torch::Tensor, torch::Tensor> leakyBackward(const torch::Tensor& xOrBoth,
                                                      const torch::Tensor& d, double slope,
                                                      const torch::Tensor& gradOut) {
  const torch::Tensor g = gradOut.to(xOrBoth.scalar_type()).contiguous();
  torch::Tensor gx = torch::empty_like(xOrBoth);
  torch::Tensor gd = d.defined() ? torch::empty_like(d) : torch::Tensor();
  AT_DISPATCH_FLOATING_TYPES(xOrBoth.scalar_type(), "vn_train_backward", [&] {
    using T = scalar_t;
    const LeakyArgs<T> args = leakyArgs<T>(xOrBoth, d, slope, g);
    const int64_t c = args.channels;
    const LeakyGrads<T> grads =
        d.defined()
            ? LeakyGrads<T>{g.data_ptr<T>(), gx.data_ptr<T>(), gd.data_ptr<T>(), 3 * c, c}
            : LeakyGrads<T>{g.data_ptr<T>(), gx.data_ptr<T>(), gx.data_ptr<T>() + c, 6 * c, 2 * c};
    runLeakyBackward(args, grads, xOrBoth.size(0));
  });
  return {gx, gd};
}

torch::ScalarType trainDtype(const torch::Tensor& t) {
  return t.scalar_type() == torch::kDouble ? torch::kDouble : torch::kFloat;
}

class LeakyTrainFunction : public torch::autograd::Function<LeakyTrainFunction> {
public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& d, double slope) {
    const torch::Tensor xr = rowsOf(x, trainDtype(x));
    const torch::Tensor dr = rowsOf(d, xr.scalar_type());
    ctx->save_for_backward({xr, dr});
    ctx->saved_data["slope"] = slope;
    return leakyForward(xr, dr, slope).view(x.sizes());
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list gradOutputs) {
    const auto s = ctx->get_saved_variables();
    const auto [gx, gd] = leakyBackward(s[0], s[1], ctx->saved_data["slope"].toDouble(),
                                        gradOutputs[0].reshape(s[0].sizes()));
    const auto shape = gradOutputs[0].sizes();
    return {gx.view(shape), gd.view(shape), torch::Tensor()};
  }
};

class BlockTailTrainFunction : public torch::autograd::Function<BlockTailTrainFunction> {
public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& both,
                               double slope) {
    const torch::Tensor br = rowsOf(both, trainDtype(both));
    if (br.size(2) % 2 != 0) throw InvalidInput("VN block: stacked GEMM output needs 2C channels");
    ctx->save_for_backward({br});
    ctx->saved_data["slope"] = slope;
    ctx->saved_data["shape"] = both.sizes();
    return leakyForward(br, {}, slope).view(withChannels(both, br.size(2) / 2));
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list gradOutputs) {
    const torch::Tensor br = ctx->get_saved_variables()[0];
    const torch::Tensor g = gradOutputs[0].reshape({br.size(0), 3, br.size(2) / 2});
    const torch::Tensor gb = leakyBackward(br, {}, ctx->saved_data["slope"].toDouble(), g).first;
    return {gb.view(ctx->saved_data["shape"].toIntVector()), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor vnLeakyFused(const torch::Tensor& x, const torch::Tensor& d, double slope) {
  if (x.sizes() != d.sizes())
    throw InvalidInput("VN leaky: features and directions differ in shape");
  return leakyForward(rowsOf(x), rowsOf(d), slope).view(x.sizes());
}

torch::Tensor vnBlockTailFused(const torch::Tensor& both, double slope,
                               const torch::Tensor& addRows, const torch::Tensor& addIndex) {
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
    if (index.numel() > 0 &&
        (index.min().item<int64_t>() < 0 || index.max().item<int64_t>() >= add.size(0))) {
      throw InvalidInput("VN block: added-row index out of range");
    }
  }
  torch::Tensor out = torch::empty({br.size(0), 3, c}, torch::kFloat);
  LeakyArgs<float> args = leakyArgs<float>(br, {}, slope, out);
  if (add.defined()) {
    args.addRows = add.data_ptr<float>();
    args.addIndex = index.data_ptr<int64_t>();
  }
  runLeaky(args, br.size(0));
  return out.view(withChannels(both, c));
}

torch::Tensor vnLeakyTrain(const torch::Tensor& x, const torch::Tensor& d, double slope) {
  if (x.sizes() != d.sizes())
    throw InvalidInput("VN leaky: features and directions differ in shape");
  return LeakyTrainFunction::apply(x, d, slope);
}

torch::Tensor vnBlockTailTrain(const torch::Tensor& both, double slope) {
  return BlockTailTrainFunction::apply(both, slope);
}

}  // namespace pare::learned
