// Parity and synthetic tests of the hypothesis proposer: correspondence sets H and V,
// feature-based hypotheses, selection and weighted-Procrustes refinement (spec §5.3-§5.6, §12).

#include <pare/error.hpp>
#include <pare/learned/parenet_config.hpp>

#include <QElapsedTimer>

#include <cmath>

#include "hypothesis_proposer.hpp"
#include "parity_support.hpp"

using pare::test::fixture;

namespace {

using pare::test::cloudRows;
using pare::test::gatherPaddedRows;
using pare::test::padded;

/// Proposer inputs of one fixture config, rebuilt as README §3 describes.
struct ProposerInputs {
  torch::Tensor scores, refPoints, srcPoints, refMasks, srcMasks, refIdx, srcIdx;
  torch::Tensor refEquivCloud, srcEquivCloud;  // [N + 1, 64, 3] (3DMatch only)
};

ProposerInputs loadInputs(const std::string& cfg) {
  ProposerInputs in;
  const std::string pm = cfg + "/point_matching/";
  in.refMasks = fixture(pm + "ref_knn_masks.npy");
  in.srcMasks = fixture(pm + "src_knn_masks.npy");
  const auto valid = in.refMasks.unsqueeze(2).logical_and(in.srcMasks.unsqueeze(1));
  in.scores = torch::zeros(valid.sizes(), torch::kFloat)
                  .masked_scatter_(valid, fixture(pm + "matching_scores_valid_values.npy"));
  const auto n1 = fixture(cfg + "/inputs/lengths_l1.npy"),
             l1 = fixture(cfg + "/inputs/points_l1.npy");
  in.refIdx = fixture(cfg + "/partition/ref_node_knn_indices.npy")
                  .index_select(0, fixture(cfg + "/coarse/ref_node_corr_indices.npy"));
  in.srcIdx = fixture(cfg + "/partition/src_node_knn_indices.npy")
                  .index_select(0, fixture(cfg + "/coarse/src_node_corr_indices.npy"));
  in.refPoints = gatherPaddedRows(padded(cloudRows(l1, n1, true)), in.refIdx);
  in.srcPoints = gatherPaddedRows(padded(cloudRows(l1, n1, false)), in.srcIdx);
  const auto feats = fixture(cfg + "/backbone/feats_l1.npy");
  if (feats.size(0) == l1.size(0)) {  // KITTI stores only every 16th row
    in.refEquivCloud = padded(cloudRows(feats, n1, true));
    in.srcEquivCloud = padded(cloudRows(feats, n1, false));
  }
  return in;
}

torch::Tensor rotationZ(double a) {
  return torch::tensor(
             {std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0})
      .reshape({3, 3});
}

/// A generic rotation (product of three axis rotations), float32.
torch::Tensor someRotation(double a, double b, double c) {
  const auto rz = rotationZ(a);
  const auto rx =
      torch::tensor({1.0, 0.0, 0.0, 0.0, std::cos(b), -std::sin(b), 0.0, std::sin(b), std::cos(b)})
          .reshape({3, 3});
  return torch::matmul(torch::matmul(rz, rx), rotationZ(c)).to(torch::kFloat);
}

double msSince(const QElapsedTimer& t) { return static_cast<double>(t.nsecsElapsed()) / 1e6; }

}  // namespace

class TestProposer : public QObject {
  Q_OBJECT

private:
  void checkSets(const std::string& cfg, const ProposerInputs& in,
                 const pare::ParenetConfig& config);
  void checkSelection(const std::string& cfg, const pare::learned::ProposerOutput& out);

private Q_SLOTS:
  void fullChain3dmatch();
  void cloudFeatures3dmatch();
  void setsAndSelectionKitti();
  void hypothesesRecoverRotation();
  void mirroredFeaturesGiveRotation();
  void procrustesRecoversTransform();
  void procrustesIgnoresNegativeWeights();
  void emptyVoters();
  void emptyDenseSet();
  void unionVoters();
  void rejectsBadShapes();
};

void TestProposer::checkSets(const std::string& cfg, const ProposerInputs& in,
                             const pare::ParenetConfig& config) {
  const auto sets =
      pare::learned::correspondenceSets(in.scores, in.refMasks, in.srcMasks, config.fineTopK,
                                        config.confidenceThreshold, config.numHypotheses);
  PARE_EXPECT_TENSOR_NEAR(sets.dense, fixture(cfg + "/fine/corr_triplets.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(sets.voters, fixture(cfg + "/fine/voter_triplets.npy"), 0.0);
}

void TestProposer::checkSelection(const std::string& cfg,
                                  const pare::learned::ProposerOutput& out) {
  const std::string f = cfg + "/fine/";
  PARE_EXPECT_TENSOR_NEAR(out.inlierRatio, fixture(f + "inlier_ratio.npy"), 0.0);
  QCOMPARE(out.best, fixture(f + "best_hypothesis_index.npy")[0].item<int64_t>());
  QCOMPARE(static_cast<int>(out.refineWeights.size()), 5);
  QCOMPARE(static_cast<int>(out.refineTransforms.size()), 5);
  for (int i = 0; i < 5; ++i) {
    const std::string r = f + "refine" + std::to_string(i);
    PARE_EXPECT_TENSOR_NEAR(out.refineWeights[i], fixture(r + "_weights.npy"), 1e-4);
    PARE_EXPECT_TENSOR_NEAR(out.refineTransforms[i], fixture(r + "_transform.npy"), 1e-4);
  }
  PARE_EXPECT_TENSOR_NEAR(out.estimatedTransform, fixture(f + "estimated_transform.npy"), 1e-4);
  qInfo("%s: best %lld, refine weights max |diff| %.3g, estimated transform max |diff| %.3g",
        cfg.c_str(), static_cast<long long>(out.best),
        pare::test::maxAbsDiff(out.refineWeights[0], fixture(f + "refine0_weights.npy")),
        pare::test::maxAbsDiff(out.estimatedTransform, fixture(f + "estimated_transform.npy")));
}

void TestProposer::fullChain3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/fine");
  torch::NoGradGuard noGrad;
  const auto config = pare::parenetConfigByName("3dmatch");
  const ProposerInputs in = loadInputs("3dmatch");
  PARE_EXPECT_TENSOR_NEAR(in.refPoints, fixture("3dmatch/point_matching/ref_knn_points.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(in.srcPoints, fixture("3dmatch/point_matching/src_knn_points.npy"), 0.0);
  const auto refEq = gatherPaddedRows(in.refEquivCloud, in.refIdx),
             srcEq = gatherPaddedRows(in.srcEquivCloud, in.srcIdx);
  checkSets("3dmatch", in, config);

  QElapsedTimer t;
  t.start();
  const auto out =
      pare::learned::proposeAndRefine(in.scores, in.refPoints, in.srcPoints, in.refMasks,
                                      in.srcMasks, in.refIdx, in.srcIdx, refEq, srcEq, config);
  const double totalMs = msSince(t);
  const std::string f = "3dmatch/fine/";
  PARE_EXPECT_TENSOR_NEAR(out.corrTriplets, fixture(f + "corr_triplets.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.voterTriplets, fixture(f + "voter_triplets.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.refCorrPointIndices, fixture(f + "ref_corr_point_indices.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.srcCorrPointIndices, fixture(f + "src_corr_point_indices.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.refCorrPoints, fixture(f + "ref_corr_points.npy"), 1e-6);
  PARE_EXPECT_TENSOR_NEAR(out.srcCorrPoints, fixture(f + "src_corr_points.npy"), 1e-6);
  PARE_EXPECT_TENSOR_NEAR(out.corrScores, fixture(f + "corr_scores.npy"), 1e-6);
  PARE_EXPECT_TENSOR_NEAR(out.hypotheses, fixture(f + "hypotheses.npy"), 1e-4);
  qInfo("3dmatch hypotheses max |diff| %.3g",
        pare::test::maxAbsDiff(out.hypotheses, fixture(f + "hypotheses.npy")));
  checkSelection("3dmatch", out);

  // Per-function timings on the fixture (H = 2000, V = 482).
  const auto tri = out.corrTriplets;
  t.restart();
  const auto sets =
      pare::learned::correspondenceSets(in.scores, in.refMasks, in.srcMasks, config.fineTopK,
                                        config.confidenceThreshold, config.numHypotheses);
  const double setsMs = msSince(t);
  const auto slot = [](const torch::Tensor& table, const torch::Tensor& p, const torch::Tensor& s) {
    return table.reshape({-1, table.size(2), 3}).index_select(0, p * table.size(1) + s);
  };
  const auto a = slot(srcEq, tri.select(1, 0), tri.select(1, 2)),
             b = slot(refEq, tri.select(1, 0), tri.select(1, 1));
  t.restart();
  const auto hyps =
      pare::learned::hypothesesFromFeatures(b, a, out.refCorrPoints, out.srcCorrPoints);
  const double hypMs = msSince(t);
  const auto vRef = in.refPoints.reshape({-1, 3}).index_select(
      0, sets.voters.select(1, 0) * 64 + sets.voters.select(1, 1));
  const auto vSrc = in.srcPoints.reshape({-1, 3}).index_select(
      0, sets.voters.select(1, 0) * 64 + sets.voters.select(1, 2));
  t.restart();
  const auto ir = pare::learned::inlierRatios(hyps, vRef, vSrc, config.acceptanceRadius);
  const double irMs = msSince(t);
  t.restart();
  const auto procrustes = pare::learned::weightedProcrustes(vSrc, vRef, out.refineWeights[0]);
  const double procMs = msSince(t);
  PARE_EXPECT_TENSOR_NEAR(procrustes, out.refineTransforms[0], 0.0);
  PARE_EXPECT_TENSOR_NEAR(ir, out.inlierRatio, 0.0);
  qInfo(
      "3dmatch proposer timings [ms]: proposeAndRefine total %.1f; correspondenceSets %.1f, "
      "hypothesesFromFeatures(2000) %.1f, inlierRatios(2000 x %lld) %.1f, one weightedProcrustes "
      "%.2f",
      totalMs, setsMs, hypMs, static_cast<long long>(vRef.size(0)), irMs, procMs);
}

void TestProposer::cloudFeatures3dmatch() {
  // Per-cloud [N + 1, De, 3] features (gathered through the knn indices) give the same result.
  PARE_REQUIRE_FIXTURES("3dmatch/fine");
  torch::NoGradGuard noGrad;
  const auto config = pare::parenetConfigByName("3dmatch");
  const ProposerInputs in = loadInputs("3dmatch");
  const auto out = pare::learned::proposeAndRefine(in.scores, in.refPoints, in.srcPoints,
                                                   in.refMasks, in.srcMasks, in.refIdx, in.srcIdx,
                                                   in.refEquivCloud, in.srcEquivCloud, config);
  PARE_EXPECT_TENSOR_NEAR(out.hypotheses, fixture("3dmatch/fine/hypotheses.npy"), 1e-4);
  PARE_EXPECT_TENSOR_NEAR(out.estimatedTransform, fixture("3dmatch/fine/estimated_transform.npy"),
                          1e-4);
}

void TestProposer::setsAndSelectionKitti() {
  // KITTI stores feats_l1 only every 16th row: check the sets, points and scores, then feed the
  // stored hypotheses to selection + refinement (2-way argmax tie: the first one wins).
  PARE_REQUIRE_FIXTURES("kitti/fine");
  torch::NoGradGuard noGrad;
  const auto config = pare::parenetConfigByName("kitti");
  const ProposerInputs in = loadInputs("kitti");
  checkSets("kitti", in, config);
  const int64_t k = in.scores.size(1);
  const auto zeros =
      torch::zeros({in.refIdx.size(0), k, 1, 3});  // features: hypotheses are replaced below
  auto out =
      pare::learned::proposeAndRefine(in.scores, in.refPoints, in.srcPoints, in.refMasks,
                                      in.srcMasks, in.refIdx, in.srcIdx, zeros, zeros, config);
  const std::string f = "kitti/fine/";
  PARE_EXPECT_TENSOR_NEAR(out.corrTriplets, fixture(f + "corr_triplets.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.voterTriplets, fixture(f + "voter_triplets.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.refCorrPointIndices, fixture(f + "ref_corr_point_indices.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.srcCorrPointIndices, fixture(f + "src_corr_point_indices.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(out.refCorrPoints, fixture(f + "ref_corr_points.npy"), 1e-6);
  PARE_EXPECT_TENSOR_NEAR(out.srcCorrPoints, fixture(f + "src_corr_points.npy"), 1e-6);
  PARE_EXPECT_TENSOR_NEAR(out.corrScores, fixture(f + "corr_scores.npy"), 1e-6);

  // Hypotheses of the correspondences whose two L1 rows are among the stored every-16th rows.
  const auto n1 = fixture("kitti/inputs/lengths_l1.npy");
  const auto refRow = out.refCorrPointIndices,
             srcRow = out.srcCorrPointIndices + n1[0].item<int64_t>();
  const auto usable =
      torch::nonzero(refRow.remainder(16).eq(0).logical_and(srcRow.remainder(16).eq(0)))
          .reshape({-1});
  if (usable.numel() > 0) {
    const auto feats16 = fixture("kitti/backbone/feats_l1.npy");
    const auto hyp = pare::learned::hypothesesFromFeatures(
        feats16.index_select(0, refRow.index_select(0, usable).div(16, "floor")),
        feats16.index_select(0, srcRow.index_select(0, usable).div(16, "floor")),
        out.refCorrPoints.index_select(0, usable), out.srcCorrPoints.index_select(0, usable));
    PARE_EXPECT_TENSOR_NEAR(hyp, fixture(f + "hypotheses.npy").index_select(0, usable), 1e-4);
  }
  qInfo("kitti: %lld of %lld hypotheses checkable from the stored feats_l1 rows",
        static_cast<long long>(usable.numel()), static_cast<long long>(refRow.numel()));

  const auto v = out.voterTriplets;
  const auto vRef =
      in.refPoints.reshape({-1, 3}).index_select(0, v.select(1, 0) * k + v.select(1, 1));
  const auto vSrc =
      in.srcPoints.reshape({-1, 3}).index_select(0, v.select(1, 0) * k + v.select(1, 2));
  const auto vScores = in.scores.reshape({-1}).index_select(
      0, (v.select(1, 0) * k + v.select(1, 1)) * k + v.select(1, 2));
  pare::learned::selectAndRefine(fixture(f + "hypotheses.npy"), vRef, vSrc, vScores, config, out);
  const auto ir = out.inlierRatio;
  QCOMPARE(ir.eq(ir.max()).sum().item<int64_t>(), int64_t{2});
  checkSelection("kitti", out);
}

void TestProposer::hypothesesRecoverRotation() {
  torch::manual_seed(5);
  const auto r = someRotation(0.7, -1.1, 2.3);
  const auto a = torch::randn({4, 64, 3});
  const auto b = torch::matmul(a, r.t());  // B = A Rᵀ: every vector rotated by R
  const auto rot = pare::learned::rotationsFromFeatures(b, a);
  for (int64_t i = 0; i < 4; ++i) PARE_EXPECT_TENSOR_NEAR(rot[i], r, 1e-5);
  PARE_EXPECT_TENSOR_NEAR(torch::det(rot), torch::ones({4}), 1e-5);
  const auto p = torch::randn({4, 3}), t = torch::tensor({0.5f, -2.0f, 3.0f});
  const auto q = torch::matmul(p, r.t()) + t;
  const auto hyp = pare::learned::hypothesesFromFeatures(b, a, q, p);
  for (int64_t i = 0; i < 4; ++i) {
    PARE_EXPECT_TENSOR_NEAR(hyp[i].narrow(0, 0, 3).select(1, 3), t, 1e-5);
    PARE_EXPECT_TENSOR_NEAR(hyp[i][3], torch::tensor({0.0f, 0.0f, 0.0f, 1.0f}), 0.0);
  }
}

void TestProposer::mirroredFeaturesGiveRotation() {
  // B = A Mᵀ with M a reflection (det −1): the result must still be a proper rotation.
  torch::manual_seed(6);
  const auto mirror = torch::diag(torch::tensor({-1.0f, 1.0f, 1.0f}));
  const auto m = torch::matmul(someRotation(0.3, 0.9, -0.4), mirror);
  const auto a = torch::randn({16, 64, 3});
  const auto rot = pare::learned::rotationsFromFeatures(torch::matmul(a, m.t()), a);
  PARE_EXPECT_TENSOR_NEAR(torch::det(rot), torch::ones({16}), 1e-5);
  PARE_EXPECT_TENSOR_NEAR(torch::matmul(rot, rot.transpose(1, 2)), torch::eye(3).expand({16, 3, 3}),
                          1e-5);
}

void TestProposer::procrustesRecoversTransform() {
  torch::manual_seed(7);
  const auto r = someRotation(-2.0, 0.4, 1.0), t = torch::tensor({1.5f, 0.25f, -0.75f});
  const auto p = torch::randn({200, 3});
  const auto q = torch::matmul(p, r.t()) + t;
  const auto w = torch::rand({200}) + 0.1;
  const auto est = pare::learned::weightedProcrustes(p, q, w);
  PARE_EXPECT_TENSOR_NEAR(est.narrow(0, 0, 3).narrow(1, 0, 3), r, 1e-5);
  PARE_EXPECT_TENSOR_NEAR(est.narrow(0, 0, 3).select(1, 3), t, 1e-5);
  PARE_EXPECT_TENSOR_NEAR(est[3], torch::tensor({0.0f, 0.0f, 0.0f, 1.0f}), 0.0);
  PARE_EXPECT_TENSOR_NEAR(pare::learned::weightedProcrustes(p, q), est, 1e-5);  // unit weights
}

void TestProposer::procrustesIgnoresNegativeWeights() {
  torch::manual_seed(8);
  const auto r = someRotation(0.5, 0.5, 0.5), t = torch::tensor({-1.0f, 2.0f, 0.5f});
  auto p = torch::randn({60, 3});
  auto q = torch::matmul(p, r.t()) + t;
  q.narrow(0, 50, 10).add_(torch::randn({10, 3}) * 5.0);  // outliers
  auto w = torch::ones({60});
  w.narrow(0, 50, 10).fill_(-3.0f);
  const auto est = pare::learned::weightedProcrustes(p, q, w);
  PARE_EXPECT_TENSOR_NEAR(est.narrow(0, 0, 3).narrow(1, 0, 3), r, 1e-5);
  PARE_EXPECT_TENSOR_NEAR(est.narrow(0, 0, 3).select(1, 3), t, 1e-5);
}

void TestProposer::emptyVoters() {
  // No entry above the confidence threshold: no voters, the best hypothesis is the estimate.
  torch::NoGradGuard noGrad;
  auto config = pare::parenetConfigByName("3dmatch");
  config.numHypotheses = 4;
  torch::manual_seed(9);
  const int64_t p = 2, k = 4;
  const auto scores = torch::rand({p, k, k}) * 1e-3, masks = torch::ones({p, k}, torch::kBool);
  const auto pts = torch::randn({p, k, 3}), idx = torch::arange(p * k).reshape({p, k});
  const auto feats =
      torch::randn({1, 1, 8, 3}).expand({p, k, 8, 3});  // same features in every slot
  const auto out = pare::learned::proposeAndRefine(scores, pts, pts, masks, masks, idx, idx, feats,
                                                   feats, config);
  QCOMPARE(out.corrTriplets.size(0), int64_t{4});
  QCOMPARE(out.voterTriplets.size(0), int64_t{0});
  QCOMPARE(out.best, int64_t{0});
  QVERIFY(out.refineTransforms.empty());
  PARE_EXPECT_TENSOR_NEAR(out.estimatedTransform, out.hypotheses[0], 0.0);
  // Identical features in every slot: every hypothesis rotation is the identity.
  PARE_EXPECT_TENSOR_NEAR(out.hypotheses.narrow(1, 0, 3).narrow(2, 0, 3),
                          torch::eye(3).expand({4, 3, 3}), 1e-5);
}

void TestProposer::emptyDenseSet() {
  // No valid slot at all: no correspondences, no hypotheses, identity estimate, best = -1.
  torch::NoGradGuard noGrad;
  const auto config = pare::parenetConfigByName("kitti");
  const int64_t p = 2, k = 4;
  const auto scores = torch::zeros({p, k, k}), masks = torch::zeros({p, k}, torch::kBool);
  const auto pts = torch::zeros({p, k, 3}), idx = torch::full({p, k}, 8, torch::kLong);
  const auto feats = torch::zeros({p, k, 5, 3});
  const auto out = pare::learned::proposeAndRefine(scores, pts, pts, masks, masks, idx, idx, feats,
                                                   feats, config);
  QCOMPARE(out.corrTriplets.size(0), int64_t{0});
  QCOMPARE(out.voterTriplets.size(0), int64_t{0});
  QCOMPARE(out.hypotheses.size(0), int64_t{0});
  QCOMPARE(out.best, int64_t{-1});
  PARE_EXPECT_TENSOR_NEAR(out.estimatedTransform, torch::eye(4), 0.0);
}

void TestProposer::unionVoters() {
  // Column top-1 only (reference) vs column OR row top-1 on a hand-made 1x3x3 patch.
  const auto scores =
      torch::tensor({0.5f, 0.4f, 0.0f, 0.1f, 0.0f, 0.3f, 0.0f, 0.0f, 0.2f}).reshape({1, 3, 3});
  const auto masks = torch::ones({1, 3}, torch::kBool);
  const auto col = pare::learned::correspondenceSets(scores, masks, masks, 1, 0.005, 100, false);
  const auto both = pare::learned::correspondenceSets(scores, masks, masks, 1, 0.005, 100, true);
  QCOMPARE(col.voters.size(0), int64_t{3});   // (0,0) (0,1) (1,2)
  QCOMPARE(both.voters.size(0), int64_t{4});  // + (2,2)
  QCOMPARE(col.dense.size(0), int64_t{9});    // every valid entry, row-major
  QVERIFY(torch::equal(col.dense[8], torch::tensor({0, 2, 2}, torch::kLong)));
}

void TestProposer::rejectsBadShapes() {
  const auto s = torch::zeros({2, 4, 4}), pts = torch::zeros({2, 4, 3}),
             m = torch::ones({2, 4}, torch::kBool);
  const auto idx = torch::zeros({2, 4}, torch::kLong), eq = torch::zeros({2, 4, 8, 3});
  const auto cfg = pare::parenetConfigByName("3dmatch");
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::learned::proposeAndRefine(s.narrow(2, 0, 3), pts, pts, m, m, idx, idx, eq, eq, cfg));
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::learned::proposeAndRefine(s, pts, pts, m.to(torch::kFloat), m, idx, idx, eq, eq, cfg));
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::learned::proposeAndRefine(s, pts, pts, m, m, idx, idx, eq.narrow(3, 0, 2), eq, cfg));
}

QTEST_APPLESS_MAIN(TestProposer)
#include "tst_proposer.moc"
