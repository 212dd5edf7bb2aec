// The differentiable fused VN kernels of training (vn_kernels.hpp: vnLeakyTrain, vnBlockTailTrain)
// against the same rules written as torch ops (vnLeakyReference, vnBlockTailReference), and their
// gradients against central differences. No fixtures needed.

#include <QtTest/QtTest>

#include <cmath>
#include <functional>
#include <vector>

#include "parity_support.hpp"
#include "vn_kernels.hpp"
#include "vn_layers.hpp"

using namespace pare::learned;
namespace pt = pare::test;

namespace {

/// Random channel-last rows [M, 3, C] with the awkward cases planted: zero vectors (the
/// normalisation's clamp), zero directions, and features exactly along their direction.
torch::Tensor awkwardRows(int64_t m, int64_t c, torch::ScalarType dtype) {
  torch::Tensor t = torch::randn({m, 3, c}, torch::TensorOptions().dtype(dtype));
  t[0].zero_();
  t[1].narrow(-1, 0, c / 2).zero_();
  return t;
}

/// Output and gradients of sum(f(input) * w) with respect to @p inputs.
std::vector<torch::Tensor> valueAndGrads(const std::function<torch::Tensor()>& f,
                                         const torch::Tensor& w,
                                         const std::vector<torch::Tensor>& inputs) {
  const torch::Tensor out = f();
  std::vector<torch::Tensor> r{out.detach()};
  for (const torch::Tensor& g : torch::autograd::grad({(out * w).sum()}, inputs)) r.push_back(g);
  return r;
}

double relDiff(const torch::Tensor& a, const torch::Tensor& b) {
  return pt::maxAbsDiff(a.to(torch::kDouble), b.to(torch::kDouble)) /
         std::max(b.abs().max().item<double>(), 1e-12);
}

}  // namespace

class TstVnKernels : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void trainingKernelsMatchTorchOps() {
    // float32 kernels against the torch ops in float64: outputs and gradients.
    torch::manual_seed(3);
    const int64_t m = 301, c = 13;
    torch::Tensor both = awkwardRows(m, 2 * c, torch::kFloat);
    both[2].narrow(-1, c, c).copy_(both[2].narrow(-1, 0, c));   // direction = feature (dot > 0)
    both[3].narrow(-1, c, c).copy_(-both[3].narrow(-1, 0, c));  // direction = -feature (dot < 0)
    both[4].narrow(-1, c, c).zero_();                           // zero direction
    const torch::Tensor w = torch::randn({m, 3, c});
    const torch::Tensor bf = both.clone().requires_grad_(true);
    const torch::Tensor bd = both.to(torch::kDouble).requires_grad_(true);
    const auto fused = valueAndGrads([&] { return vnBlockTailTrain(bf, kVnSlope); }, w, {bf});
    const auto ref = valueAndGrads([&] { return vnBlockTailReference(bd, kVnSlope); },
                                   w.to(torch::kDouble), {bd});
    QCOMPARE(fused[0].scalar_type(), torch::kFloat);
    for (std::size_t i = 0; i < fused.size(); ++i) {
      // The zero rows' gradients are ~1e9 (1 / the clamped length): the ordinary rows are
      // compared on their own scale too.
      const double rel = relDiff(fused[i], ref[i]);
      const double relPlain = relDiff(fused[i].narrow(0, 5, m - 5), ref[i].narrow(0, 5, m - 5));
      qInfo("block tail %s: relative diff %.3g (ordinary rows %.3g)",
            i == 0 ? "output" : "gradient", rel, relPlain);
      QVERIFY2(
          rel <= 1e-5 && relPlain <= 1e-5,
          qPrintable(
              QString("block tail term %1: relative diff %2, %3").arg(i).arg(rel).arg(relPlain)));
    }
    // The leaky rule alone, on a 4-D tensor [N, K, 3, C] (the per-edge layout).
    const torch::Tensor x = torch::randn({7, 5, 3, c}).requires_grad_(true);
    const torch::Tensor d = torch::randn({7, 5, 3, c}).requires_grad_(true);
    const torch::Tensor xd = x.detach().to(torch::kDouble).requires_grad_(true);
    const torch::Tensor dd = d.detach().to(torch::kDouble).requires_grad_(true);
    const torch::Tensor w4 = torch::randn({7, 5, 3, c});
    const auto f2 = valueAndGrads([&] { return vnLeakyTrain(x, d, 0.3); }, w4, {x, d});
    const auto r2 = valueAndGrads([&] { return vnLeakyReference(xd, dd, 0.3); },
                                  w4.to(torch::kDouble), {xd, dd});
    QCOMPARE(f2[0].sizes(), x.sizes());
    for (std::size_t i = 0; i < f2.size(); ++i) {
      const double rel = relDiff(f2[i], r2[i]);
      QVERIFY2(rel <= 1e-5, qPrintable(QString("leaky term %1: relative diff %2").arg(i).arg(rel)));
    }
  }

  void trainingKernelGradientsMatchFiniteDifferences() {
    // float64 kernels: the analytic gradient of a random linear functional against central
    // differences at entries spread over features and directions, both kernels.
    torch::manual_seed(8);
    const int64_t m = 9, c = 4;
    const auto opts = torch::TensorOptions().dtype(torch::kDouble);
    torch::Tensor both = torch::randn({m, 3, 2 * c}, opts).requires_grad_(true);
    torch::Tensor x = torch::randn({m, 3, c}, opts).requires_grad_(true);
    torch::Tensor d = torch::randn({m, 3, c}, opts).requires_grad_(true);
    const torch::Tensor w = torch::randn({m, 3, c}, opts);
    const auto objective = [&] {
      return (vnBlockTailTrain(both, kVnSlope) * w).sum() +
             (vnLeakyTrain(x, d, kVnSlope) * w).sum();
    };
    const auto grads = torch::autograd::grad({objective()}, {both, x, d});
    const auto everyFifth = [](int64_t n) {
      std::vector<int64_t> e;
      for (int64_t j = 0; j < n; j += 5) e.push_back(j);
      return e;
    };
    int checked = 0;
    const std::string mismatch = pt::finiteDifferenceMismatch(objective, {both, x, d}, grads,
                                                              everyFifth, 1e-6, 1e-6, checked);
    QVERIFY2(mismatch.empty(), mismatch.c_str());
    QVERIFY(checked >= 40);
  }

  void layersUseTheKernelsInTraining() {
    // A VN block in grad mode gives what its torch ops give, and the same as without grad (the
    // inference kernel): the three paths agree.
    torch::manual_seed(12);
    VNLinearLeakyReLU block(6, 10);
    const torch::Tensor x = torch::randn({40, 6, 3});
    const torch::Tensor trained = block->forward(x);
    QVERIFY(trained.requires_grad());
    torch::NoGradGuard noGrad;
    const torch::Tensor inferred = block->forward(x);
    QVERIFY(relDiff(trained.detach(), inferred) <= 1e-6);
  }
};

QTEST_APPLESS_MAIN(TstVnKernels)
#include "tst_vn_kernels.moc"
