// Parity tests of the point-to-node partition, superpoint matching and PointDualMatching
// against ../shared/fixtures/parity (README §3, §5.5).

#include <pare/error.hpp>

#include <QElapsedTimer>

#include <algorithm>

#include "parity_support.hpp"
#include "point_matching.hpp"
#include "point_partition.hpp"
#include "superpoint_matching.hpp"

using pare::test::fixture;

namespace {

using pare::test::cloudRows;

/// [P, K, ...] gather of per-cloud rows (the zero padding row appended here) by patch indices.
torch::Tensor gatherPatches(const torch::Tensor& rows, const torch::Tensor& indices) {
  return pare::test::gatherPaddedRows(pare::test::padded(rows), indices);
}

double msSince(const QElapsedTimer& t) { return static_cast<double>(t.nsecsElapsed()) / 1e6; }

}  // namespace

class TestMatching : public QObject {
  Q_OBJECT

private:
  void checkPartition(const std::string& cfg);
  void checkSuperpointMatching(const std::string& cfg);
  void checkPatchInputs(const std::string& cfg);
  void checkDualMatchingHead(const std::string& cfg, int64_t dim);

private Q_SLOTS:
  void partition3dmatch() { checkPartition("3dmatch"); }
  void partitionKitti() { checkPartition("kitti"); }
  void partitionSmallCloud();
  void superpointMatching3dmatch() { checkSuperpointMatching("3dmatch"); }
  void superpointMatchingKitti() { checkSuperpointMatching("kitti"); }
  void patchInputs3dmatch() { checkPatchInputs("3dmatch"); }
  void patchInputsKitti() { checkPatchInputs("kitti"); }
  void dualMatchingUnit();
  void dualMatchingHead3dmatch() { checkDualMatchingHead("3dmatch", 255); }
  void dualMatchingHeadKitti() { checkDualMatchingHead("kitti", 63); }
  void dualMatchingProjectThenGather();
  void dualMatchingRejectsSwappedArguments();
  void timings3dmatch();
};

void TestMatching::checkPartition(const std::string& cfg) {
  PARE_REQUIRE_FIXTURES(cfg + "/partition");
  torch::NoGradGuard noGrad;
  const auto l1 = fixture(cfg + "/inputs/points_l1.npy"),
             n1 = fixture(cfg + "/inputs/lengths_l1.npy");
  const auto l3 = fixture(cfg + "/inputs/points_l3.npy"),
             n3 = fixture(cfg + "/inputs/lengths_l3.npy");
  const int64_t k = cfg == "kitti" ? 128 : 64;
  for (const bool ref : {true, false}) {
    const std::string side = cfg + "/partition/" + (ref ? "ref" : "src");
    const auto part =
        pare::learned::pointToNodePartition(cloudRows(l1, n1, ref), cloudRows(l3, n3, ref), k);
    PARE_EXPECT_TENSOR_NEAR(part.pointToNode, fixture(side + "_point_to_node.npy"), 0.0);
    PARE_EXPECT_TENSOR_NEAR(part.nodeMasks, fixture(side + "_node_masks.npy"), 0.0);
    PARE_EXPECT_TENSOR_NEAR(part.nodeKnnIndices, fixture(side + "_node_knn_indices.npy"), 0.0);
    PARE_EXPECT_TENSOR_NEAR(part.nodeKnnMasks, fixture(side + "_node_knn_masks.npy"), 0.0);
    QCOMPARE(part.pointToNode.scalar_type(), torch::kLong);
    QCOMPARE(part.nodeKnnMasks.scalar_type(), torch::kBool);
  }
}

void TestMatching::partitionSmallCloud() {
  // Fewer points than the patch size: K shrinks to N; the sentinel is N; empty nodes are masked.
  const auto points =
      torch::tensor({0.0f, 0.0f, 0.0f, 0.1f, 0.0f, 0.0f, 5.0f, 0.0f, 0.0f}).reshape({3, 3});
  const auto nodes =
      torch::tensor({0.0f, 0.0f, 0.0f, 5.0f, 0.0f, 0.0f, 9.0f, 9.0f, 9.0f}).reshape({3, 3});
  const auto part = pare::learned::pointToNodePartition(points, nodes, 64);
  QCOMPARE(part.nodeKnnIndices.size(1), int64_t{3});
  QVERIFY(torch::equal(part.pointToNode, torch::tensor({0, 0, 1}, torch::kLong)));
  QVERIFY(torch::equal(part.nodeMasks, torch::tensor({true, true, false})));
  QVERIFY(torch::equal(part.nodeKnnIndices[0], torch::tensor({0, 1, 3}, torch::kLong)));
  QVERIFY(torch::equal(part.nodeKnnIndices[1], torch::tensor({2, 3, 3}, torch::kLong)));
  QCOMPARE(part.nodeKnnMasks[2].any().item<bool>(), false);
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput,
                           pare::learned::pointToNodePartition(points.narrow(1, 0, 2), nodes, 4));
}

void TestMatching::checkSuperpointMatching(const std::string& cfg) {
  PARE_REQUIRE_FIXTURES(cfg + "/coarse");
  torch::NoGradGuard noGrad;
  const auto c = pare::learned::superpointMatching(
      fixture(cfg + "/transformer/ref_feats_c.npy"), fixture(cfg + "/transformer/src_feats_c.npy"),
      fixture(cfg + "/partition/ref_node_masks.npy"),
      fixture(cfg + "/partition/src_node_masks.npy"), 256);
  PARE_EXPECT_TENSOR_NEAR(c.refIndices, fixture(cfg + "/coarse/ref_node_corr_indices.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(c.srcIndices, fixture(cfg + "/coarse/src_node_corr_indices.npy"), 0.0);
  PARE_EXPECT_TENSOR_NEAR(c.scores, fixture(cfg + "/coarse/node_corr_scores.npy"), 1e-6);
  qInfo("%s superpoint matching: max |score diff| %.3g", cfg.c_str(),
        pare::test::maxAbsDiff(c.scores, fixture(cfg + "/coarse/node_corr_scores.npy")));
}

void TestMatching::checkPatchInputs(const std::string& cfg) {
  // The dual-matching inputs rebuilt from the partition, the coarse pairs, m_scores and points_l1.
  PARE_REQUIRE_FIXTURES(cfg + "/point_matching");
  const auto n1 = fixture(cfg + "/inputs/lengths_l1.npy");
  const auto l1 = fixture(cfg + "/inputs/points_l1.npy"),
             sal = fixture(cfg + "/backbone/m_scores.npy");
  for (const bool ref : {true, false}) {
    const std::string side = ref ? "ref" : "src";
    const auto nodes = fixture(cfg + "/coarse/" + side + "_node_corr_indices.npy");
    const auto idx =
        fixture(cfg + "/partition/" + side + "_node_knn_indices.npy").index_select(0, nodes);
    const auto masks =
        fixture(cfg + "/partition/" + side + "_node_knn_masks.npy").index_select(0, nodes);
    PARE_EXPECT_TENSOR_NEAR(masks, fixture(cfg + "/point_matching/" + side + "_knn_masks.npy"),
                            0.0);
    PARE_EXPECT_TENSOR_NEAR(gatherPatches(cloudRows(sal, n1, ref), idx),
                            fixture(cfg + "/point_matching/" + side + "_knn_scores.npy"), 0.0);
    const std::string pointsFile = cfg + "/point_matching/" + side + "_knn_points.npy";
    if (std::filesystem::exists(pare::test::parityDir() / pointsFile)) {
      PARE_EXPECT_TENSOR_NEAR(gatherPatches(cloudRows(l1, n1, ref), idx), fixture(pointsFile), 0.0);
    }
  }
  // The compact valid values expand to a full tensor whose head equals matching_scores_head.
  const auto valid =
      fixture(cfg + "/point_matching/ref_knn_masks.npy")
          .unsqueeze(2)
          .logical_and(fixture(cfg + "/point_matching/src_knn_masks.npy").unsqueeze(1));
  const auto values = fixture(cfg + "/point_matching/matching_scores_valid_values.npy");
  QCOMPARE(valid.sum().item<int64_t>(), values.numel());
  auto full = torch::zeros(valid.sizes(), torch::kFloat);
  full.masked_scatter_(valid, values);
  const auto head = fixture(cfg + "/point_matching/matching_scores_head.npy");
  PARE_EXPECT_TENSOR_NEAR(full.narrow(0, 0, head.size(0)), head, 0.0);
}

void TestMatching::dualMatchingUnit() {
  PARE_REQUIRE_FIXTURES("units/point_dual_matching");
  torch::NoGradGuard noGrad;
  const std::string u = "units/point_dual_matching/";
  pare::learned::PointDualMatching m(30);
  pare::test::loadFixtureWeights(*m, pare::test::parityDir() / "units/point_dual_matching");
  m->eval();
  QCOMPARE(static_cast<int>(m->named_parameters().size()), 2);
  const auto z = m->forward(fixture(u + "in_ref_feats.npy"), fixture(u + "in_src_feats.npy"),
                            fixture(u + "in_ref_masks.npy"), fixture(u + "in_src_masks.npy"),
                            fixture(u + "in_ref_scores.npy"), fixture(u + "in_src_scores.npy"));
  PARE_EXPECT_TENSOR_NEAR(z, fixture(u + "out_matching_scores.npy"), 1e-8);
  qInfo("unit point_dual_matching: max |diff| %.3g",
        pare::test::maxAbsDiff(z, fixture(u + "out_matching_scores.npy")));
}

void TestMatching::checkDualMatchingHead(const std::string& cfg, int64_t dim) {
  PARE_REQUIRE_FIXTURES(cfg + "/point_matching");
  torch::NoGradGuard noGrad;
  pare::learned::PointDualMatching m(dim);
  pare::test::loadFixtureWeights(*m, pare::test::parityDir() / cfg, "point_matching.");
  m->eval();
  const std::string pm = cfg + "/point_matching/";
  const auto expected = fixture(pm + "matching_scores_head.npy");
  const int64_t p = expected.size(0);
  const auto head = [&](const std::string& name) { return fixture(pm + name).narrow(0, 0, p); };
  const auto z = m->forward(head("ref_knn_feats_head.npy"), head("src_knn_feats_head.npy"),
                            head("ref_knn_masks.npy"), head("src_knn_masks.npy"),
                            head("ref_knn_scores.npy"), head("src_knn_scores.npy"));
  PARE_EXPECT_TENSOR_NEAR(z, expected, 1e-8);
  qInfo("%s matching_scores_head (%lld patches): max |diff| %.3g", cfg.c_str(),
        static_cast<long long>(p), pare::test::maxAbsDiff(z, expected));
}

void TestMatching::dualMatchingProjectThenGather() {
  // Projecting all fine features once and gathering afterwards gives the same valid scores
  // (padded slots become 0 instead of the bias, which never reaches a valid entry).
  torch::NoGradGuard noGrad;
  torch::manual_seed(11);
  pare::learned::PointDualMatching m(12);
  m->eval();
  const int64_t n = 50, p = 6, k = 8;
  const auto feats = torch::randn({n, 12}), sal = torch::rand({n});
  auto idx = torch::randint(0, n, {p, k}, torch::kLong);
  auto masks = torch::rand({p, k}).gt(0.3);
  masks.select(1, 0).fill_(true);
  idx.masked_fill_(masks.logical_not(), n);
  const auto idx2 = idx.flip(0), masks2 = masks.flip(0);
  const auto z1 = m->forward(gatherPatches(feats, idx), gatherPatches(feats, idx2), masks, masks2,
                             gatherPatches(sal, idx), gatherPatches(sal, idx2));
  const auto proj = m->project(feats);
  const auto z2 = m->matchProjected(gatherPatches(proj, idx), gatherPatches(proj, idx2), masks,
                                    masks2, gatherPatches(sal, idx), gatherPatches(sal, idx2));
  PARE_EXPECT_TENSOR_NEAR(z1, z2, 1e-7);
  const auto z3 = m->forwardFromClouds(feats, feats, idx, idx2, masks, masks2,
                                       gatherPatches(sal, idx), gatherPatches(sal, idx2));
  PARE_EXPECT_TENSOR_NEAR(z1, z3, 1e-7);
  const auto invalid = masks.unsqueeze(2).logical_and(masks2.unsqueeze(1)).logical_not();
  QCOMPARE(z1.masked_select(invalid).abs().max().item<float>(), 0.0f);
}

void TestMatching::dualMatchingRejectsSwappedArguments() {
  pare::learned::PointDualMatching m(4);
  const auto f = torch::zeros({2, 3, 4}), s = torch::ones({2, 3}),
             b = torch::ones({2, 3}, torch::kBool);
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, m->forward(f, f, s, s, b, b));
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, m->forward(f, f.narrow(2, 0, 3), b, b, s, s));
}

void TestMatching::timings3dmatch() {
  // Reports the first call and the best of 3 calls of each function on the 3DMatch fixture.
  PARE_REQUIRE_FIXTURES("3dmatch/partition");
  torch::NoGradGuard noGrad;
  const auto l1 = fixture("3dmatch/inputs/points_l1.npy"),
             n1 = fixture("3dmatch/inputs/lengths_l1.npy");
  const auto l3 = fixture("3dmatch/inputs/points_l3.npy"),
             n3 = fixture("3dmatch/inputs/lengths_l3.npy");
  const auto timed = [](const char* name, const auto& f) {
    QElapsedTimer t;
    double first = 0.0, best = 1e30;
    for (int i = 0; i < 3; ++i) {
      t.start();
      f();
      const double ms = msSince(t);
      if (i == 0) first = ms;
      best = std::min(best, ms);
    }
    qInfo("3dmatch timing %-44s first %7.1f ms, best of 3 %7.1f ms", name, first, best);
  };
  pare::learned::Partition pr, ps;
  timed("pointToNodePartition (ref + src)", [&] {
    pr = pare::learned::pointToNodePartition(cloudRows(l1, n1, true), cloudRows(l3, n3, true), 64);
    ps =
        pare::learned::pointToNodePartition(cloudRows(l1, n1, false), cloudRows(l3, n3, false), 64);
  });
  const auto refC = fixture("3dmatch/transformer/ref_feats_c.npy"),
             srcC = fixture("3dmatch/transformer/src_feats_c.npy");
  pare::learned::NodeCorrespondences c;
  timed("superpointMatching", [&] {
    c = pare::learned::superpointMatching(refC, srcC, pr.nodeMasks, ps.nodeMasks, 256);
  });
  // Dual matching at full size on random features (only 8 stored patches have real features).
  torch::manual_seed(3);
  pare::learned::PointDualMatching m(255);
  m->eval();
  const auto refIdx = pr.nodeKnnIndices.index_select(0, c.refIndices);
  const auto srcIdx = ps.nodeKnnIndices.index_select(0, c.srcIndices);
  const auto refF = torch::randn({n1[0].item<int64_t>(), 255}),
             srcF = torch::randn({n1[1].item<int64_t>(), 255});
  const auto refS = torch::rand({refF.size(0)}), srcS = torch::rand({srcF.size(0)});
  const auto refM = pr.nodeKnnMasks.index_select(0, c.refIndices);
  const auto srcM = ps.nodeKnnMasks.index_select(0, c.srcIndices);
  const auto refP = gatherPatches(refF, refIdx), srcP = gatherPatches(srcF, srcIdx);
  const auto refSP = gatherPatches(refS, refIdx), srcSP = gatherPatches(srcS, srcIdx);
  timed("PointDualMatching::forward [256,64,255]",
        [&] { m->forward(refP, srcP, refM, srcM, refSP, srcSP); });
  timed("PointDualMatching::forwardFromClouds",
        [&] { m->forwardFromClouds(refF, srcF, refIdx, srcIdx, refM, srcM, refSP, srcSP); });
}

QTEST_APPLESS_MAIN(TestMatching)
#include "tst_matching.moc"
