// Geometric Transformer (parenet-spec.md §4.1-§4.4): parameter counts, unit and full-stage parity
// against the official implementation (fixtures/parity), rigid-motion invariance, timing.

#include <pare/error.hpp>
#include <pare/learned/parenet_config.hpp>

#include <QtTest/QtTest>

#include <chrono>
#include <cmath>
#include <ctime>
#include <string>

#include "geometric_transformer.hpp"
#include "parity_support.hpp"

using pare::learned::GeometricStructureEmbedding;
using pare::learned::GeometricTransformer;
using pare::learned::GseProjection;
using pare::learned::TransformerLayer;
using pare::learned::TransformerTrace;
namespace pt = pare::test;

namespace {

/// Tolerances (fixtures README §7): 1e-6 on the normalised outputs, 1e-5 on intermediates.
constexpr double kFeatTol = 1e-6;
constexpr double kLayerTol = 1e-5;

struct PairInputs {
  torch::Tensor refPoints, srcPoints, refFeats, srcFeats;
};

PairInputs loadPair(const std::string& cfg) {
  const torch::Tensor points = pt::fixture(cfg + "/inputs/points_l3.npy");
  const torch::Tensor feats = pt::fixture(cfg + "/backbone/ri_feats_c.npy");
  const int64_t nRef = pt::fixture(cfg + "/inputs/lengths_l3.npy")[0].item<int64_t>();
  return {points.slice(0, 0, nRef), points.slice(0, nRef), feats.slice(0, 0, nRef),
          feats.slice(0, nRef)};
}

GeometricTransformer loadedTransformer(const std::string& cfg) {
  GeometricTransformer model(pare::parenetConfigByName(cfg));
  pt::loadFixtureWeights(*model, pt::parityDir() / cfg, "transformer.");
  model->eval();
  return model;
}

const char* modeName(GseProjection mode) {
  switch (mode) {
    case GseProjection::kExact:
      return "exact";
    case GseProjection::kTabulated:
      return "tabulated";
    default:
      return "auto";
  }
}

/// Embedding + one RPE self-attention layer, keyed like units/geometric_self_attention.
class GseUnitImpl : public torch::nn::Module {
public:
  GseUnitImpl() {
    embedding = register_module("embedding", GeometricStructureEmbedding(64, 0.1, 15.0, 3));
    layer = register_module("layer", TransformerLayer(64, 4, true));
  }
  GeometricStructureEmbedding embedding{nullptr};
  TransformerLayer layer{nullptr};
};
TORCH_MODULE(GseUnit);

/// Random rotation from a seeded normal quaternion.
torch::Tensor randomRotation() {
  const torch::Tensor q = torch::nn::functional::normalize(
      torch::randn({4}, torch::kDouble), torch::nn::functional::NormalizeFuncOptions().dim(0));
  const double w = q[0].item<double>(), x = q[1].item<double>(), y = q[2].item<double>(),
               z = q[3].item<double>();
  return torch::tensor({1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)},
                       torch::kDouble)
      .view({3, 3});
}

}  // namespace

class TstTransformer : public QObject {
  Q_OBJECT

private:
  void compareStage(const std::string& cfg, GseProjection mode);
  void compareSide(const std::string& cfg, const std::string& side, const TransformerTrace& trace,
                   const torch::Tensor& feats, double featTol);

private Q_SLOTS:
  void parameterCounts();
  void divTermMatchesReference();
  void unitGeometricSelfAttention_data();
  void unitGeometricSelfAttention();
  void unitCrossAttention();
  void tabulatedMatchesExact();
  void parity3dmatch_data();
  void parity3dmatch();
  void parityKitti_data();
  void parityKitti();
  void rigidMotionInvariance_data();
  void rigidMotionInvariance();
  void rejectsTooFewNodes();
  void gradientsReachEveryParameter();
  void timing3dmatch();
};

void TstTransformer::parameterCounts() {
  const std::pair<const char*, int64_t> expected[] = {{"3dmatch", 2263296}, {"kitti", 609440}};
  for (const auto& [name, total] : expected) {
    GeometricTransformer model(pare::parenetConfigByName(name));
    QCOMPARE(model->parameterCount(), total);
    int64_t sum = 0;
    for (const auto& [part, n] : model->parameterBreakdown()) sum += n;
    QCOMPARE(sum, total);
    const int64_t h = pare::parenetConfigByName(name).transformerHiddenDim;
    const auto parts = model->parameterBreakdown();
    QCOMPARE(static_cast<int>(parts.size()), 9);
    QCOMPARE(parts[0].second, 2 * (h * h + h));              // GSE projections
    QCOMPARE(parts[2].second, 10 * h * h + 13 * h);          // self layer incl. Q'
    QCOMPARE(parts[3].second, 8 * h * h + 11 * h);           // cross layer
    QCOMPARE(static_cast<int>(model->buffers().size()), 1);  // div_term only
  }
}

void TstTransformer::divTermMatchesReference() {
  PARE_REQUIRE_FIXTURES("3dmatch/weights");
  GeometricTransformer model(pare::parenetConfigByName("3dmatch"));
  PARE_EXPECT_TENSOR_NEAR(
      model->embedding->embedding->divTerm,
      pt::fixture("3dmatch/weights/transformer.embedding.embedding.div_term.npy"), 0.0);
}

void TstTransformer::unitGeometricSelfAttention_data() {
  QTest::addColumn<int>("mode");
  QTest::newRow("exact") << static_cast<int>(GseProjection::kExact);
  QTest::newRow("tabulated") << static_cast<int>(GseProjection::kTabulated);
}

void TstTransformer::unitGeometricSelfAttention() {
  QFETCH(int, mode);
  PARE_REQUIRE_FIXTURES("units/geometric_self_attention");
  torch::NoGradGuard noGrad;
  GseUnit unit;
  pt::loadFixtureWeights(*unit, pt::parityDir() / "units/geometric_self_attention");
  unit->eval();
  unit->embedding->setProjectionMode(static_cast<GseProjection>(mode));
  const torch::Tensor points = pt::fixture("units/geometric_self_attention/in_points.npy")[0];
  const torch::Tensor feats = pt::fixture("units/geometric_self_attention/in_feats.npy")[0];
  const torch::Tensor embedding = unit->embedding->forward(points);
  torch::Tensor attention;
  const torch::Tensor y = unit->layer->forward(feats, feats, embedding, &attention);
  PARE_EXPECT_TENSOR_NEAR(embedding.unsqueeze(0),
                          pt::fixture("units/geometric_self_attention/out_embedding.npy"), 1e-6);
  PARE_EXPECT_TENSOR_NEAR(y.unsqueeze(0), pt::fixture("units/geometric_self_attention/out_y.npy"),
                          1e-5);
  PARE_EXPECT_TENSOR_NEAR(attention.unsqueeze(0),
                          pt::fixture("units/geometric_self_attention/out_attention.npy"), 1e-7);
}

void TstTransformer::unitCrossAttention() {
  PARE_REQUIRE_FIXTURES("units/cross_attention");
  torch::NoGradGuard noGrad;
  TransformerLayer layer(64, 4, false);
  pt::loadFixtureWeights(*layer, pt::parityDir() / "units/cross_attention");
  layer->eval();
  const torch::Tensor feats0 = pt::fixture("units/cross_attention/in_feats0.npy")[0];
  const torch::Tensor feats1 = pt::fixture("units/cross_attention/in_feats1.npy")[0];
  torch::Tensor attention;
  const torch::Tensor y = layer->forward(feats0, feats1, nullptr, &attention);
  PARE_EXPECT_TENSOR_NEAR(y.unsqueeze(0), pt::fixture("units/cross_attention/out_y.npy"), 1e-5);
  PARE_EXPECT_TENSOR_NEAR(attention.unsqueeze(0),
                          pt::fixture("units/cross_attention/out_attention.npy"), 1e-7);
}

void TstTransformer::tabulatedMatchesExact() {
  // Default-initialised weights, synthetic nodes spread over a few metres. Both float paths are
  // compared with a float64 evaluation of the same formula: the Hermite table must be at least
  // as close to it as sinusoid + float GEMM.
  torch::NoGradGuard noGrad;
  torch::manual_seed(7351);
  GeometricStructureEmbedding gse(192, 0.1, 15.0, 3);
  const torch::Tensor points = torch::rand({150, 3}) * 3.0;
  const auto idx = gse->indices(points);
  gse->setProjectionMode(GseProjection::kExact);
  const torch::Tensor exact = gse->project(idx).slice(0, 0, 20);
  gse->setProjectionMode(GseProjection::kTabulated);
  const torch::Tensor tabulated = gse->project(idx).slice(0, 0, 20);
  const torch::Tensor omega = gse->embedding->divTerm.to(torch::kDouble);
  const auto truthOf = [&](const torch::Tensor& values, const torch::nn::Linear& proj) {
    const torch::Tensor arg = values.to(torch::kDouble).unsqueeze(-1) * omega;  // [.., k, d/2]
    std::vector<int64_t> shape = values.sizes().vec();
    shape.push_back(-1);
    const torch::Tensor code = torch::stack({arg.sin(), arg.cos()}, -1).view(shape);
    const torch::Tensor y = torch::matmul(code, proj->weight.to(torch::kDouble).t());
    return std::get<0>(y.max(-2)) + proj->bias.to(torch::kDouble);
  };
  const torch::Tensor truth = truthOf(idx.distance.slice(0, 0, 20).unsqueeze(-1), gse->projD) +
                              truthOf(idx.angle.slice(0, 0, 20), gse->projA);
  const double errExact = pt::maxAbsDiff(exact.to(torch::kDouble), truth);
  const double errTable = pt::maxAbsDiff(tabulated.to(torch::kDouble), truth);
  qInfo("GSE vs float64: exact (float GEMM) %.3g, tabulated %.3g, between %.3g (absmax %.3g)",
        errExact, errTable, pt::maxAbsDiff(tabulated, exact), truth.abs().max().item<double>());
  QVERIFY(errTable <= std::max(errExact, 1e-6));
  PARE_EXPECT_TENSOR_NEAR(tabulated, exact, 2e-6);
}

void TstTransformer::compareSide(const std::string& cfg, const std::string& side,
                                 const TransformerTrace& trace, const torch::Tensor& feats,
                                 double featTol) {
  const bool ref = side == "ref";
  const std::string dir = cfg + "/transformer/";
  const auto check = [&](const torch::Tensor& actual, const std::string& file, double tol) {
    const torch::Tensor expected = pt::fixture(dir + file + ".npy");
    const double diff = pt::maxAbsDiff(actual, expected);
    qInfo("  %s %-18s max |diff| %.3g", cfg.c_str(), file.c_str(), diff);
    QVERIFY2(diff <= tol,
             qPrintable(QString::fromStdString(file + ": " + pt::describeDiff(actual, expected))));
  };
  const torch::Tensor& embedding = ref ? trace.refEmbedding : trace.srcEmbedding;
  check(embedding.slice(0, 0, 2), "embedding_" + side + "_head", kLayerTol);
  check(ref ? trace.refInProj : trace.srcInProj, "in_proj_" + side, kLayerTol);
  const char* kinds[] = {"self", "cross"};
  for (int i = 0; i < 6; ++i) {
    const auto& layers = ref ? trace.refLayers : trace.srcLayers;
    check(layers[static_cast<size_t>(i)],
          "layer" + std::to_string(i) + "_" + kinds[i % 2] + "_" + side, kLayerTol);
  }
  check(ref ? trace.refOutProj : trace.srcOutProj, "out_proj_" + side, kLayerTol);
  check(feats, side + "_feats_c", featTol);
}

void TstTransformer::compareStage(const std::string& cfg, GseProjection mode) {
  torch::NoGradGuard noGrad;
  GeometricTransformer model = loadedTransformer(cfg);
  model->setProjectionMode(mode);
  const PairInputs in = loadPair(cfg);
  for (const auto& [side, points] :
       {std::pair{std::string("ref"), in.refPoints}, {"src", in.srcPoints}}) {
    // Same ops as the reference: bit-identical with 1 thread; allow an ulp for other splits.
    const auto idx = model->embedding->indices(points);
    const torch::Tensor d = pt::fixture(cfg + "/transformer/d_indices_" + side + "_head.npy");
    const torch::Tensor a = pt::fixture(cfg + "/transformer/a_indices_" + side + "_head.npy");
    qInfo("  %s d_indices_%s_head max |diff| %.3g, a_indices %.3g", cfg.c_str(), side.c_str(),
          pt::maxAbsDiff(idx.distance.slice(0, 0, 8), d),
          pt::maxAbsDiff(idx.angle.slice(0, 0, 8), a));
    PARE_EXPECT_TENSOR_NEAR(idx.distance.slice(0, 0, 8), d, 1e-5);
    PARE_EXPECT_TENSOR_NEAR(idx.angle.slice(0, 0, 8), a, 1e-5);
  }
  TransformerTrace trace;
  const auto out = model->forward(in.refPoints, in.srcPoints, in.refFeats, in.srcFeats, &trace);
  qInfo("%s, GSE %s:", cfg.c_str(), modeName(mode));
  compareSide(cfg, "ref", trace, out.refFeats, kFeatTol);
  if (QTest::currentTestFailed()) return;
  compareSide(cfg, "src", trace, out.srcFeats, kFeatTol);
}

void TstTransformer::parity3dmatch_data() { unitGeometricSelfAttention_data(); }

void TstTransformer::parity3dmatch() {
  QFETCH(int, mode);
  PARE_REQUIRE_FIXTURES("3dmatch/transformer");
  compareStage("3dmatch", static_cast<GseProjection>(mode));
}

void TstTransformer::parityKitti_data() { unitGeometricSelfAttention_data(); }

void TstTransformer::parityKitti() {
  QFETCH(int, mode);
  PARE_REQUIRE_FIXTURES("kitti/transformer");
  compareStage("kitti", static_cast<GseProjection>(mode));
}

void TstTransformer::rigidMotionInvariance_data() { unitGeometricSelfAttention_data(); }

void TstTransformer::rigidMotionInvariance() {
  QFETCH(int, mode);
  torch::NoGradGuard noGrad;
  torch::manual_seed(11);
  GeometricTransformer model(pare::parenetConfigByName("3dmatch"));
  model->eval();
  model->setProjectionMode(static_cast<GseProjection>(mode));
  const torch::Tensor refPoints = torch::rand({90, 3}) * 2.0;
  const torch::Tensor srcPoints = torch::rand({70, 3}) * 2.0 - 0.5;
  const torch::Tensor refFeats = torch::randn({90, 768});
  const torch::Tensor srcFeats = torch::randn({70, 768});
  const auto base = model->forward(refPoints, srcPoints, refFeats, srcFeats);
  const torch::Tensor r = randomRotation();
  const torch::Tensor t = torch::tensor({0.7, -0.4, 1.1}, torch::kDouble);
  const auto move = [&](const torch::Tensor& p) {
    return (p.to(torch::kDouble).mm(r.t()) + t).to(torch::kFloat);
  };
  const auto moved = model->forward(move(refPoints), move(srcPoints), refFeats, srcFeats);
  qInfo("invariance (%s): ref %.3g src %.3g", modeName(static_cast<GseProjection>(mode)),
        pt::maxAbsDiff(moved.refFeats, base.refFeats),
        pt::maxAbsDiff(moved.srcFeats, base.srcFeats));
  PARE_EXPECT_TENSOR_NEAR(moved.refFeats, base.refFeats, 1e-4);
  PARE_EXPECT_TENSOR_NEAR(moved.srcFeats, base.srcFeats, 1e-4);
  // Unit rows.
  PARE_EXPECT_TENSOR_NEAR(base.refFeats.norm(2, 1), torch::ones({90}), 1e-5);
}

void TstTransformer::rejectsTooFewNodes() {
  torch::NoGradGuard noGrad;
  GeometricTransformer model(pare::parenetConfigByName("kitti"));
  model->eval();
  const torch::Tensor few = torch::rand({3, 3});
  const torch::Tensor many = torch::rand({10, 3});
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, model->forward(few, many, torch::randn({3, 768}),
                                                              torch::randn({10, 768})));
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, model->forward(many, many, torch::randn({10, 700}),
                                                              torch::randn({10, 768})));
}

void TstTransformer::gradientsReachEveryParameter() {
  // Training path: with autograd on, the GSE uses the exact (differentiable) projection.
  torch::manual_seed(5);
  GeometricTransformer model(pare::parenetConfigByName("kitti"));
  model->train();
  const auto out = model->forward(torch::rand({12, 3}) * 10.0, torch::rand({9, 3}) * 10.0,
                                  torch::randn({12, 768}), torch::randn({9, 768}));
  (out.refFeats.mm(out.srcFeats.t()).exp().sum()).backward();
  for (const auto& p : model->named_parameters()) {
    QVERIFY2(p.value().grad().defined() && p.value().grad().abs().sum().item<double>() > 0.0,
             p.key().c_str());
  }
}

void TstTransformer::timing3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/transformer");
  torch::NoGradGuard noGrad;
  GeometricTransformer model = loadedTransformer("3dmatch");
  const PairInputs in = loadPair("3dmatch");
  // Wall time depends on machine load; CPU time (all threads) is printed beside it.
  for (const GseProjection mode : {GseProjection::kAuto, GseProjection::kExact}) {
    model->setProjectionMode(mode);
    const int runs = mode == GseProjection::kAuto ? 3 : 1;
    for (int run = 0; run < runs; ++run) {
      const auto start = std::chrono::steady_clock::now();
      const std::clock_t cpuStart = std::clock();
      const auto out = model->forward(in.refPoints, in.srcPoints, in.refFeats, in.srcFeats);
      const double cpuMs = 1e3 * static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      qInfo(
          "3DMatch transformer forward (M = %lld/%lld, GSE %s, %d threads) run %d: %.1f ms wall, "
          "%.1f ms CPU",
          static_cast<long long>(in.refPoints.size(0)),
          static_cast<long long>(in.srcPoints.size(0)), modeName(mode), at::get_num_threads(), run,
          ms, cpuMs);
      QCOMPARE(out.refFeats.size(0), in.refPoints.size(0));
    }
  }
}

QTEST_APPLESS_MAIN(TstTransformer)
#include "tst_transformer.moc"
