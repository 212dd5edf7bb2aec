// PARE-Conv blocks (parenet-spec.md §3.5-§3.8): unit parity of both implementations (fused
// inference kernel and differentiable reference ops) against the official code
// (fixtures/parity/units), their agreement, rotation equivariance and parameter counts.

#include <pare/error.hpp>

#include <QtTest/QtTest>

#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "pare_conv.hpp"
#include "parity_support.hpp"

using namespace pare::learned;
namespace pt = pare::test;

namespace {

/// Unit tolerance 1e-5, except for the geometric block: its unit fixture is ill-conditioned
/// (small vectors fed to VN-LeakyReLU and the VN block, README §7), so a change in the last bit of
/// the pooled vectors (3e-7, e.g. another GEMM summation order) moves the output by ~1e-4.
constexpr double kUnitTol = 1e-5;
constexpr double kGeometricUnitTol = 5e-4;

using pt::loadFixtureWeights;

struct UnitInputs {
  torch::Tensor q, s, sFeats, nbr, expected;
};

UnitInputs unitInputs(const std::string& unit) {
  const std::string d = "units/" + unit + "/";
  return {pt::fixture(d + "in_q_pts.npy"), pt::fixture(d + "in_s_pts.npy"),
          pt::fixture(d + "in_s_feats.npy"), pt::fixture(d + "in_neighbor_indices.npy"),
          pt::fixture(d + "out_y.npy")};
}

const ConvImplementation kImplementations[] = {ConvImplementation::Fused,
                                               ConvImplementation::Reference};

const char* implName(ConvImplementation impl) {
  return impl == ConvImplementation::Fused ? "fused" : "reference";
}

torch::Tensor randomRotation(uint64_t seed) {
  torch::manual_seed(seed);
  torch::Tensor q = std::get<0>(torch::linalg::qr(torch::randn({3, 3}, torch::kDouble)));
  if (torch::det(q).item<double>() < 0) q = -q;  // a proper rotation
  return q.to(torch::kFloat);
}

void checkResBlockUnit(const std::string& unit, int64_t in, int64_t out, bool linear) {
  PARE_REQUIRE_FIXTURES("units/" + unit);
  PareConvResBlock block(in, out, linear);
  loadFixtureWeights(*block, pt::parityDir() / "units" / unit);
  block->eval();
  const UnitInputs u = unitInputs(unit);
  torch::NoGradGuard noGrad;
  for (const ConvImplementation impl : kImplementations) {
    block->setImplementation(impl);
    block->setQueryChunk(7);  // several chunks in the reference path
    const torch::Tensor y = block->forward(u.q, u.s, u.sFeats, u.nbr);
    qInfo("%s %s: max |diff| %.3g", unit.c_str(), implName(impl), pt::maxAbsDiff(y, u.expected));
    QVERIFY2(pt::maxAbsDiff(y, u.expected) <= kUnitTol,
             qPrintable(QString("%1: %2").arg(
                 implName(impl), QString::fromStdString(pt::describeDiff(y, u.expected)))));
  }
}

}  // namespace

class TstPareConv : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void pareConvBlockUnit() {
    PARE_REQUIRE_FIXTURES("units/pare_conv_block");
    PareConvBlock block(32);
    loadFixtureWeights(*block, pt::parityDir() / "units/pare_conv_block");
    block->eval();
    const UnitInputs u = unitInputs("pare_conv_block");
    torch::NoGradGuard noGrad;
    for (const ConvImplementation impl : kImplementations) {
      block->setImplementation(impl);
      const torch::Tensor y = block->forward(u.q, u.s, u.sFeats, u.nbr);
      qInfo("pare_conv_block %s: max |diff| %.3g", implName(impl), pt::maxAbsDiff(y, u.expected));
      QVERIFY2(pt::maxAbsDiff(y, u.expected) <= kGeometricUnitTol,
               qPrintable(QString("%1: %2").arg(
                   implName(impl), QString::fromStdString(pt::describeDiff(y, u.expected)))));
    }
  }

  void resBlockLinearShortcutUnit() {
    checkResBlockUnit("pare_conv_resblock_linear_shortcut", 32, 64, true);
  }

  void resBlockIdentityShortcutUnit() {
    checkResBlockUnit("pare_conv_resblock_identity_shortcut", 64, 64, false);
  }

  void autoPicksImplementation() {
    PareConvResBlock block(8, 16, true);
    block->eval();
    {
      torch::NoGradGuard noGrad;
      QVERIFY(block->usesFused());
    }
    QVERIFY(!block->usesFused());  // grad mode on: differentiable path
    block->train();
    torch::NoGradGuard noGrad;
    QVERIFY(!block->usesFused());
  }

  void referencePathIsDifferentiable() {
    torch::manual_seed(5);
    PareConvResBlock block(8, 16, true);
    const torch::Tensor pts = torch::rand({50, 3});
    const torch::Tensor nbr = torch::randint(0, 50, {50, 6}, torch::kLong);
    block->forward(pts, pts, torch::randn({50, 8, 3}), nbr).sum().backward();
    QVERIFY(block->weightbank.grad().defined());
    QVERIFY(block->weightbank.grad().abs().sum().item<double>() > 0.0);
  }

  void trainingGradientsMatchFiniteDifferences() {
    // The training path (checkpointed kernel assembly, CorrelationNet with batch statistics, VN
    // layers) in double precision: analytic gradients of a random linear functional of the
    // output against central differences, for entries of every parameter and of the input
    // features. A backward that dropped or mis-scaled a term would be off by O(1).
    torch::manual_seed(31);
    PareConvBlock geo(8);
    PareConvResBlock res(6, 8, true);
    geo->to(torch::kDouble);
    res->to(torch::kDouble);
    geo->train();
    res->train();
    geo->setQueryChunk(7);  // several chunks, so the per-chunk recomputation is exercised
    res->setQueryChunk(7);
    const auto opts = torch::TensorOptions().dtype(torch::kDouble);
    const torch::Tensor support = torch::rand({40, 3}, opts);
    const torch::Tensor queries = support.slice(0, 0, 18);
    const torch::Tensor nbr = torch::randint(0, 40, {18, 9}, torch::kLong);
    torch::Tensor feats = torch::randn({40, 6, 3}, opts).requires_grad_(true);
    const torch::Tensor wGeo = torch::randn({18, 8, 3}, opts),
                        wRes = torch::randn({18, 8, 3}, opts);
    const auto objective = [&] {
      return (geo->forward(queries, support, {}, nbr) * wGeo).sum() +
             (res->forward(queries, support, feats, nbr) * wRes).sum();
    };
    std::vector<torch::Tensor> params;
    for (auto& p : geo->parameters()) params.push_back(p);
    for (auto& p : res->parameters()) params.push_back(p);
    params.push_back(feats);
    for (auto& p : params) p.mutable_grad() = torch::Tensor();
    objective().backward();
    std::vector<torch::Tensor> analytic;
    for (auto& p : params) {
      QVERIFY(p.grad().defined());
      analytic.push_back(p.grad().clone());
    }
    const auto ends = [](int64_t n) { return std::vector<int64_t>{0, n / 2, n - 1}; };
    int checked = 0;
    const std::string mismatch =
        pt::finiteDifferenceMismatch(objective, params, analytic, ends, 1e-6, 1e-5, checked);
    QVERIFY2(mismatch.empty(), mismatch.c_str());
    QVERIFY(checked >= 30);
  }

  void trainingKernelMatchesReferenceOps() {
    // The training kernels (default in grad mode) against the checkpointed torch ops
    // (ConvImplementation::Reference): outputs and every gradient, float32, both block types.
    torch::manual_seed(41);
    PareConvBlock geo(32);
    PareConvResBlock res(16, 32, true);
    geo->train();
    res->train();
    const torch::Tensor support = torch::rand({300, 3});
    const torch::Tensor queries = support.slice(0, 0, 120);
    const torch::Tensor nbr = torch::randint(0, 300, {120, 35}, torch::kLong);
    const torch::Tensor feats = torch::randn({300, 16, 3});
    const torch::Tensor w = torch::randn({120, 32, 3});
    std::vector<torch::Tensor> outs, grads;
    for (const ConvImplementation impl :
         {ConvImplementation::Auto, ConvImplementation::Reference}) {
      geo->setImplementation(impl);
      res->setImplementation(impl);
      for (auto& p : geo->parameters()) p.mutable_grad() = torch::Tensor();
      for (auto& p : res->parameters()) p.mutable_grad() = torch::Tensor();
      const torch::Tensor a = geo->forward(queries, support, {}, nbr);
      const torch::Tensor b = res->forward(queries, support, feats, nbr);
      ((a * w).sum() + (b * w).sum()).backward();
      outs.push_back(torch::cat({a.flatten(), b.flatten()}));
      std::vector<torch::Tensor> g;
      for (auto& p : geo->parameters()) g.push_back(p.grad().flatten());
      for (auto& p : res->parameters()) g.push_back(p.grad().flatten());
      grads.push_back(torch::cat(g));
    }
    PARE_EXPECT_TENSOR_NEAR(outs[0], outs[1], 1e-4);  // float32, other summation order
    const double scale = grads[1].abs().max().item<double>();
    QVERIFY(scale > 0.0);
    QVERIFY2(
        pt::maxAbsDiff(grads[0], grads[1]) <= 1e-4 * scale,
        qPrintable(
            QString("max grad diff %1 of %2").arg(pt::maxAbsDiff(grads[0], grads[1])).arg(scale)));
  }

  void fusedMatchesReferenceOnRandomInputs() {
    torch::manual_seed(21);
    PareConvResBlock block(24, 48, true);
    block->eval();
    const torch::Tensor support = torch::rand({400, 3});
    const torch::Tensor queries = torch::rand({90, 3});
    const torch::Tensor nbr = torch::randint(0, 400, {90, 35}, torch::kLong);
    const torch::Tensor feats = torch::randn({400, 24, 3});
    torch::NoGradGuard noGrad;
    block->setImplementation(ConvImplementation::Fused);
    const torch::Tensor a = block->forward(queries, support, feats, nbr);
    block->setImplementation(ConvImplementation::Reference);
    const torch::Tensor b = block->forward(queries, support, feats, nbr);
    PARE_EXPECT_TENSOR_NEAR(a, b, 1e-4);
  }

  void blocksAreEquivariant() {
    torch::manual_seed(22);
    PareConvBlock geo(32);
    PareConvResBlock res(32, 64, true);
    geo->eval();
    res->eval();
    const torch::Tensor support = torch::rand({300, 3});
    const torch::Tensor queries = support.slice(0, 0, 80);
    const torch::Tensor nbr = torch::randint(0, 300, {80, 20}, torch::kLong);
    const torch::Tensor r = randomRotation(7351);
    const auto rot = [&r](const torch::Tensor& t) { return torch::matmul(t, r.t()); };
    torch::NoGradGuard noGrad;
    const torch::Tensor f =
        geo->forward(support, support, {}, torch::randint(0, 300, {300, 20}, torch::kLong));
    for (const ConvImplementation impl : kImplementations) {
      geo->setImplementation(impl);
      res->setImplementation(impl);
      const torch::Tensor g0 = geo->forward(queries, support, {}, nbr);
      const torch::Tensor g1 = geo->forward(rot(queries), rot(support), {}, nbr);
      QVERIFY2(pt::maxAbsDiff(g1, rot(g0)) <= 1e-4 * g0.abs().max().item<double>(), implName(impl));
      const torch::Tensor y0 = res->forward(queries, support, f, nbr);
      const torch::Tensor y1 = res->forward(rot(queries), rot(support), rot(f), nbr);
      QVERIFY2(pt::maxAbsDiff(y1, rot(y0)) <= 1e-4 * y0.abs().max().item<double>(), implName(impl));
    }
  }

  void rejectsBadInputs() {
    PareConvResBlock block(8, 8, false);
    block->eval();
    torch::NoGradGuard noGrad;
    const torch::Tensor pts = torch::rand({10, 3});
    const torch::Tensor feats = torch::randn({10, 8, 3});
    QVERIFY_THROWS_EXCEPTION(
        pare::InvalidInput,
        block->forward(pts, pts, feats, torch::full({10, 4}, 10, torch::kLong)));
    QVERIFY_THROWS_EXCEPTION(
        pare::InvalidInput,
        block->forward(pts, pts, torch::randn({10, 7, 3}), torch::zeros({10, 4}, torch::kLong)));
    QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, PareConvResBlock(8, 16, false));
  }

  void parameterCounts() {
    // Spec §9: geometric block 108 + 3·4h + h² + 2hC'; ResBlock 108 + (2D+1)·4h + h² + 2hC' (+
    // D·C').
    QCOMPARE(countParameters(*PareConvBlock(32)), int64_t{1580});
    QCOMPARE(countParameters(*PareConvResBlock(32, 64, true)), int64_t{15596});
    QCOMPARE(countParameters(*PareConvResBlock(64, 64, false)), int64_t{21740});
    QCOMPARE(countParameters(*PareConvResBlock(64, 128, true)), int64_t{61804});
    QCOMPARE(countParameters(*PareConvResBlock(128, 128, false)), int64_t{86380});
    QCOMPARE(countParameters(*PareConvResBlock(128, 256, true)), int64_t{246380});
    QCOMPARE(countParameters(*PareConvResBlock(256, 256, false)), int64_t{344684});
  }
};

QTEST_APPLESS_MAIN(TstPareConv)
#include "tst_pare_conv.moc"
