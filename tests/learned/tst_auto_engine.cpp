// The auto engine: PARE-Net and FPFH + RANSAC candidates judged by one ICP fit check.
#include <pare/io/cloud_io.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/learned/auto_engine.hpp>
#include <pare/resources.hpp>

#include <algorithm>

#include "test_support.hpp"

using namespace pare;

namespace {

struct SamplePair {
  std::shared_ptr<const PointCloud> source, target;
  Eigen::Isometry3d gt;
};

SamplePair samplePair() {
  const auto dir = test::resourcesDir() / "sample";
  return {std::make_shared<PointCloud>(io::readCloud(dir / "src.npy")),
          std::make_shared<PointCloud>(io::readCloud(dir / "ref.npy")),
          io::readTransform(dir / "gt.npy")};
}

bool hasNote(const RegistrationResult& r, const std::string& text) {
  return std::any_of(r.notes.begin(), r.notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

}  // namespace

class TestAutoEngine : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void picksTheCandidateTheFeaturesSupport();
  void bundledModelRegistersTheSample();
  void objectsRunFpfhAlone();
  void cancelStops();
};

void TestAutoEngine::picksTheCandidateTheFeaturesSupport() {
  // Untrained weights propose nonsense; FPFH's candidates are right. The pooled pick must
  // return an FPFH-quality pose and say that FPFH's candidate won.
  const SamplePair p = samplePair();
  AutoEngineConfig c;
  c.parenet.numThreads = 2;
  const AutoEngine engine(makeParenetModel(parenetConfigByName("3dmatch-5cm")), c);
  const RegistrationResult r = engine.run({p.source, p.target, Eigen::Isometry3d::Identity()});
  QCOMPARE(r.engine, std::string("auto"));
  QCOMPARE(r.status, RegistrationStatus::Ok);
  PARE_EXPECT_POSE_NEAR(p.gt, r.T_target_source, 3.0, 0.1);
  QVERIFY2(hasNote(r, "auto: fpfh's candidate won: the chosen pose refines fpfh"),
           r.notes.front().c_str());
  QVERIFY(r.fitCheck.has_value() && r.fitCheck->fitness > 0.0);
  // Whose candidate won and by what margin, for the JSON and the confidence.
  QVERIFY(r.pick.has_value());
  QCOMPARE(r.pick->engine, std::string("fpfh"));
  QVERIFY2(
      r.pick->support > r.pick->runnerUpSupport,
      (std::to_string(r.pick->support) + " vs " + std::to_string(r.pick->runnerUpSupport)).c_str());
  // Both engines' hypotheses are kept, each tagged with its engine.
  const auto count = [&r](const char* e) {
    return std::count_if(r.hypotheses.begin(), r.hypotheses.end(),
                         [e](const Hypothesis& h) { return h.engine == e; });
  };
  QVERIFY(count("parenet") > 0 && count("fpfh") > 0);
  QCOMPARE(static_cast<std::size_t>(count("parenet") + count("fpfh")), r.hypotheses.size());
  for (const Hypothesis& h : r.hypotheses) {
    for (const int m : h.fromMatches)
      QVERIFY(m >= 0 && static_cast<std::size_t>(m) < r.pointMatches.size());
  }
  QVERIFY(r.winningHypothesis < 0 ||
          r.hypotheses[static_cast<std::size_t>(r.winningHypothesis)].engine == "fpfh");
}

void TestAutoEngine::bundledModelRegistersTheSample() {
  const auto file = defaultIndoorModelFile(test::resourcesDir());
  if (file.empty()) QSKIP("no bundled model in resources/models");
  const SamplePair p = samplePair();
  const AutoEngine engine(loadParenetModel(file));
  const RegistrationResult r = engine.run({p.source, p.target, Eigen::Isometry3d::Identity()});
  QCOMPARE(r.status, RegistrationStatus::Ok);
  PARE_EXPECT_POSE_NEAR(p.gt, r.T_target_source, 3.0, 0.1);
  qInfo("%s", r.notes.front().c_str());
  QVERIFY(hasNote(r, "'s candidate won: the chosen pose refines"));
  QVERIFY(r.pick && (r.pick->engine == "parenet" || r.pick->engine == "fpfh"));
}

void TestAutoEngine::objectsRunFpfhAlone() {
  // A 15 cm object gives one superpoint at the 5 cm model's 0.4 m: FPFH alone, with its own ICP.
  auto object = std::make_shared<PointCloud>();
  object->points = test::uniformPoints(3000, 4, 0.0f, 0.15f);
  const AutoEngine engine(makeParenetModel(parenetConfigByName("3dmatch-5cm")));
  const RegistrationResult r = engine.run({object, object, Eigen::Isometry3d::Identity()});
  QCOMPARE(r.engine, std::string("auto"));
  QVERIFY2(hasNote(r, "auto: FPFH alone"), r.notes.empty() ? "" : r.notes.front().c_str());
  for (const Hypothesis& h : r.hypotheses) QCOMPARE(h.engine, std::string("fpfh"));
}

void TestAutoEngine::cancelStops() {
  const SamplePair p = samplePair();
  const AutoEngine engine(makeParenetModel(parenetConfigByName("3dmatch-5cm")));
  int calls = 0;
  const RegistrationResult r =
      engine.run({p.source, p.target, Eigen::Isometry3d::Identity()},
                 [&calls](float, const std::string&) { return ++calls < 3; });
  QCOMPARE(r.status, RegistrationStatus::Cancelled);
}

QTEST_GUILESS_MAIN(TestAutoEngine)
#include "tst_auto_engine.moc"
