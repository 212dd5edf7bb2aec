// PARE-Net training targets and losses (spec §6) on hand-made tiny inputs with hand-computed
// values, GT node correspondences against the parity fixture, and gradients against finite
// differences.
#include <cmath>

#include "losses.hpp"
#include "parity_support.hpp"

using namespace pare;
using learned::GtNodeCorrespondences;

namespace {

torch::Tensor t2(std::initializer_list<std::initializer_list<float>> rows) {
  std::vector<float> v;
  int64_t r = 0, c = 0;
  for (const auto& row : rows) {
    c = static_cast<int64_t>(row.size());
    v.insert(v.end(), row.begin(), row.end());
    ++r;
  }
  return torch::from_blob(v.data(), {r, c}, torch::kFloat32).clone();
}

/// One patch pair: ref slots at (0,0,0), (1,0,0); src slots at (0,0,0.01), (5,0,0); identity GT.
learned::PatchPairMaps tinyMaps(const ParenetConfig& c) {
  const torch::Tensor ref = t2({{0, 0, 0}, {1, 0, 0}}).unsqueeze(0);
  const torch::Tensor src = t2({{0, 0, 0.01f}, {5, 0, 0}}).unsqueeze(0);
  const torch::Tensor masks = torch::ones({1, 2}, torch::kBool);
  return learned::patchPairMaps(ref, src, masks, masks, torch::eye(4), c);
}

}  // namespace

class TestLosses : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void circleLossHandComputed();
  void circleLossEmptyIsZero();
  void patchMapsAndPointMatchingLoss();
  void rotationLossHandComputed();
  void gtNodeCorrespondencesMatchFixture();
  void gradientsMatchFiniteDifferences();
};

void TestLosses::circleLossHandComputed() {
  // r0 = (1,0), r1 = (0,1); s0 = (0.875, sqrt(1-0.875²)), s1 = (0,1): d00 = 0.5, d01 = √2,
  // d10 = 1.01575, d11 = 0. Overlap (0,0) = 0.5 is positive, (1,1) = 0.05 is neither positive
  // (> 0.1) nor negative (== 0). Only row 0 and column 0 have both a positive and a negative.
  // Row 0: w+ = (0.5-0.1)·√0.5, L+ = lse(24·0.4·w+, 0), w- = max(0, 1.4-√2) = 0, L- = lse(0, 0);
  // column 0: L+ the same, w-(1,0) = 1.4-1.01575, L- = lse(0, 24·(1.4-1.01575)·w-).
  // ℓ_row0 = softplus(L+ + L-)/24 = 0.145962141, ℓ_col0 = 0.264713353 (worked with a pocket
  // calculator in Python); loss = (0.145962141 + 0.264713353) / 2 = 0.205337747.
  const ParenetConfig c;
  const float s = std::sqrt(1.0f - 0.875f * 0.875f);
  const torch::Tensor ref = t2({{1, 0}, {0, 1}}), src = t2({{0.875f, s}, {0, 1}});
  GtNodeCorrespondences gt{torch::tensor({0, 0, 1, 1}, torch::kLong).view({2, 2}),
                           torch::tensor({0.5f, 0.05f})};
  const double loss = learned::coarseCircleLoss(ref, src, gt, 2, 2, c).item<double>();
  QVERIFY2(std::abs(loss - 0.205337747) < 1e-6, qPrintable(QString::number(loss, 'g', 10)));
}

void TestLosses::circleLossEmptyIsZero() {
  const ParenetConfig c;
  GtNodeCorrespondences none{torch::empty({0, 2}, torch::kLong), torch::empty({0})};
  const torch::Tensor f = t2({{1, 0}, {0, 1}});
  QCOMPARE(learned::coarseCircleLoss(f, f, none, 2, 2, c).item<double>(),
           0.0);  // no positives anywhere
}

void TestLosses::patchMapsAndPointMatchingLoss() {
  const ParenetConfig c;  // r_pos 0.05, r_neg 0.2
  const auto maps = tinyMaps(c);
  QCOMPARE(maps.positive.sum().item<int64_t>(), int64_t(1));
  QVERIFY(maps.positive[0][0][0].item<bool>());
  QCOMPARE(maps.negative.sum().item<int64_t>(), int64_t(3));  // (0,1) 5 m, (1,0) 1 m, (1,1) 4 m
  // Z = [[0.5, 0.1], [0.2, 0.3]], σ_ref = (0.9, 0.4), σ_src = (0.8, 0.3); unmatched: ref slot 1 and
  // src slot 1. L = -(log 0.5 + ½ log 0.6 + ½ log 0.7) = 1.126896994.
  const torch::Tensor z = t2({{0.5f, 0.1f}, {0.2f, 0.3f}}).unsqueeze(0);
  const torch::Tensor masks = torch::ones({1, 2}, torch::kBool);
  const double l =
      learned::pointMatchingLoss(z, maps, masks, masks, t2({{0.9f, 0.4f}}), t2({{0.8f, 0.3f}}))
          .item<double>();
  QVERIFY2(std::abs(l - 1.126896994) < 1e-6, qPrintable(QString::number(l, 'g', 10)));
}

void TestLosses::rotationLossHandComputed() {
  // One channel. R_gt = 90° about z. a = ((1,0,0), (0,1,0)), b = ((1,0,0), (0,-1,0)), so
  // R b = ((0,1,0), (1,0,0)). Positive (0,0): δ = √2 -> √2 - 0.1 = 1.314213562. Negatives:
  // (0,1) δ = 0 -> 1.4; (1,0) δ = 0 -> 1.4; (1,1) δ = √2 -> max(0, 1.4 - √2) = 0; mean 0.933333333.
  const ParenetConfig c;
  const auto maps = tinyMaps(c);
  const torch::Tensor a = t2({{1, 0, 0}, {0, 1, 0}}).view({1, 2, 1, 3});
  const torch::Tensor b = t2({{1, 0, 0}, {0, -1, 0}}).view({1, 2, 1, 3});
  const torch::Tensor R = t2({{0, -1, 0}, {1, 0, 0}, {0, 0, 1}});
  const double l = learned::rotationLoss(a, b, maps, R, c).item<double>();
  QVERIFY2(std::abs(l - (1.314213562 + 0.933333333)) < 1e-6,
           qPrintable(QString::number(l, 'g', 10)));
}

void TestLosses::gtNodeCorrespondencesMatchFixture() {
  PARE_REQUIRE_FIXTURES("3dmatch/partition");
  const ParenetConfig c;
  const torch::Tensor p1 = test::fixture("3dmatch/inputs/points_l1.npy");
  const torch::Tensor p3 = test::fixture("3dmatch/inputs/points_l3.npy");
  const int64_t n1 = test::fixture("3dmatch/inputs/lengths_l1.npy")[0].item<int64_t>();
  const int64_t n3 = test::fixture("3dmatch/inputs/lengths_l3.npy")[0].item<int64_t>();
  const auto knnPoints = [](const torch::Tensor& pts, const torch::Tensor& idx) {
    const torch::Tensor padded = torch::cat({pts, torch::zeros({1, 3})}, 0);
    return padded.index_select(0, idx.reshape({-1})).view({idx.size(0), idx.size(1), 3});
  };
  const torch::Tensor refIdx = test::fixture("3dmatch/partition/ref_node_knn_indices.npy");
  const torch::Tensor srcIdx = test::fixture("3dmatch/partition/src_node_knn_indices.npy");
  const GtNodeCorrespondences gt = learned::gtNodeCorrespondences(
      p3.narrow(0, 0, n3), p3.narrow(0, n3, p3.size(0) - n3),
      knnPoints(p1.narrow(0, 0, n1), refIdx), knnPoints(p1.narrow(0, n1, p1.size(0) - n1), srcIdx),
      test::fixture("3dmatch/partition/ref_node_knn_masks.npy"),
      test::fixture("3dmatch/partition/src_node_knn_masks.npy"),
      test::fixture("3dmatch/partition/ref_node_masks.npy"),
      test::fixture("3dmatch/partition/src_node_masks.npy"),
      test::fixture("3dmatch/inputs/transform_gt.npy"), c.gtMatchingRadius);
  const torch::Tensor expected = test::fixture("3dmatch/partition/gt_node_corr_indices.npy");
  QCOMPARE(gt.indices.sizes(), expected.sizes());
  QVERIFY(torch::equal(gt.indices, expected));
  PARE_EXPECT_TENSOR_NEAR(gt.overlaps, test::fixture("3dmatch/partition/gt_node_corr_overlaps.npy"),
                          1e-6);
}

void TestLosses::gradientsMatchFiniteDifferences() {
  // Double precision, random inputs: analytic gradient of each loss vs central differences.
  torch::manual_seed(3);
  const ParenetConfig c;
  const auto maps = tinyMaps(c);
  const auto check = [](const std::function<torch::Tensor(const torch::Tensor&)>& f,
                        torch::Tensor x, const char* what) {
    x = x.to(torch::kDouble).detach().requires_grad_(true);
    const torch::Tensor y = f(x);
    y.backward();
    const torch::Tensor g = x.grad().clone();
    const double h = 1e-6;
    auto flat = x.detach().clone().view({-1});
    for (int64_t i = 0; i < flat.numel(); ++i) {
      const double v = flat[i].item<double>();
      flat[i] = v + h;
      const double up = f(flat.view(x.sizes())).item<double>();
      flat[i] = v - h;
      const double down = f(flat.view(x.sizes())).item<double>();
      flat[i] = v;
      const double fd = (up - down) / (2 * h);
      QVERIFY2(std::abs(fd - g.view({-1})[i].item<double>()) < 1e-5 * std::max(1.0, std::abs(fd)),
               what);
    }
  };
  // The circle loss is left out on purpose: its pair weights are detached (spec §6.2), so its
  // true gradient differs from central differences by design; circleLossHandComputed pins it.
  const torch::Tensor masks = torch::ones({1, 2}, torch::kBool);
  check(
      [&](const torch::Tensor& z) {
        return learned::pointMatchingLoss(torch::sigmoid(z), maps, masks, masks,
                                          torch::sigmoid(z[0]), torch::sigmoid(z[0].t()));
      },
      torch::randn({1, 2, 2}), "point matching loss");
  const torch::Tensor b = torch::randn({1, 2, 3, 3}, torch::kDouble);
  const torch::Tensor R = torch::eye(3, torch::kDouble);
  check([&](const torch::Tensor& a) { return learned::rotationLoss(a, b, maps, R, c); },
        torch::randn({1, 2, 3, 3}), "rotation loss");
}

QTEST_APPLESS_MAIN(TestLosses)
#include "tst_losses.moc"
