// The training kernels' body, included twice by pare_conv_train_kernel.cpp inside
// namespace pare::learned::<anonymous>: once per instruction set, as namespace PARE_KERNEL_ISA.
// Not a header: no include guard on purpose.

namespace PARE_KERNEL_ISA {

constexpr double kEps = 1e-12;  // F.normalize's clamp, as vnNormalizeCl

template <typename T>
struct View {
  const T* sp = nullptr;  // [Ns, 3, cols] or null
  const T* qp = nullptr;  // [Nq, 3, cols] or null
  const T* edge = nullptr;  // [Nq, K, 3, G]
  const T* bank = nullptr;  // [G, cols]
  const T* scores = nullptr;  // [Nq, K, kernels]
  const int64_t* idx = nullptr;  // [Nq, K]
  int64_t nq = 0, ns = 0, k = 0, g = 0, kernels = 0, half = 0, cols = 0;
};

template <typename T>
View<T> viewOf(const TrainKernelInputs& in, std::vector<torch::Tensor>& keep) {
  const bool hasSupport = in.supportProj.defined() && in.supportProj.numel() > 0;
  const auto c = [&keep](const torch::Tensor& t) {
    keep.push_back(t.contiguous());
    return keep.back().data_ptr<T>();
  };
  View<T> v;
  v.nq = in.scores.size(0);
  v.k = in.scores.size(1);
  v.kernels = in.kernels;
  v.g = in.edge.size(3);
  v.cols = in.edgeBank.size(1);
  v.half = v.cols / v.kernels;
  if (in.edge.size(0) != v.nq || in.edge.size(1) != v.k || in.edge.size(2) != 3 || in.edgeBank.size(0) != v.g ||
      in.scores.size(2) != v.kernels || v.half * v.kernels != v.cols) {
    throw InvalidInput("PARE-Conv training kernel: inconsistent shapes");
  }
  v.edge = c(in.edge);
  v.bank = c(in.edgeBank);
  v.scores = c(in.scores);
  keep.push_back(in.neighbors.to(torch::kLong).contiguous());
  v.idx = keep.back().data_ptr<int64_t>();
  if (hasSupport) {
    v.sp = c(in.supportProj);
    v.qp = c(in.queryProj);
    v.ns = in.supportProj.size(0);
  }
  return v;
}

/// y (3 × cols) of edge (q, j) into @p y.
template <typename T>
inline void responses(const View<T>& v, int64_t q, int64_t j, T* y) {
  const T* e = v.edge + (q * v.k + j) * 3 * v.g;
  for (int64_t x = 0; x < 3; ++x) {
    T* yr = y + x * v.cols;
    if (v.sp) {
      const T* s = v.sp + (v.idx[q * v.k + j] * 3 + x) * v.cols;
      const T* qq = v.qp + (q * 3 + x) * v.cols;
      for (int64_t col = 0; col < v.cols; ++col) yr[col] = s[col] - qq[col];
    } else {
      std::fill(yr, yr + v.cols, T(0));
    }
    for (int64_t gg = 0; gg < v.g; ++gg) {
      const T w = e[x * v.g + gg];
      const T* b = v.bank + gg * v.cols;
      for (int64_t col = 0; col < v.cols; ++col) yr[col] += w * b[col];
    }
  }
}

/// z (3 × h) = Σ_k γ_k y_k.
template <typename T>
inline void combine(const View<T>& v, int64_t q, int64_t j, const T* y, T* z) {
  const T* gam = v.scores + (q * v.k + j) * v.kernels;
  for (int64_t x = 0; x < 3; ++x) {
    T* zr = z + x * v.half;
    std::fill(zr, zr + v.half, T(0));
    for (int64_t kk = 0; kk < v.kernels; ++kk) {
      const T* yr = y + x * v.cols + kk * v.half;
      for (int64_t c = 0; c < v.half; ++c) zr[c] += gam[kk] * yr[c];
    }
  }
}

int threads() { return std::max(1, torch::get_num_threads()); }

template <typename T>
void forwardImpl(const View<T>& v, T* out) {
  const T invK = T(1) / static_cast<T>(v.k);
#pragma omp parallel num_threads(threads())
  {
    std::vector<T> y(static_cast<std::size_t>(3 * v.cols)), z(static_cast<std::size_t>(3 * v.half));
#pragma omp for schedule(static)
    for (int64_t q = 0; q < v.nq; ++q) {
      T* o = out + q * 3 * v.half;
      std::fill(o, o + 3 * v.half, T(0));
      for (int64_t j = 0; j < v.k; ++j) {
        responses(v, q, j, y.data());
        combine(v, q, j, y.data(), z.data());
        for (int64_t c = 0; c < v.half; ++c) {
          const T a = z[c], b = z[v.half + c], d = z[2 * v.half + c];
          const T s = invK / std::max(std::sqrt(a * a + b * b + d * d), T(kEps));
          o[c] += a * s;
          o[v.half + c] += b * s;
          o[2 * v.half + c] += d * s;
        }
      }
    }
  }
}

template <typename T>
void backwardImpl(const View<T>& v, const T* gout, T* gS, T* gQ, T* gB, T* gScores) {
  const T invK = T(1) / static_cast<T>(v.k);
  const int nt = threads();
  // Per-thread accumulators for the scattered gradients (support rows are shared by queries),
  // summed in thread order; with the static schedule a run is reproducible for a thread count.
  std::vector<std::vector<T>> bankAcc(static_cast<std::size_t>(nt));
  std::vector<std::vector<T>> supportAcc(static_cast<std::size_t>(nt));
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    std::vector<T>& dB = bankAcc[static_cast<std::size_t>(t)];
    dB.assign(static_cast<std::size_t>(v.g * v.cols), T(0));
    std::vector<T>& dS = supportAcc[static_cast<std::size_t>(t)];
    if (v.sp) dS.assign(static_cast<std::size_t>(v.ns * 3 * v.cols), T(0));
    std::vector<T> y(static_cast<std::size_t>(3 * v.cols)), z(static_cast<std::size_t>(3 * v.half)),
        dz(static_cast<std::size_t>(3 * v.half)), dy(static_cast<std::size_t>(3 * v.cols));
#pragma omp for schedule(static)
    for (int64_t q = 0; q < v.nq; ++q) {
      const T* go = gout + q * 3 * v.half;
      for (int64_t j = 0; j < v.k; ++j) {
        responses(v, q, j, y.data());
        combine(v, q, j, y.data(), z.data());
        for (int64_t c = 0; c < v.half; ++c) {
          const T zx[3] = {z[c], z[v.half + c], z[2 * v.half + c]};
          const T du[3] = {go[c] * invK, go[v.half + c] * invK, go[2 * v.half + c] * invK};
          const T norm = std::sqrt(zx[0] * zx[0] + zx[1] * zx[1] + zx[2] * zx[2]);
          if (norm > T(kEps)) {
            const T u[3] = {zx[0] / norm, zx[1] / norm, zx[2] / norm};
            const T dot = u[0] * du[0] + u[1] * du[1] + u[2] * du[2];
            for (int x = 0; x < 3; ++x) dz[x * v.half + c] = (du[x] - u[x] * dot) / norm;
          } else {
            for (int x = 0; x < 3; ++x) dz[x * v.half + c] = du[x] / T(kEps);
          }
        }
        const T* gam = v.scores + (q * v.k + j) * v.kernels;
        T* dgam = gScores + (q * v.k + j) * v.kernels;
        for (int64_t kk = 0; kk < v.kernels; ++kk) {
          T acc = 0;
          for (int64_t x = 0; x < 3; ++x) {
            const T* yr = y.data() + x * v.cols + kk * v.half;
            const T* dzr = dz.data() + x * v.half;
            T* dyr = dy.data() + x * v.cols + kk * v.half;
            for (int64_t c = 0; c < v.half; ++c) {
              acc += yr[c] * dzr[c];
              dyr[c] = gam[kk] * dzr[c];
            }
          }
          dgam[kk] = acc;
        }
        const T* e = v.edge + (q * v.k + j) * 3 * v.g;
        for (int64_t x = 0; x < 3; ++x) {
          const T* dyr = dy.data() + x * v.cols;
          if (v.sp) {
            T* s = dS.data() + (v.idx[q * v.k + j] * 3 + x) * v.cols;
            T* qq = gQ + (q * 3 + x) * v.cols;
            for (int64_t col = 0; col < v.cols; ++col) {
              s[col] += dyr[col];
              qq[col] -= dyr[col];
            }
          }
          for (int64_t gg = 0; gg < v.g; ++gg) {
            const T w = e[x * v.g + gg];
            T* b = dB.data() + gg * v.cols;
            for (int64_t col = 0; col < v.cols; ++col) b[col] += w * dyr[col];
          }
        }
      }
    }
  }
  for (const auto& acc : bankAcc)
    for (std::size_t i = 0; i < acc.size(); ++i) gB[i] += acc[i];
  if (v.sp) {
    for (const auto& acc : supportAcc)
      for (std::size_t i = 0; i < acc.size(); ++i) gS[i] += acc[i];
  }
}

torch::Tensor forward(const TrainKernelInputs& in) {
  torch::Tensor out = torch::empty({in.scores.size(0), 3, in.edgeBank.size(1) / in.kernels}, in.scores.options());
  std::vector<torch::Tensor> keep;
  AT_DISPATCH_FLOATING_TYPES(in.scores.scalar_type(), "trainKernelForward", [&] {
    const View<scalar_t> v = viewOf<scalar_t>(in, keep);
    forwardImpl(v, out.data_ptr<scalar_t>());
  });
  return out;
}

TrainKernelGrads backward(const TrainKernelInputs& in, const torch::Tensor& gradOut) {
  TrainKernelGrads g;
  const bool hasSupport = in.supportProj.defined() && in.supportProj.numel() > 0;
  g.edgeBank = torch::zeros_like(in.edgeBank);
  g.scores = torch::empty_like(in.scores);
  if (hasSupport) {
    g.supportProj = torch::zeros_like(in.supportProj);
    g.queryProj = torch::zeros_like(in.queryProj);
  }
  std::vector<torch::Tensor> keep;
  const torch::Tensor go = gradOut.contiguous();
  AT_DISPATCH_FLOATING_TYPES(in.scores.scalar_type(), "trainKernelBackward", [&] {
    const View<scalar_t> v = viewOf<scalar_t>(in, keep);
    backwardImpl(v, go.data_ptr<scalar_t>(), hasSupport ? g.supportProj.data_ptr<scalar_t>() : nullptr,
                 hasSupport ? g.queryProj.data_ptr<scalar_t>() : nullptr, g.edgeBank.data_ptr<scalar_t>(),
                 g.scores.data_ptr<scalar_t>());
  });
  return g;
}

}  // namespace PARE_KERNEL_ISA
