#pragma once
// Private: the tabulated evaluation of the GSE projections (parenet-spec.md §4.1), the fast path
// beside the exact one of geometric_transformer.cpp, which decides when to use it (inference
// only). s -> W S(s) is tabulated once for cubic Hermite interpolation; the kernels evaluate it
// per node pair, fused with the attention's positional product, so R [M, M, d] is never stored.

#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "attention.hpp"

namespace pare::learned {

struct GeometricIndices;

/// Table of s -> W S(s) (S = interleaved sinusoid, W = a Linear's weight) at nodes g * step,
/// g = 0..cells, holding values F_g and step-scaled derivatives D_g for cubic Hermite
/// interpolation. Error <= step^4 / 384 * max_c sum_i w_i^4 |(W_c,2i, W_c,2i+1)| (bound of the 4th
/// derivative).
class SinusoidTable {
public:
  /// Power-of-two step meeting kTableTolerance for @p weight [d, d] and @p divTerm [d/2].
  static double stepFor(const torch::Tensor& weight, const torch::Tensor& divTerm);

  static int64_t cellsFor(double maxValue, double step) {
    return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(maxValue / step)));
  }

  SinusoidTable(const torch::Tensor& weight, const torch::Tensor& divTerm, double step,
                int64_t cells);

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

/// Both GSE tables, shared by the clouds of a pair and cached across calls while the weights
/// (identified by storage and version counter) stay the same.
struct GseTables {
  GseTables(const torch::nn::Linear& projD, const torch::nn::Linear& projA,
            const torch::Tensor& divTerm, double distanceStep, int64_t cellsD, double angleStep,
            int64_t cellsA)
      : distance(projD->weight, divTerm, distanceStep, cellsD),
        angle(projA->weight, divTerm, angleStep, cellsA),
        stepD(distanceStep),
        stepA(angleStep),
        key(keyOf(projD, projA, divTerm)) {}

  /// The tensors the tables were built from (held, so their identity cannot be reused) and
  /// their version counters at build time.
  struct Key {
    torch::Tensor weightD, weightA, divTerm;
    std::array<int64_t, 3> versions{};
    [[nodiscard]] bool matches(const Key& other) const {
      return weightD.is_same(other.weightD) && weightA.is_same(other.weightA) &&
             divTerm.is_same(other.divTerm) && versions == other.versions;
    }
  };
  static Key keyOf(const torch::nn::Linear& projD, const torch::nn::Linear& projA,
                   const torch::Tensor& divTerm) {
    const auto version = [](const torch::Tensor& t) { return static_cast<int64_t>(t._version()); };
    return {projD->weight,
            projA->weight,
            divTerm,
            {version(projD->weight), version(projA->weight), version(divTerm)}};
  }

  SinusoidTable distance;
  SinusoidTable angle;
  double stepD;
  double stepA;
  Key key;
};

/// One cloud's embedding (@p idx) evaluated from @p tables on demand; @p biasD, @p biasA [d]
/// are the projections' biases.
std::shared_ptr<const RelativeEmbedding> tabulatedEmbedding(std::shared_ptr<const GseTables> tables,
                                                            const GeometricIndices& idx,
                                                            const torch::Tensor& biasD,
                                                            const torch::Tensor& biasA);

}  // namespace pare::learned
