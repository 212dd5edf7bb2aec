// The whole PARE-Net engine: parameter counts, weights format (save/load/corruption), reference
// import, network parity from stored inputs, end-to-end parity from raw points, GT independence.
#include "parenet_model.hpp"
#include "parity_support.hpp"
#include "npy_tensor.hpp"
#include "preprocessing.hpp"

#include <pare/error.hpp>
#include <pare/learned/parenet.hpp>

#include <QTemporaryDir>

#include <fstream>

using namespace pare;

namespace {

std::vector<Eigen::Vector3f> toVec(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous();
  std::vector<Eigen::Vector3f> v(static_cast<std::size_t>(c.size(0)));
  std::memcpy(v.data(), c.data_ptr<float>(), v.size() * sizeof(Eigen::Vector3f));
  return v;
}

learned::PyramidTensors storedInputs(const std::string& cfg) {
  learned::PyramidTensors p;
  const std::string d = cfg + "/inputs/";
  for (int l = 0; l < 4; ++l) {
    p.points[static_cast<std::size_t>(l)] = test::fixture(d + "points_l" + std::to_string(l) + ".npy");
    const torch::Tensor len = test::fixture(d + "lengths_l" + std::to_string(l) + ".npy");
    p.lengths[static_cast<std::size_t>(l)] = {len[0].item<int64_t>(), len[1].item<int64_t>()};
  }
  for (int l = 0; l < 3; ++l) {
    p.neighbors[static_cast<std::size_t>(l)] = test::fixture(d + "neighbors_l" + std::to_string(l + 1) + ".npy");
    p.subsampling[static_cast<std::size_t>(l)] = test::fixture(d + "subsampling_l" + std::to_string(l) + ".npy");
  }
  for (int l = 0; l < 2; ++l) p.upsampling[static_cast<std::size_t>(l)] = test::fixture(d + "upsampling_l" + std::to_string(l) + ".npy");
  return p;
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
  void networkFromStoredInputsMatchesReference_data();
  void networkFromStoredInputsMatchesReference();
  void engineFromRawPointsMatchesReference();
  void groundTruthIsNeverAnInput();
};

void TestParenet::parameterCounts_data() {
  QTest::addColumn<QString>("config");
  QTest::addColumn<qlonglong>("total");
  QTest::newRow("3dmatch") << "3dmatch" << 3839984LL;
  QTest::newRow("kitti") << "kitti" << 2078128LL;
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
  const auto pa = a->net->named_parameters(true), pb = b->net->named_parameters(true);
  QCOMPARE(pa.size(), pb.size());
  for (const auto& p : pa) QVERIFY2(torch::equal(p.value(), pb[p.key()]), p.key().c_str());
  for (const auto& buf : a->net->named_buffers(true)) QVERIFY(torch::equal(buf.value(), b->net->named_buffers(true)[buf.key()]));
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
  QVERIFY_THROWS_EXCEPTION(ModelLoadError, (void)importReferenceWeights(test::parityDir() / "kitti", ParenetConfig{}));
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
  // Chained end to end from the stored inputs: the fixtures README §7 reports a few flipped
  // discrete choices with other BLAS/threads but the final transform within ~4e-5.
  PARE_EXPECT_TENSOR_NEAR(out.backbone.featsL1, test::fixture(cfg + "/backbone/feats_l1.npy"), 5e-3);
  PARE_EXPECT_TENSOR_NEAR(out.coarse.refFeats, test::fixture(cfg + "/transformer/ref_feats_c.npy"), 1e-4);
  const torch::Tensor refCorr = test::fixture(cfg + "/coarse/ref_node_corr_indices.npy");
  const auto agree = (out.nodeCorrespondences.refIndices == refCorr).sum().item<int64_t>();
  qInfo("%s: %lld of %lld coarse correspondences identical", cfg.c_str(), static_cast<long long>(agree),
        static_cast<long long>(refCorr.size(0)));
  QVERIFY(agree >= refCorr.size(0) * 9 / 10);
  PARE_EXPECT_TENSOR_NEAR(out.fine.estimatedTransform.to(torch::kFloat32), test::fixture(cfg + "/fine/estimated_transform.npy"), 1e-3);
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
  ec.voxelizeInput = false;  // the fixture fed the points as they are
  const ParenetEngine engine(fixtureModel("3dmatch"), ec);
  const RegistrationResult r = engine.run({src, ref, Eigen::Isometry3d::Identity()});
  QCOMPARE(r.status, RegistrationStatus::Ok);
  const torch::Tensor T = test::fixture("3dmatch/fine/estimated_transform.npy").to(torch::kDouble);
  Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) expected.matrix()(i, j) = T[i][j].item<double>();
  PARE_EXPECT_POSE_NEAR(expected, r.T_target_source, 0.05, 1e-3);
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
  const ParenetEngine engine(fixtureModel("3dmatch"));
  const RegistrationResult a = engine.run({src, ref, Eigen::Isometry3d::Identity()});
  const torch::Tensor gt = learned::loadNpyTensor(dir / "gt.npy");  // loaded, never passed
  QCOMPARE(gt.size(0), int64_t(4));
  const RegistrationResult b = engine.run({src, ref, Eigen::Isometry3d::Identity()});
  QVERIFY(a.T_target_source.matrix() == b.T_target_source.matrix());
  QCOMPARE(a.pointMatches.size(), b.pointMatches.size());
  QCOMPARE(a.winningHypothesis, b.winningHypothesis);
}

QTEST_APPLESS_MAIN(TestParenet)
#include "tst_parenet.moc"
