// PARE-Net backbone (parenet-spec.md §3.9, §9, §10): parity with the official implementation on
// the stored 3DMatch demo pair and the synthetic KITTI pair (fixtures/parity), whole and stage by
// stage; parameter keys and counts; rotation equivariance; forward timing.

#include <pare/error.hpp>
#include <pare/learned/parenet_config.hpp>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QtTest/QtTest>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "backbone.hpp"
#include "parity_support.hpp"

using namespace pare::learned;
namespace pt = pare::test;

namespace {

// Fixtures README §7 tolerances for an independent implementation.
constexpr double kVnTol = 5e-3;      // backbone VN features
constexpr double kCoarseTol = 1e-3;  // ri_feats_c (and the coarse frame)
constexpr double kFineTol = 1e-4;    // ri_feats_f, m_scores
constexpr double kFrameTol = 1e-3;   // frames (no README value): Gram-Schmidt of two learned
                                     // vectors, ill-conditioned where they are nearly parallel

using pt::loadFixtureWeights;

QJsonObject readJson(const std::filesystem::path& file) {
  QFile f(QString::fromStdString(file.string()));
  if (!f.open(QIODevice::ReadOnly)) throw std::runtime_error("cannot open " + file.string());
  return QJsonDocument::fromJson(f.readAll()).object();
}

/// Row stride of a stored tensor ("every s-th row ..." in index.json), 1 for full tensors.
int64_t rowStride(const std::string& cfg, const std::string& file) {
  static std::map<std::string, QJsonObject> cache;
  if (cache.count(cfg) == 0) cache[cfg] = readJson(pt::parityDir() / cfg / "index.json");
  for (const auto& entry : cache[cfg]["files"].toArray()) {
    const QJsonObject o = entry.toObject();
    if (o["file"].toString().toStdString() != file) continue;
    const QRegularExpressionMatch m =
        QRegularExpression("every (\\d+)-th row").match(o["rows"].toString());
    return m.hasMatch() ? m.captured(1).toLongLong() : 1;
  }
  throw std::runtime_error("index.json of " + cfg + " lacks " + file);
}

/// |actual[rows] - stored| (flattened) where rows are the stored subset of the full tensor.
torch::Tensor absDiffToFixture(const torch::Tensor& actual, const std::string& cfg,
                               const std::string& file) {
  const torch::Tensor expected = pt::fixture(cfg + "/" + file);
  const torch::Tensor rows = actual.slice(0, 0, actual.size(0), rowStride(cfg, file));
  if (rows.sizes() != expected.sizes()) {
    throw std::runtime_error(cfg + "/" + file + ": shape " + pt::describeDiff(rows, expected));
  }
  return (rows.to(torch::kDouble) - expected.to(torch::kDouble)).abs().flatten();
}

double quantileOf(const torch::Tensor& v, double q) {
  if (v.numel() == 0) return 0.0;
  const auto k =
      std::max<int64_t>(1, static_cast<int64_t>(std::ceil(q * static_cast<double>(v.numel()))));
  return std::get<0>(v.kthvalue(k)).item<double>();
}

/// Stage parity: max |diff| <= tol (README §7).
#define EXPECT_FIXTURE_NEAR(actual, cfg, file, tol)                                              \
  do {                                                                                           \
    const std::string name_ = std::string(cfg) + "/" + (file);                                   \
    const double d_ = absDiffToFixture((actual), (cfg), (file)).max().item<double>();            \
    qInfo("%-42s max |diff| %.3g (tol %.0e)", name_.c_str(), d_, double(tol));                   \
    QVERIFY2(d_ <= (tol),                                                                        \
             qPrintable(QString("%1: max |diff| %2 > %3").arg(name_.c_str()).arg(d_).arg(tol))); \
  } while (false)

/// End-to-end parity, a sanity check (README §7: "chaining amplifies the noise"; run parity per
/// stage). A few ill-conditioned points (e.g. an L1 point whose VN-block direction comes from a
/// vector of norm 6e-4, or a nearly degenerate coarse frame) carry last-bit differences of the
/// first layer into ~1e-2 deviations downstream, while wiring errors would move most entries by
/// O(1). Every chained output (all are O(1)-sized VN / invariant features, frames or scores):
/// 99 % of the entries within the VN-feature tolerance 5e-3, all within 5e-2.
constexpr double kChainTol99 = 5e-3;
constexpr double kChainTolMax = 5e-2;
#define EXPECT_FIXTURE_CHAIN(actual, cfg, file)                                                  \
  do {                                                                                           \
    const std::string name_ = std::string(cfg) + "/" + (file);                                   \
    const torch::Tensor d_ = absDiffToFixture((actual), (cfg), (file));                          \
    const double max_ = d_.max().item<double>();                                                 \
    const double q99_ = quantileOf(d_, 0.99);                                                    \
    qInfo("%-42s chained: max |diff| %.3g, 99.9%% %.3g, 99%% %.3g, 50%% %.3g", name_.c_str(),    \
          max_, quantileOf(d_, 0.999), q99_, quantileOf(d_, 0.5));                               \
    QVERIFY2(q99_ <= kChainTol99 && max_ <= kChainTolMax,                                        \
             qPrintable(QString("%1: max %2, 99%% %3").arg(name_.c_str()).arg(max_).arg(q99_))); \
  } while (false)

PyramidTensors loadPyramid(const std::string& cfg) {
  const auto in = [&cfg](const std::string& name) {
    return pt::fixture(cfg + "/inputs/" + name + ".npy");
  };
  PyramidTensors p;
  for (int l = 0; l < 4; ++l) {
    p.points[l] = in("points_l" + std::to_string(l));
    const torch::Tensor len = in("lengths_l" + std::to_string(l));
    p.lengths[l] = {len[0].item<int64_t>(), len[1].item<int64_t>()};
  }
  for (int l = 0; l < 3; ++l) {
    p.neighbors[l] = in("neighbors_l" + std::to_string(l + 1));
    p.subsampling[l] = in("subsampling_l" + std::to_string(l));
  }
  for (int l = 0; l < 2; ++l) p.upsampling[l] = in("upsampling_l" + std::to_string(l));
  return p;
}

Backbone loadedBackbone(const std::string& cfg) {
  Backbone model(pare::parenetConfigByName(cfg));
  loadFixtureWeights(*model, pt::parityDir() / cfg, "backbone.");
  model->eval();
  return model;
}

torch::Tensor stored(const std::string& cfg, const std::string& file) {
  return pt::fixture(cfg + "/" + file);
}
torch::Tensor storedCl(const std::string& cfg, const std::string& file) {
  return stored(cfg, file).transpose(1, 2).contiguous();
}

torch::Tensor randomRotation(uint64_t seed) {
  torch::manual_seed(seed);
  torch::Tensor q = std::get<0>(torch::linalg::qr(torch::randn({3, 3}, torch::kDouble)));
  if (torch::det(q).item<double>() < 0) q = -q;
  return q.to(torch::kFloat);
}

void printTimings(const Backbone& model, const char* what) {
  double total = 0.0;
  QString line;
  for (const auto& [name, seconds] : model->lastTimings()) {
    total += seconds;
    line += QString(" %1 %2 ms;").arg(QString::fromStdString(name)).arg(seconds * 1e3, 0, 'f', 1);
  }
  qInfo("%s: backbone forward %.3f s (%d torch threads):%s", what, total, at::get_num_threads(),
        qPrintable(line));
}

/// Final outputs of a full forward against the fixtures of @p cfg (end-to-end criterion).
void checkFinalOutputs(const BackboneOutput& out, const std::string& cfg) {
  EXPECT_FIXTURE_CHAIN(out.featsL1, cfg, "backbone/feats_l1.npy");
  EXPECT_FIXTURE_CHAIN(out.featsL2, cfg, "backbone/feats_l2.npy");
  EXPECT_FIXTURE_CHAIN(out.featsL3, cfg, "backbone/feats_l3.npy");
  EXPECT_FIXTURE_CHAIN(out.riFeatsC, cfg, "backbone/ri_feats_c.npy");
  EXPECT_FIXTURE_CHAIN(out.riFeatsF, cfg, "backbone/ri_feats_f.npy");
  EXPECT_FIXTURE_CHAIN(out.mScores, cfg, "backbone/m_scores.npy");
}

}  // namespace

class TstBackbone : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void parameterKeysMatchFixtures();
  void parameterCounts();
  void fullForward3dmatch();
  void stageL1Chain3dmatch();
  void stageL2Chain3dmatch();
  void stageL3Chain3dmatch();
  void stageHeads3dmatch();
  void fullForwardKitti();
  void stageCoarseHeadKitti();
  void rotationEquivariance();
  void rejectsInconsistentPyramid();
};

void TstBackbone::parameterKeysMatchFixtures() {
  for (const std::string cfg : {"3dmatch", "kitti"}) {
    PARE_REQUIRE_FIXTURES(cfg + "/weights/index.json");
    std::set<std::string> fixtureKeys;
    for (const QString& key : readJson(pt::parityDir() / cfg / "weights/index.json").keys()) {
      if (key.startsWith("backbone.")) fixtureKeys.insert(key.mid(9).toStdString());
    }
    Backbone model(pare::parenetConfigByName(cfg));
    std::set<std::string> moduleKeys;
    for (const auto& p : model->named_parameters()) moduleKeys.insert(p.key());
    for (const auto& b : model->named_buffers()) moduleKeys.insert(b.key());
    QCOMPARE(moduleKeys.size(), fixtureKeys.size());
    QVERIFY(moduleKeys == fixtureKeys);
  }
}

void TstBackbone::parameterCounts() {
  Backbone m3(pare::parenetConfigByName("3dmatch"));
  Backbone mk(pare::parenetConfigByName("kitti"));
  QCOMPARE(m3->parameterCount(), int64_t{1511152});
  QCOMPARE(mk->parameterCount(), int64_t{1464592});
  QCOMPARE(m3->parameterCount(true), int64_t{1511152 + 256});
  QCOMPARE(mk->parameterCount(true), int64_t{1464592 + 64});
  // Spec §9 rows (3DMatch / KITTI differ only in the fine-level modules).
  const std::map<std::string, std::pair<int64_t, int64_t>> rows = {
      {"encoder2_1", {1580, 1580}},
      {"encoder2_2", {15596, 15596}},
      {"encoder2_3", {21740, 21740}},
      {"encoder3_1", {61804, 61804}},
      {"encoder3_2", {86380, 86380}},
      {"encoder3_3", {86380, 86380}},
      {"encoder4_1", {246380, 246380}},
      {"encoder4_2", {344684, 344684}},
      {"encoder4_3", {344684, 344684}},
      {"coarse_RI_head", {65536, 65536}},
      {"coarse_std_feature", {82048, 82048}},
      {"decoder3", {98304, 98304}},
      {"decoder2", {32640, 8064}},
      {"RI_head", {7225, 441}},
      {"RE_head", {7225, 441}},
      {"fine_std_feature", {8946, 530}},
      {"matching_score_proj", {256, 64}}};
  const auto c3 = m3->parameterCounts();
  const auto ck = mk->parameterCounts();
  QCOMPARE(c3.size(), rows.size());
  for (size_t i = 0; i < c3.size(); ++i) {
    QVERIFY2(rows.count(c3[i].first) == 1, c3[i].first.c_str());
    QCOMPARE(c3[i].second, rows.at(c3[i].first).first);
    QCOMPARE(ck[i].second, rows.at(ck[i].first).second);
  }
  QCOMPARE(QString::fromStdString(backboneModuleLabel("encoder2_1")),
           QString("S1.1 geometric conv (L0->L1)"));
}

void TstBackbone::fullForward3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/backbone");
  const std::string cfg = "3dmatch";
  Backbone model = loadedBackbone(cfg);
  const PyramidTensors pyr = loadPyramid(cfg);
  torch::NoGradGuard noGrad;
  BackboneTaps taps;
  BackboneOutput out = model->forward(pyr, &taps);
  printTimings(model, "3dmatch (first run)");
  out = model->forward(pyr, &taps);
  printTimings(model, "3dmatch (second run)");
  checkFinalOutputs(out, cfg);
  const char* enc[] = {"enc2_1", "enc2_2", nullptr,  "enc3_1", "enc3_2",
                       nullptr,  "enc4_1", "enc4_2", nullptr};
  for (int i = 0; i < 9; ++i) {
    if (enc[i] != nullptr)
      EXPECT_FIXTURE_CHAIN(taps.encoderOut[i], cfg, std::string("backbone/") + enc[i] + "_out.npy");
  }
  EXPECT_FIXTURE_CHAIN(taps.coarseRiHeadOut, cfg, "backbone/coarse_ri_head_out.npy");
  EXPECT_FIXTURE_CHAIN(taps.coarseFrame, cfg, "backbone/coarse_frame.npy");
  EXPECT_FIXTURE_CHAIN(taps.decoder3Out, cfg, "backbone/decoder3_out.npy");
  EXPECT_FIXTURE_CHAIN(taps.decoder2Out, cfg, "backbone/decoder2_out.npy");
  EXPECT_FIXTURE_CHAIN(taps.riHeadOut, cfg, "backbone/ri_head_out.npy");
  EXPECT_FIXTURE_CHAIN(taps.fineFrame, cfg, "backbone/fine_frame.npy");
  EXPECT_FIXTURE_CHAIN(taps.matchingLogits, cfg, "backbone/matching_logits.npy");
  QCOMPARE(out.reFeatsF.sizes(), (std::vector<int64_t>{8740, 85, 3}));
}

void TstBackbone::stageL1Chain3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/backbone");
  Backbone model = loadedBackbone("3dmatch");
  torch::NoGradGuard noGrad;
  BackboneTaps taps;
  const torch::Tensor f1 = model->encodeStageCl(1, loadPyramid("3dmatch"), {}, &taps);
  EXPECT_FIXTURE_NEAR(taps.encoderOut[0], "3dmatch", "backbone/enc2_1_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(taps.encoderOut[1], "3dmatch", "backbone/enc2_2_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(f1.transpose(1, 2), "3dmatch", "backbone/feats_l1.npy", kVnTol);
}

void TstBackbone::stageL2Chain3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/backbone");
  Backbone model = loadedBackbone("3dmatch");
  torch::NoGradGuard noGrad;
  BackboneTaps taps;
  const torch::Tensor f2 = model->encodeStageCl(
      2, loadPyramid("3dmatch"), storedCl("3dmatch", "backbone/feats_l1.npy"), &taps);
  EXPECT_FIXTURE_NEAR(taps.encoderOut[3], "3dmatch", "backbone/enc3_1_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(taps.encoderOut[4], "3dmatch", "backbone/enc3_2_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(f2.transpose(1, 2), "3dmatch", "backbone/feats_l2.npy", kVnTol);
}

void TstBackbone::stageL3Chain3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/backbone");
  Backbone model = loadedBackbone("3dmatch");
  const PyramidTensors pyr = loadPyramid("3dmatch");
  const torch::Tensor f2 = storedCl("3dmatch", "backbone/feats_l2.npy");
  torch::NoGradGuard noGrad;
  BackboneTaps taps;
  const torch::Tensor f3 = model->encodeStageCl(3, pyr, f2, &taps);
  EXPECT_FIXTURE_NEAR(taps.encoderOut[6], "3dmatch", "backbone/enc4_1_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(taps.encoderOut[7], "3dmatch", "backbone/enc4_2_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(f3.transpose(1, 2), "3dmatch", "backbone/feats_l3.npy", kVnTol);
  // The differentiable reference ops give the same stage.
  model->setConvImplementation(ConvImplementation::Reference);
  const torch::Tensor f3Ref = model->encodeStageCl(3, pyr, f2);
  EXPECT_FIXTURE_NEAR(f3Ref.transpose(1, 2), "3dmatch", "backbone/feats_l3.npy", kVnTol);
}

void TstBackbone::stageHeads3dmatch() {
  PARE_REQUIRE_FIXTURES("3dmatch/backbone");
  const std::string cfg = "3dmatch";
  Backbone model = loadedBackbone(cfg);
  torch::NoGradGuard noGrad;
  BackboneTaps taps;
  const BackboneOutput out = model->headsCl(
      loadPyramid(cfg), storedCl(cfg, "backbone/feats_l1.npy"),
      storedCl(cfg, "backbone/feats_l2.npy"), storedCl(cfg, "backbone/feats_l3.npy"), &taps);
  EXPECT_FIXTURE_NEAR(out.riFeatsC, cfg, "backbone/ri_feats_c.npy", kCoarseTol);
  EXPECT_FIXTURE_NEAR(taps.coarseFrame, cfg, "backbone/coarse_frame.npy", kFrameTol);
  EXPECT_FIXTURE_NEAR(taps.coarseRiHeadOut, cfg, "backbone/coarse_ri_head_out.npy", 1e-5);
  EXPECT_FIXTURE_NEAR(taps.decoder3Out, cfg, "backbone/decoder3_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(taps.decoder2Out, cfg, "backbone/decoder2_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(taps.riHeadOut, cfg, "backbone/ri_head_out.npy", kVnTol);
  EXPECT_FIXTURE_NEAR(taps.fineFrame, cfg, "backbone/fine_frame.npy", kFrameTol);
  EXPECT_FIXTURE_NEAR(out.riFeatsF, cfg, "backbone/ri_feats_f.npy", kFineTol);
  EXPECT_FIXTURE_NEAR(taps.matchingLogits, cfg, "backbone/matching_logits.npy", 4 * kFineTol);
  EXPECT_FIXTURE_NEAR(out.mScores, cfg, "backbone/m_scores.npy", kFineTol);
}

void TstBackbone::fullForwardKitti() {
  PARE_REQUIRE_FIXTURES("kitti/backbone");
  const std::string cfg = "kitti";
  Backbone model = loadedBackbone(cfg);
  torch::NoGradGuard noGrad;
  BackboneTaps taps;
  const BackboneOutput out = model->forward(loadPyramid(cfg), &taps);
  printTimings(model, "kitti");
  checkFinalOutputs(out, cfg);
  EXPECT_FIXTURE_CHAIN(taps.coarseFrame, cfg, "backbone/coarse_frame.npy");
  EXPECT_FIXTURE_CHAIN(taps.decoder3Out, cfg, "backbone/decoder3_out.npy");
  EXPECT_FIXTURE_CHAIN(taps.decoder2Out, cfg, "backbone/decoder2_out.npy");
  EXPECT_FIXTURE_CHAIN(taps.fineFrame, cfg, "backbone/fine_frame.npy");
  QCOMPARE(out.riFeatsF.size(1), int64_t{63});
}

void TstBackbone::stageCoarseHeadKitti() {
  PARE_REQUIRE_FIXTURES("kitti/backbone");
  Backbone model = loadedBackbone("kitti");
  torch::NoGradGuard noGrad;
  const VnStdResult r = model->coarse_std_feature->forwardCl(
      model->coarse_RI_head->forwardCl(storedCl("kitti", "backbone/feats_l3.npy")));
  EXPECT_FIXTURE_NEAR(r.xStd.reshape({r.xStd.size(0), -1}), "kitti", "backbone/ri_feats_c.npy",
                      kCoarseTol);
  EXPECT_FIXTURE_NEAR(r.frame, "kitti", "backbone/coarse_frame.npy", kFrameTol);
}

namespace {

struct EquivarianceErrors {
  torch::Tensor l1, l3, re, coarse, fine, scores;  // relative |diff| per entry
};

/// Runs @p model on the KITTI pyramid (points cast to @p dtype) and on it rotated by a seeded R;
/// relative deviations from exact equivariance (VN outputs) / invariance (the rest).
EquivarianceErrors equivarianceErrors(Backbone& model, torch::Dtype dtype) {
  PyramidTensors pyr = loadPyramid("kitti");
  for (auto& p : pyr.points) p = p.to(dtype);
  const BackboneOutput a = model->forward(pyr);
  const torch::Tensor r = randomRotation(99).to(dtype);
  for (auto& p : pyr.points) p = torch::matmul(p, r.t());
  const BackboneOutput b = model->forward(pyr);
  const auto rel = [](const torch::Tensor& x, const torch::Tensor& y) {
    return ((x - y).abs() / y.abs().max()).flatten().to(torch::kDouble);
  };
  const auto rot = [&r](const torch::Tensor& f) { return torch::matmul(f, r.t()); };  // [N, C, 3]
  return {rel(b.featsL1, rot(a.featsL1)),   rel(b.featsL3, rot(a.featsL3)),
          rel(b.reFeatsF, rot(a.reFeatsF)), rel(b.riFeatsC, a.riFeatsC),
          rel(b.riFeatsF, a.riFeatsF),      rel(b.mScores, a.mScores)};
}

void printErrors(const char* what, const EquivarianceErrors& e) {
  const auto line = [](const torch::Tensor& d) {
    return QString("max %1 / 99% %2 / 50% %3")
        .arg(d.max().item<double>(), 0, 'g', 2)
        .arg(quantileOf(d, 0.99), 0, 'g', 2)
        .arg(quantileOf(d, 0.5), 0, 'g', 2);
  };
  qInfo(
      "%s relative errors: featsL1 %s; featsL3 %s; reFeatsF %s; riFeatsC %s; riFeatsF %s; mScores "
      "%s",
      what, qPrintable(line(e.l1)), qPrintable(line(e.l3)), qPrintable(line(e.re)),
      qPrintable(line(e.coarse)), qPrintable(line(e.fine)), qPrintable(line(e.scores)));
}

}  // namespace

void TstBackbone::rotationEquivariance() {
  // Random weights on the KITTI pyramid (weights do not matter for equivariance); fixed kNN tables.
  PARE_REQUIRE_FIXTURES("kitti/inputs");
  pare::ParenetConfig cfg = pare::parenetConfigByName("kitti");
  cfg.queryChunk = 1024;
  torch::manual_seed(7351);
  Backbone model(cfg);
  model->eval();
  {
    // The differentiable reference ops in double precision (grad mode on, nothing requires
    // grad). Not exact either: the reference's EPS (1e-9 added to every component before a
    // normalisation) is a fixed, non-rotating vector; the network amplifies its 1e-9..1e-8 effect
    // at a few ill-conditioned points (max ~5e-4 on riFeatsF). A real error would be O(1e-1).
    Backbone exact(cfg);
    exact->eval();
    exact->to(torch::kDouble);
    {
      torch::NoGradGuard noGrad;
      for (auto& p : exact->parameters()) p.requires_grad_(false);
      for (size_t i = 0; i < model->parameters().size(); ++i)
        exact->parameters()[i].copy_(model->parameters()[i]);
    }
    exact->setConvImplementation(ConvImplementation::Reference);
    const EquivarianceErrors e = equivarianceErrors(exact, torch::kDouble);
    printErrors("float64 reference ops:", e);
    for (const auto* d : {&e.l1, &e.l3, &e.re, &e.coarse, &e.fine, &e.scores}) {
      QVERIFY2(
          quantileOf(*d, 0.5) <= 1e-6 && quantileOf(*d, 0.99) <= 1e-4 &&
              d->max().item<double>() <= 1e-2,
          qPrintable(
              QString("max %1, 99%% %2").arg(d->max().item<double>()).arg(quantileOf(*d, 0.99))));
    }
  }
  // Float32 inference path: rounding (1e-7) amplified by the network's conditioning, the same
  // noise level as the fixture parity (median ~1e-5..1e-4, a few ill-conditioned entries ~1e-2).
  torch::NoGradGuard noGrad;
  const EquivarianceErrors f = equivarianceErrors(model, torch::kFloat);
  printErrors("float32 fused kernels:", f);
  for (const auto* d : {&f.l1, &f.l3, &f.re, &f.coarse, &f.fine, &f.scores}) {
    QVERIFY2(
        quantileOf(*d, 0.5) <= 1e-3 && quantileOf(*d, 0.99) <= 1e-2,
        qPrintable(QString("50%% %1, 99%% %2").arg(quantileOf(*d, 0.5)).arg(quantileOf(*d, 0.99))));
  }
}

void TstBackbone::rejectsInconsistentPyramid() {
  PARE_REQUIRE_FIXTURES("kitti/inputs");
  Backbone model(pare::parenetConfigByName("kitti"));
  model->eval();
  torch::NoGradGuard noGrad;
  PyramidTensors pyr = loadPyramid("kitti");
  pyr.neighbors[1] = pyr.neighbors[1].slice(0, 1);
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, model->forward(pyr));
  pyr = loadPyramid("kitti");
  pyr.subsampling[0] = pyr.subsampling[0] + 100000;
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, model->forward(pyr));
}

QTEST_APPLESS_MAIN(TstBackbone)
#include "tst_backbone.moc"
