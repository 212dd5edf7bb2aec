// The whole PARE-Net engine: parameter counts, weights format (save/load/corruption), reference
// import, network parity from stored inputs, end-to-end parity from raw points, GT independence.
#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/learned/parenet.hpp>
#include <pare/registration/consensus.hpp>
#include <pare/resources.hpp>

#include <QTemporaryDir>

#include <torch/serialize.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <tuple>

#include "npy_tensor.hpp"
#include "parenet_model.hpp"
#include "parity_support.hpp"

using namespace pare;

namespace {

/// [deg] The refinement re-weights a thousand-odd voters by their scores, so the last float bits
/// of any upstream op move the final pose a little while the winning hypothesis stays the same.
/// Measured on the 3DMatch fixture: 0.030-0.040 deg (single-threaded BLAS, the VN frame product
/// as broadcasts), below 0.01 deg with a threaded BLAS. A wrong chain is off by tens of degrees.
constexpr double kRefinedPoseDeg = 0.05;

std::vector<Eigen::Vector3f> toVec(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous();
  std::vector<Eigen::Vector3f> v(static_cast<std::size_t>(c.size(0)));
  std::memcpy(static_cast<void*>(v.data()), c.data_ptr<float>(),
              v.size() * sizeof(Eigen::Vector3f));
  return v;
}

learned::PyramidTensors storedInputs(const std::string& cfg) {
  learned::PyramidTensors p;
  const std::string d = cfg + "/inputs/";
  for (int l = 0; l < 4; ++l) {
    p.points[static_cast<std::size_t>(l)] =
        test::fixture(d + "points_l" + std::to_string(l) + ".npy");
    const torch::Tensor len = test::fixture(d + "lengths_l" + std::to_string(l) + ".npy");
    p.lengths[static_cast<std::size_t>(l)] = {len[0].item<int64_t>(), len[1].item<int64_t>()};
  }
  for (int l = 0; l < 3; ++l) {
    p.neighbors[static_cast<std::size_t>(l)] =
        test::fixture(d + "neighbors_l" + std::to_string(l + 1) + ".npy");
    p.subsampling[static_cast<std::size_t>(l)] =
        test::fixture(d + "subsampling_l" + std::to_string(l) + ".npy");
  }
  for (int l = 0; l < 2; ++l)
    p.upsampling[static_cast<std::size_t>(l)] =
        test::fixture(d + "upsampling_l" + std::to_string(l) + ".npy");
  return p;
}

Eigen::Isometry3d toPose(const torch::Tensor& t) {
  const torch::Tensor T = t.to(torch::kDouble).contiguous();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) pose.matrix()(i, j) = T[i][j].item<double>();
  return pose;
}

std::shared_ptr<ParenetModel> fixtureModel(const std::string& cfg) {
  return importReferenceWeights(test::parityDir() / cfg, parenetConfigByName(cfg));
}

}  // namespace

class TestParenet : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void parameterCounts_data();
  void parameterCounts();
  void saveLoadRoundTrip();
  void corruptOrMismatchedModelIsClearError();
  void editedOrNonFiniteModelIsRefused();
  void networkFromStoredInputsMatchesReference_data();
  void networkFromStoredInputsMatchesReference();
  void engineFromRawPointsMatchesReference();
  void groundTruthIsNeverAnInput();
  void objectTooSmallForTheModelIsAClearError();
  void verificationNamesItsRunnerUp();
  void gridConsensusPicksByPooledSupport();
  void gridConsensusStopsOnceTwoAgree();
  void gridPlacementsOutOfRangeAreRefused();
};

void TestParenet::parameterCounts_data() {
  QTest::addColumn<QString>("config");
  QTest::addColumn<qlonglong>("total");
  QTest::newRow("3dmatch") << "3dmatch" << 3839984LL;
  QTest::newRow("kitti") << "kitti" << 2078128LL;
  QTest::newRow("3dmatch-5cm") << "3dmatch-5cm" << 3839984LL;  // same network, coarser input
  QTest::newRow("3dmatch-5cm-dense") << "3dmatch-5cm-dense" << 3839984LL;  // denser levels
}

void TestParenet::parameterCounts() {
  QFETCH(QString, config);
  QFETCH(qlonglong, total);
  const auto model = makeParenetModel(parenetConfigByName(config.toStdString()));
  QCOMPARE(static_cast<qlonglong>(totalParameterCount(*model)), total);
}

void TestParenet::saveLoadRoundTrip() {
  QTemporaryDir dir;
  const auto a = makeParenetModel(parenetConfigByName("kitti"), 5);
  const std::filesystem::path file = dir.filePath("m.pt").toStdString();
  saveParenetModel(*a, file);
  const auto b = loadParenetModel(file);
  QCOMPARE(modelConfig(*b).name, std::string("kitti"));
  // The input voxel travels with the model file (the workbench picks the configuration from it).
  const auto c = makeParenetModel(parenetConfigByName("3dmatch-5cm"));
  saveParenetModel(*c, dir.filePath("c.pt").toStdString());
  const ParenetConfig cc = modelConfig(*loadParenetModel(dir.filePath("c.pt").toStdString()));
  QCOMPARE(cc.initVoxelSize, 0.05);
  QCOMPARE(cc.sigmaD, 0.2);
  QCOMPARE(cc.acceptanceRadius, 0.2);
  // So does the level spacing: the dense configuration's superpoints are 20.48 cm apart, not 40.
  const auto d = makeParenetModel(parenetConfigByName("3dmatch-5cm-dense"));
  saveParenetModel(*d, dir.filePath("d.pt").toStdString());
  const ParenetConfig dc = modelConfig(*loadParenetModel(dir.filePath("d.pt").toStdString()));
  QCOMPARE(dc.name, std::string("3dmatch-5cm-dense"));
  QCOMPARE(dc.initVoxelSize, 0.05);
  QVERIFY(std::abs(dc.levelVoxel(3) - 0.2048) < 1e-12);
  QVERIFY(std::abs(cc.levelVoxel(3) - 0.4) < 1e-12);
  const auto pa = a->net->named_parameters(true), pb = b->net->named_parameters(true);
  QCOMPARE(pa.size(), pb.size());
  for (const auto& p : pa) QVERIFY2(torch::equal(p.value(), pb[p.key()]), p.key().c_str());
  for (const auto& buf : a->net->named_buffers(true))
    QVERIFY(torch::equal(buf.value(), b->net->named_buffers(true)[buf.key()]));
}

void TestParenet::corruptOrMismatchedModelIsClearError() {
  QTemporaryDir dir;
  const std::filesystem::path missing = dir.filePath("none.pt").toStdString();
  QVERIFY_THROWS_EXCEPTION(ModelLoadError, (void)loadParenetModel(missing));
  const std::filesystem::path garbage = dir.filePath("garbage.pt").toStdString();
  std::ofstream(garbage) << "definitely not a model";
  try {
    (void)loadParenetModel(garbage);
    QFAIL("garbage loaded");
  } catch (const ModelLoadError& e) {
    QVERIFY(QString(e.what()).contains("garbage.pt"));
  }
  const std::filesystem::path good = dir.filePath("good.pt").toStdString();
  saveParenetModel(*makeParenetModel(ParenetConfig{}), good);
  const auto size = std::filesystem::file_size(good);
  std::filesystem::resize_file(good, size / 2);  // truncated
  QVERIFY_THROWS_EXCEPTION(ModelLoadError, (void)loadParenetModel(good));
  // Reference weights for one config do not import into the other.
  PARE_REQUIRE_FIXTURES("kitti/weights");
  QVERIFY_THROWS_EXCEPTION(
      ModelLoadError, (void)importReferenceWeights(test::parityDir() / "kitti", ParenetConfig{}));
}

void TestParenet::editedOrNonFiniteModelIsRefused() {
  // A model file whose stored settings were edited (sigma_d 0, 7 attention heads) or whose
  // weights hold a NaN: refused on load, naming the file, instead of an internal error later.
  // Written as format version 1 (no checksum), which still loads, so that only these checks stand.
  QTemporaryDir dir;
  const auto model = makeParenetModel(parenetConfigByName("3dmatch-5cm"));
  const std::filesystem::path good = dir.filePath("good.pt").toStdString();
  saveParenetModel(*model, good);
  std::string config;
  {
    torch::serialize::InputArchive in;
    in.load_from(good.string());
    c10::IValue text;
    in.read("pare.config", text);
    config = text.toStringRef();
  }
  const auto writeV1 = [&](const char* name, const std::string& text, bool nan) {
    torch::serialize::OutputArchive out;
    out.write("pare.format", c10::IValue(std::string("pare-workbench parenet weights")));
    out.write("pare.version", c10::IValue(static_cast<int64_t>(1)));
    out.write("pare.config", c10::IValue(text));
    bool first = true;
    for (const auto& p : model->net->named_parameters(true)) {
      torch::Tensor t = p.value().detach().clone();
      if (nan && first) t.view(-1)[0] = std::numeric_limits<float>::quiet_NaN();
      first = false;
      out.write(p.key(), t, false);
    }
    for (const auto& b : model->net->named_buffers(true)) out.write(b.key(), b.value(), true);
    const std::string file = dir.filePath(name).toStdString();
    out.save_to(file);
    return std::filesystem::path(file);
  };
  // The config with KEY's line set to "KEY=VALUE" (values are stored at full precision).
  const auto replaced = [&config](const std::string& key, const std::string& value) {
    std::string s = config;
    const auto at = s.find("\n" + key + "=");
    if (at == std::string::npos) return std::string();
    const auto end = s.find('\n', at + 1);
    return s.replace(at + 1, end - at - 1, key + "=" + value);
  };
  QVERIFY(loadParenetModel(writeV1("v1.pt", config, false)));
  for (const auto& [name, text, nan, word] :
       {std::tuple{"sigma.pt", replaced("sigmaD", "0"), false, "sigmaD"},
        std::tuple{"heads.pt", replaced("numHeads", "7"), false, "numHeads"},
        std::tuple{"nan.pt", config, true, "NaN"}}) {
    QVERIFY2(!text.empty(), name);
    try {
      (void)loadParenetModel(writeV1(name, text, nan));
      QFAIL(qPrintable(QString("%1 loaded").arg(name)));
    } catch (const ModelLoadError& e) {
      QVERIFY2(QString(e.what()).contains(name) && QString(e.what()).contains(word), e.what());
    }
  }
}

void TestParenet::networkFromStoredInputsMatchesReference_data() {
  QTest::addColumn<QString>("config");
  QTest::newRow("3dmatch") << "3dmatch";
  QTest::newRow("kitti") << "kitti";
}

void TestParenet::networkFromStoredInputsMatchesReference() {
  QFETCH(QString, config);
  const std::string cfg = config.toStdString();
  PARE_REQUIRE_FIXTURES(cfg + "/weights");
  const auto model = fixtureModel(cfg);
  torch::NoGradGuard g;
  ProgressScope progress({});
  learned::InferenceOutput out;
  try {
    out = model->net->infer(storedInputs(cfg), progress);
  } catch (const std::exception& e) {
    QFAIL(e.what());
  }
  // Chained end to end from the stored inputs: each stage gets our previous stage's output, so
  // the errors of the per-stage tests (tst_backbone, tst_transformer...) add up. The fixtures
  // README §7 reports that chaining amplifies noise (a few flipped coarse choices even between
  // BLAS builds) while the final transform stays within ~4e-5.
  const auto every = [](const torch::Tensor& t, const torch::Tensor& like) {
    const int64_t step = (t.size(0) + like.size(0) - 1) / like.size(0);  // "every s-th row"
    return t.slice(0, 0, step * like.size(0), step);
  };
  // Each feature tensor is bounded in relative RMS (chained errors are broad but small) and in
  // max |diff| relative to the tensor's largest entry (the isolated VN-LeakyReLU mask flips).
  // Measured (3dmatch / kitti): relative RMS feats_l1 1.4e-5 / 5.7e-6, feats_l3 1.5e-4 / 7.9e-5,
  // ri_feats_c 1.0e-3 / 4.2e-4, *_feats_c <= 1.3e-3 / 4.3e-4.
  const auto check = [&](const char* name, const torch::Tensor& actual, const std::string& file,
                         double relRmsTol) {
    const torch::Tensor expected = test::fixture(cfg + "/" + file).to(torch::kDouble);
    const torch::Tensor a =
        (actual.size(0) == expected.size(0) ? actual : every(actual, expected)).to(torch::kDouble);
    QCOMPARE(a.sizes(), expected.sizes());
    const torch::Tensor diff = (a - expected).abs();
    const double relRms =
        (diff.pow(2).mean().sqrt() / expected.pow(2).mean().sqrt()).item<double>();
    const double relMax = (diff.max() / expected.abs().max()).item<double>();
    qInfo("%s %s: relative rms %.3g, max |diff| / max |x| %.3g", cfg.c_str(), name, relRms, relMax);
    QVERIFY2(relRms <= relRmsTol && relMax <= 0.02,
             qPrintable(QString::fromStdString(cfg + " " + name + ": " +
                                               test::describeDiff(a, expected))));
  };
  const std::vector<std::tuple<const char*, torch::Tensor, const char*, double>> stages = {
      {"feats_l1", out.backbone.featsL1, "backbone/feats_l1.npy", 1e-4},
      {"feats_l3", out.backbone.featsL3, "backbone/feats_l3.npy", 1e-3},
      {"ri_feats_c", out.backbone.riFeatsC, "backbone/ri_feats_c.npy", 5e-3},
      {"m_scores", out.backbone.mScores, "backbone/m_scores.npy", 1e-3},
      {"ref_feats_c", out.coarse.refFeats, "transformer/ref_feats_c.npy", 5e-3},
      {"src_feats_c", out.coarse.srcFeats, "transformer/src_feats_c.npy", 5e-3}};
  for (const auto& [name, tensor, file, tol] : stages) {
    check(name, tensor, file, tol);
    if (QTest::currentTestFailed()) return;
  }
  const torch::Tensor refCorr =
      test::fixture(cfg + "/coarse/ref_node_corr_indices.npy").to(torch::kLong);
  const torch::Tensor srcCorr =
      test::fixture(cfg + "/coarse/src_node_corr_indices.npy").to(torch::kLong);
  const int64_t n = refCorr.size(0);
  const auto key = [](const torch::Tensor& r, const torch::Tensor& c) { return r * 100000 + c; };
  const torch::Tensor ours = key(out.nodeCorrespondences.refIndices.to(torch::kLong),
                                 out.nodeCorrespondences.srcIndices.to(torch::kLong));
  const int64_t common = torch::isin(ours, key(refCorr, srcCorr)).sum().item<int64_t>();
  qInfo("%s: %lld of %lld coarse correspondences in common", cfg.c_str(),
        static_cast<long long>(common), static_cast<long long>(n));
  QVERIFY(common >= n * 9 / 10);
  QCOMPARE(out.fine.best, test::fixture(cfg + "/fine/best_hypothesis_index.npy").item<int64_t>());
  // Translation tolerance scales with the scene: 1 mm at 3DMatch's 2.5 cm voxel, 12 mm for the
  // 12x-scaled KITTI pair (measured 0.09 mm / 1.2 mm).
  PARE_EXPECT_POSE_NEAR(toPose(test::fixture(cfg + "/fine/estimated_transform.npy")),
                        toPose(out.fine.estimatedTransform), kRefinedPoseDeg,
                        0.04 * model->net->config.initVoxelSize);
}

void TestParenet::engineFromRawPointsMatchesReference() {
  PARE_REQUIRE_FIXTURES("3dmatch/weights");
  const torch::Tensor l0 = test::fixture("3dmatch/inputs/points_l0.npy");
  const int64_t nRef = test::fixture("3dmatch/inputs/lengths_l0.npy")[0].item<int64_t>();
  auto ref = std::make_shared<PointCloud>();
  auto src = std::make_shared<PointCloud>();
  ref->points = toVec(l0.narrow(0, 0, nRef));
  src->points = toVec(l0.narrow(0, nRef, l0.size(0) - nRef));
  ParenetEngineConfig ec;
  ec.voxelizeInput = false;     // the fixture fed the points as they are
  ec.referenceKnnOrder = true;  // bit-identical k-NN tables (tst_preprocessing)
  ec.verifyWithIcp = false;     // the reference's LGR pose, not ours
  ec.gridPlacements = 1;        // the reference's grids only
  const ParenetEngine engine(fixtureModel("3dmatch"), ec);
  const RegistrationResult r = engine.run({src, ref, Eigen::Isometry3d::Identity()});
  QCOMPARE(r.status, RegistrationStatus::Ok);
  // Random weights register nothing (the fixture's RE is 111 deg against the ground truth), so
  // this is a chaotic function of every upstream number: the same winner and transform as the
  // reference means the whole chain agrees.
  QCOMPARE(r.winningHypothesis,
           test::fixture("3dmatch/fine/best_hypothesis_index.npy").item<int>());
  PARE_EXPECT_POSE_NEAR(toPose(test::fixture("3dmatch/fine/estimated_transform.npy")),
                        r.T_target_source, kRefinedPoseDeg, 1e-3);
  QCOMPARE(r.superpointMatches.size(), std::size_t(256));
  QCOMPARE(r.hypotheses.size(), std::size_t(2000));
  QCOMPARE(r.pointMatches.size(), std::size_t(2000));
  QVERIFY(r.winningHypothesis >= 0);
  QVERIFY(r.timings.size() >= 6);
}

void TestParenet::groundTruthIsNeverAnInput() {
  // Run the engine twice: once plainly, once after reading the pair's ground truth (as the GUI
  // and CLI do). The engine has no GT parameter; results must be identical.
  PARE_REQUIRE_FIXTURES("3dmatch/weights");
  const auto dir = test::sharedDir() / "3dmatch-demo-geotr";
  if (!std::filesystem::exists(dir)) QSKIP("demo pair absent");
  const torch::Tensor s = learned::loadNpyTensor(dir / "src.npy").to(torch::kFloat32);
  const torch::Tensor t = learned::loadNpyTensor(dir / "ref.npy").to(torch::kFloat32);
  auto src = std::make_shared<PointCloud>(), ref = std::make_shared<PointCloud>();
  src->points = toVec(s);
  ref->points = toVec(t);
  ParenetEngineConfig ec;
  ec.gridPlacements = 2;  // the consensus too: it must not depend on anything but the clouds
  const ParenetEngine engine(fixtureModel("3dmatch"), ec);
  const RegistrationResult a = engine.run({src, ref, Eigen::Isometry3d::Identity()});
  const torch::Tensor gt = learned::loadNpyTensor(dir / "gt.npy");  // loaded, never passed
  QCOMPARE(gt.size(0), int64_t(4));
  const RegistrationResult b = engine.run({src, ref, Eigen::Isometry3d::Identity()});
  QVERIFY(a.T_target_source.matrix() == b.T_target_source.matrix());
  QCOMPARE(a.pointMatches.size(), b.pointMatches.size());
  QCOMPARE(a.winningHypothesis, b.winningHypothesis);
}

void TestParenet::objectTooSmallForTheModelIsAClearError() {
  // A 15 cm object at the 5 cm input voxel leaves a handful of superpoints: the error says so and
  // points to FPFH, instead of failing inside the geometric embedding.
  auto small = std::make_shared<PointCloud>();
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j)
      small->points.emplace_back(0.005f * i, 0.005f * j, 0.002f * ((i + j) % 7));
  const ParenetEngine engine(makeParenetModel(parenetConfigByName("3dmatch-5cm")));
  try {
    (void)engine.run({small, small, Eigen::Isometry3d::Identity()});
    QFAIL("expected InvalidInput");
  } catch (const InvalidInput& e) {
    const QString m = e.what();
    QVERIFY2(m.contains("source cloud (0.14 x 0.14 x 0.01 m)") && m.contains("superpoints") &&
                 m.contains("0.05 m input voxel") && m.contains("fpfh"),
             e.what());
  }
}

void TestParenet::verificationNamesItsRunnerUp() {
  // With the verification on, the fit check names the hypothesis behind the runner-up pose (the
  // workbench's "Show runner-up"): present exactly when a clearly different pose fits at all.
  PARE_REQUIRE_FIXTURES("3dmatch/weights");
  const auto dir = test::sharedDir() / "3dmatch-demo-geotr";
  if (!std::filesystem::exists(dir)) QSKIP("demo pair absent");
  auto src = std::make_shared<PointCloud>(), ref = std::make_shared<PointCloud>();
  src->points = toVec(learned::loadNpyTensor(dir / "src.npy").to(torch::kFloat32));
  ref->points = toVec(learned::loadNpyTensor(dir / "ref.npy").to(torch::kFloat32));
  ParenetEngineConfig ec;
  ec.gridPlacements = 1;  // one run's verification
  const RegistrationResult r =
      ParenetEngine(fixtureModel("3dmatch"), ec).run({src, ref, Eigen::Isometry3d::Identity()});
  QVERIFY(r.fitCheck.has_value());
  const PoseFitCheck& f = *r.fitCheck;
  QVERIFY2(f.runnerUpFitness > 0.0 && f.distinctPoses > 1,
           "the demo pair has more than one distinct refined pose");
  QVERIFY(f.runnerUpFitness <= f.fitness);
  QVERIFY2(f.runnerUpHypothesis >= 0 &&
               static_cast<std::size_t>(f.runnerUpHypothesis) < r.hypotheses.size(),
           qPrintable(QString::number(f.runnerUpHypothesis)));
  QVERIFY(f.runnerUpHypothesis != r.winningHypothesis);
}

void TestParenet::gridConsensusPicksByPooledSupport() {
  // Each placement run alone, then the consensus over the same placements: the consensus returns
  // the run whose pose the pooled matches of all three support most, bit for bit. Untrained
  // weights on the bundled pair (5 cm config): every placement lands somewhere else, so the
  // choice is not trivial.
  const auto dir = test::resourcesDir() / "sample";
  const auto src = std::make_shared<PointCloud>(io::readCloud((dir / "src.npy").string()));
  const auto ref = std::make_shared<PointCloud>(io::readCloud((dir / "ref.npy").string()));
  const RegistrationInput input(src, ref);
  const std::shared_ptr<const ParenetModel> model =
      makeParenetModel(parenetConfigByName("3dmatch-5cm"));
  ParenetEngineConfig ec;
  ec.gridPlacements = 1;
  std::vector<RegistrationResult> alone;
  for (int k = 0; k < 3; ++k) {
    ec.firstGridPlacement = k;
    alone.push_back(ParenetEngine(model, ec).run(input));
    QCOMPARE(alone.back().status, RegistrationStatus::Ok);
  }
  // The placements see different grids: their superpoints differ.
  QVERIFY(alone[0].sourceSuperpoints != alone[1].sourceSuperpoints);
  QVERIFY(alone[1].targetSuperpoints != alone[2].targetSuperpoints);
  ec.firstGridPlacement = 0;
  ec.gridPlacements = 3;
  ec.earlyExitMargin = 0.0;  // all three, to compare with the three runs alone
  const RegistrationResult r = ParenetEngine(model, ec).run(input);
  QVERIFY(std::find(r.sizes.begin(), r.sizes.end(),
                    std::pair<std::string, std::size_t>("grid placements run", 3)) !=
          r.sizes.end());
  const PooledSupport expected = pooledSupport(alone, ec.consensusRadius);
  QVERIFY(expected.best >= 0);
  qInfo("pooled support of placements 0-2: %zu %zu %zu of %zu; placement %d wins",
        expected.support[0], expected.support[1], expected.support[2], expected.pooled,
        expected.best);
  const auto& winner = alone[static_cast<std::size_t>(expected.best)];
  QCOMPARE(r.status, RegistrationStatus::Ok);
  QVERIFY(r.T_target_source.matrix() == winner.T_target_source.matrix());
  QCOMPARE(r.pointMatches.size(), winner.pointMatches.size());
  QVERIFY(r.sourceSuperpoints == winner.sourceSuperpoints);
  const QString note = QStringLiteral("placement %1 (").arg(expected.best);
  const QString wins = QStringLiteral("wins with %1 of %2 pooled")
                           .arg(expected.support[static_cast<std::size_t>(expected.best)])
                           .arg(expected.pooled);
  const bool noted = std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) {
    return QString::fromStdString(n).contains(note) && QString::fromStdString(n).contains(wins);
  });
  QVERIFY2(noted, qPrintable(QStringLiteral("expected a note with '%1' and '%2'").arg(note, wins)));
  // Stages are summed over the runs (the total stays the work done), and the pick is a stage.
  const auto seconds = [](const RegistrationResult& x,
                          const std::string& stage) {  // -1: no such stage
    for (const StageTiming& t : x.timings)
      if (t.stage == stage) return t.seconds;
    return -1.0;
  };
  QVERIFY(seconds(r, "grid consensus") >= 0.0);
  double backbone = 0.0;
  for (const RegistrationResult& a : alone) backbone += seconds(a, "backbone");
  QVERIFY2(seconds(r, "backbone") > 0.33 * backbone && seconds(r, "backbone") < 3.0 * backbone,
           qPrintable(QStringLiteral("consensus backbone %1 s, three runs alone %2 s")
                          .arg(seconds(r, "backbone"))
                          .arg(backbone)));
}

void TestParenet::gridConsensusStopsOnceTwoAgree() {
  // The bundled model on the bundled pair: the first placements agree on the right pose, far
  // ahead of any other, so the consensus of 8 stops early, says so, and keeps that pose.
  const auto file = defaultIndoorModelFile(test::resourcesDir());
  if (file.empty()) QSKIP("no bundled model in resources/models");
  const auto dir = test::resourcesDir() / "sample";
  const RegistrationInput input(
      std::make_shared<PointCloud>(io::readCloud((dir / "src.npy").string())),
      std::make_shared<PointCloud>(io::readCloud((dir / "ref.npy").string())));
  const ParenetEngineConfig ec;
  QCOMPARE(ec.gridPlacements, 8);
  const RegistrationResult r = ParenetEngine(loadParenetModel(file), ec).run(input);
  QCOMPARE(r.status, RegistrationStatus::Ok);
  PARE_EXPECT_POSE_NEAR(io::readTransform(dir / "gt.npy"), r.T_target_source, 3.0, 0.1);
  std::size_t used = 0;
  for (const auto& [name, n] : r.sizes)
    if (name == "grid placements run") used = n;
  qInfo("grid placements run: %zu of 8", used);
  QVERIFY2(used >= 2 && used < 8, qPrintable(QString::number(used)));
  const bool noted = std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) {
    return n.rfind("grid consensus stopped after " + std::to_string(used) + " of 8 placements",
                   0) == 0;
  });
  QVERIFY(noted);
}

void TestParenet::gridPlacementsOutOfRangeAreRefused() {
  const std::shared_ptr<const ParenetModel> model =
      makeParenetModel(parenetConfigByName("3dmatch-5cm"));
  for (const auto& [k, first] :
       {std::pair{0, 0}, std::pair{9, 0}, std::pair{2, 7}, std::pair{1, -1}}) {
    ParenetEngineConfig ec;
    ec.gridPlacements = k;
    ec.firstGridPlacement = first;
    QVERIFY_THROWS_EXCEPTION(InvalidInput, ParenetEngine(model, ec));
  }
  ParenetEngineConfig ec;
  ec.consensusRadius = 0.0;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, ParenetEngine(model, ec));
}

QTEST_APPLESS_MAIN(TestParenet)
#include "tst_parenet.moc"
