// Vector-neuron layers and the correlation net (parenet-spec.md §3.1-§3.6): unit parity against
// the official implementation (fixtures/parity/units) and rotation equivariance / invariance.

#include <QtTest/QtTest>

#include <filesystem>
#include <string>
#include <vector>

#include "correlation_net.hpp"
#include "pare_conv_kernel.hpp"
#include "parity_support.hpp"
#include "vn_layers.hpp"

using namespace pare::learned;
namespace pt = pare::test;

namespace {

constexpr double kUnitTol = 1e-5;   // unit fixtures (no README-specific tolerance)
constexpr double kEquivRel = 1e-4;  // relative tolerance of the equivariance checks (spec §12)

using pt::loadFixtureWeights;

template <typename Module>
Module loadedUnit(Module module, const std::string& unit) {
  loadFixtureWeights(*module, pt::parityDir() / "units" / unit);
  module->eval();
  return module;
}

torch::Tensor unitTensor(const std::string& unit, const std::string& file) {
  return pt::fixture("units/" + unit + "/" + file);
}

/// A seeded random rotation (unit quaternion) as a float [3, 3] matrix.
torch::Tensor randomRotation(uint64_t seed) {
  torch::manual_seed(seed);
  const torch::Tensor q = torch::randn({4}, torch::kDouble);
  const torch::Tensor u = q / q.norm();
  const double w = u[0].item<double>(), x = u[1].item<double>(), y = u[2].item<double>(),
               z = u[3].item<double>();
  const torch::Tensor r =
      torch::tensor({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                     2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                     2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)},
                    torch::kDouble);
  return r.view({3, 3}).to(torch::kFloat);
}

/// Rotates channel-first VN features [N, C, 3]: F -> F Rᵀ.
torch::Tensor rotateVn(const torch::Tensor& f, const torch::Tensor& r) {
  return torch::matmul(f, r.t());
}

double relativeDiff(const torch::Tensor& a, const torch::Tensor& b) {
  const double scale = std::max(b.abs().max().item<double>(), 1e-12);
  return pt::maxAbsDiff(a, b) / scale;
}

#define EXPECT_RELATIVE_NEAR(a, b, tol)                                                \
  do {                                                                                 \
    const double rel_ = relativeDiff((a), (b));                                        \
    QVERIFY2(rel_ <= (tol),                                                            \
             qPrintable(QString("%1 vs %2: relative diff %3").arg(#a, #b).arg(rel_))); \
  } while (false)

}  // namespace

class TstVnLayers : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init() { PARE_REQUIRE_FIXTURES("units"); }

  void vnLinearUnit() {
    auto m = loadedUnit(VNLinear(16, 32), "vn_linear");
    torch::NoGradGuard noGrad;
    PARE_EXPECT_TENSOR_NEAR(m->forward(unitTensor("vn_linear", "in_x.npy")),
                            unitTensor("vn_linear", "out_y.npy"), kUnitTol);
  }

  void vnLeakyReluUnit() {
    auto m = loadedUnit(VNLeakyReLU(16), "vn_leaky_relu");
    torch::NoGradGuard noGrad;
    PARE_EXPECT_TENSOR_NEAR(m->forward(unitTensor("vn_leaky_relu", "in_x.npy")),
                            unitTensor("vn_leaky_relu", "out_y.npy"), kUnitTol);
  }

  void vnLinearLeakyReluUnit() {
    auto m = loadedUnit(VNLinearLeakyReLU(16, 32), "vn_linear_leaky_relu");
    torch::NoGradGuard noGrad;
    PARE_EXPECT_TENSOR_NEAR(m->forward(unitTensor("vn_linear_leaky_relu", "in_x.npy")),
                            unitTensor("vn_linear_leaky_relu", "out_y.npy"), kUnitTol);
  }

  void vnLinearLeakyRelu4dUnit() {
    auto m = loadedUnit(VNLinearLeakyReLU(3, 8), "vn_linear_leaky_relu_4d");
    torch::NoGradGuard noGrad;
    PARE_EXPECT_TENSOR_NEAR(m->forward(unitTensor("vn_linear_leaky_relu_4d", "in_x.npy")),
                            unitTensor("vn_linear_leaky_relu_4d", "out_y.npy"), kUnitTol);
  }

  void vnStdFeatureUnit() {
    auto m = loadedUnit(VNStdFeature(32), "vn_std_feature");
    torch::NoGradGuard noGrad;
    const VnStdResult r = m->forward(unitTensor("vn_std_feature", "in_x.npy"));
    PARE_EXPECT_TENSOR_NEAR(r.xStd, unitTensor("vn_std_feature", "out_x_std.npy"), kUnitTol);
    PARE_EXPECT_TENSOR_NEAR(r.frame, unitTensor("vn_std_feature", "out_frame.npy"), kUnitTol);
  }

  void correlationNetUnit() {
    auto m = loadedUnit(CorrelationNet(4), "correlation_net");
    torch::NoGradGuard noGrad;
    const torch::Tensor x = unitTensor("correlation_net", "in_x.npy");  // [N, 3, 3, K]
    const torch::Tensor expected = unitTensor("correlation_net", "out_scores.npy");
    PARE_EXPECT_TENSOR_NEAR(m->forward(x), expected, kUnitTol);
    // The fused per-edge routine of the conv kernels, on the same descriptors.
    const int64_t n = x.size(0), k = x.size(3);
    const torch::Tensor edges = x.permute({0, 3, 2, 1}).reshape({n * k, 3, 3});
    const torch::Tensor fused =
        correlationScoresFused(edges, m->foldedWeights()).view({n, k, 4}).permute({0, 2, 1});
    PARE_EXPECT_TENSOR_NEAR(fused, expected, kUnitTol);
  }

  void channelLastMatchesChannelFirst() {
    torch::manual_seed(3);
    VNLinearLeakyReLU m(12, 20);
    m->eval();
    torch::NoGradGuard noGrad;
    const torch::Tensor x = torch::randn({40, 12, 3});
    PARE_EXPECT_TENSOR_NEAR(swapChannelLayout(m->forwardCl(swapChannelLayout(x).contiguous())),
                            m->forward(x), 1e-6);
  }

  void vnLayersAreEquivariant() {
    torch::manual_seed(11);
    VNLinear lin(16, 24);
    VNLeakyReLU leaky(16);
    VNLinearLeakyReLU block(16, 24);
    torch::NoGradGuard noGrad;
    const torch::Tensor x = torch::randn({200, 16, 3});
    const torch::Tensor r = randomRotation(7351);
    const torch::Tensor xr = rotateVn(x, r);
    EXPECT_RELATIVE_NEAR(lin->forward(xr), rotateVn(lin->forward(x), r), kEquivRel);
    EXPECT_RELATIVE_NEAR(leaky->forward(xr), rotateVn(leaky->forward(x), r), kEquivRel);
    EXPECT_RELATIVE_NEAR(block->forward(xr), rotateVn(block->forward(x), r), kEquivRel);
    // 4-D [N, C, 3, K]: rotate the xyz axis (dim 2).
    const torch::Tensor x4 = torch::randn({30, 16, 3, 7});
    const auto rot4 = [&r](const torch::Tensor& t) {
      return torch::matmul(t.transpose(2, 3), r.t()).transpose(2, 3);
    };
    EXPECT_RELATIVE_NEAR(block->forward(rot4(x4)), rot4(block->forward(x4)), kEquivRel);
  }

  void stdFeatureIsInvariant() {
    torch::manual_seed(12);
    VNStdFeature m(32);
    torch::NoGradGuard noGrad;
    const torch::Tensor x = torch::randn({200, 32, 3});
    const torch::Tensor r = randomRotation(7352);
    const VnStdResult a = m->forward(x);
    const VnStdResult b = m->forward(rotateVn(x, r));
    EXPECT_RELATIVE_NEAR(b.xStd, a.xStd, kEquivRel);
    EXPECT_RELATIVE_NEAR(b.frame, torch::matmul(r, a.frame), kEquivRel);  // columns rotate
  }

  void correlationScoresAreInvariant() {
    auto m = loadedUnit(CorrelationNet(4), "correlation_net");
    torch::NoGradGuard noGrad;
    torch::manual_seed(13);
    const torch::Tensor support = torch::rand({300, 3});
    const torch::Tensor queries = support.slice(0, 0, 60);
    const torch::Tensor nbr = torch::randint(0, 300, {60, 12}, torch::kLong);
    const torch::Tensor r = randomRotation(7353);
    const torch::Tensor g = localDescriptorsCl(queries, support, nbr).view({-1, 3, 3});
    const torch::Tensor gr =
        localDescriptorsCl(torch::matmul(queries, r.t()), torch::matmul(support, r.t()), nbr)
            .view({-1, 3, 3});
    EXPECT_RELATIVE_NEAR(m->scoresCl(gr), m->scoresCl(g), kEquivRel);
    const CorrelationWeights w = m->foldedWeights();
    EXPECT_RELATIVE_NEAR(correlationScoresFused(gr, w), correlationScoresFused(g, w), kEquivRel);
    PARE_EXPECT_TENSOR_NEAR(correlationScoresFused(g, w), m->scoresCl(g), 1e-6);
  }

  void parameterCounts() {
    QCOMPARE(countParameters(*CorrelationNet(4)), int64_t{108});
    QCOMPARE(countParameters(*VNStdFeature(256)), int64_t{82048});
    QCOMPARE(countParameters(*VNStdFeature(85)), int64_t{8946});
    QCOMPARE(countParameters(*VNStdFeature(21)), int64_t{530});
  }
};

QTEST_APPLESS_MAIN(TstVnLayers)
#include "tst_vn_layers.moc"
