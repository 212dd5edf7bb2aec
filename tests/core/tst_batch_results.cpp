// What the batch table, its plots and the report derive from the results of one or two engines
// over a set (issue 28): failures, disagreement between the engines, the plotted series.

#include <pare/eval/batch_results.hpp>

#include <QTest>

#include <cmath>

namespace {

using pare::eval::BatchPlotKind;
using pare::eval::BatchResults;
using pare::eval::PairMetrics;

/// A graded result: RE @p re [deg], registered when under the thresholds.
PairMetrics graded(double re, double te, const char* confidence = "high") {
  PairMetrics m;
  m.ran = true;
  m.re = re;
  m.te = te;
  m.transformOk = re < 15.0 && te < 0.3;
  m.confidence = confidence;
  return m;
}

/// @p n pairs with overlaps 0.05, 0.15, ...; no results yet.
BatchResults results(int n, int engines) {
  auto set = std::make_shared<pare::eval::PairSet>();
  for (int i = 0; i < n; ++i) {
    pare::io::PairEntry pair;
    pair.overlap = 0.05 + 0.1 * i;
    set->pairs.push_back(pair);
    set->names.push_back("pair" + std::to_string(i));
  }
  BatchResults r;
  r.set = set;
  for (int e = 0; e < engines; ++e) r.addEngine(e == 0 ? "auto" : "fpfh");
  return r;
}

int points(const pare::eval::BatchPlotData& d) {
  int n = 0;
  for (const auto& s : d.series) n += static_cast<int>(s.x.size());
  return n;
}

}  // namespace

class TestBatchResults : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void failuresAreErrorsAndMisses();
  void enginesDisagreeOnOutcomeOrPose();
  void cumulativeCountsEveryGradedPair();
  void rateByOverlapBinsPerEngine();
  void engineAgainstEngineGroupsThePairs();
  void confidenceTableCountsRegisteredPerLevel();
};

void TestBatchResults::failuresAreErrorsAndMisses() {
  QVERIFY(!pare::eval::failed(std::nullopt));  // not run is not a failure
  QVERIFY(!pare::eval::failed(graded(2.0, 0.05)));
  QVERIFY(pare::eval::failed(graded(20.0, 0.05)));
  PairMetrics error;
  error.status = "file not found";
  QVERIFY(pare::eval::failed(error));
  PairMetrics unknown = graded(90.0, 3.0);
  unknown.hasGroundTruth = false;
  QVERIFY(!pare::eval::failed(unknown));  // nothing to grade against
}

void TestBatchResults::enginesDisagreeOnOutcomeOrPose() {
  const pare::eval::MetricsConfig config;
  BatchResults r = results(4, 2);
  r.metrics[0][0] = graded(2.0, 0.05);
  r.metrics[1][0] = graded(40.0, 1.0);  // one registered, the other not
  r.metrics[0][1] = graded(2.0, 0.05);
  r.metrics[1][1] = graded(3.0, 0.08);  // both registered
  r.metrics[0][2] = graded(2.0, 0.05);  // the second has no result yet
  // Without ground truth: the poses decide.
  for (std::size_t e = 0; e < 2; ++e) {
    r.metrics[e][3] = graded(0.0, 0.0);
    r.metrics[e][3]->hasGroundTruth = false;
  }
  r.poses[0][3] = Eigen::Isometry3d::Identity();
  r.poses[1][3] = Eigen::Isometry3d(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  QVERIFY(pare::eval::enginesDisagree(r, 0, config));
  QVERIFY(!pare::eval::enginesDisagree(r, 1, config));
  QVERIFY(!pare::eval::enginesDisagree(r, 2, config));
  QVERIFY(!pare::eval::enginesDisagree(r, 3, config));  // 5.7 deg apart: the same answer
  r.poses[1][3] = Eigen::Isometry3d(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  QVERIFY(pare::eval::enginesDisagree(r, 3, config));  // 28.6 deg apart
  r.poses[1][3] = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.4, 0.0));
  QVERIFY(pare::eval::enginesDisagree(r, 3, config));               // 0.4 m apart
  QVERIFY(!pare::eval::enginesDisagree(results(4, 1), 0, config));  // one engine
}

void TestBatchResults::cumulativeCountsEveryGradedPair() {
  BatchResults r = results(4, 1);
  r.metrics[0][0] = graded(3.0, 0.1);
  r.metrics[0][1] = graded(1.0, 0.05);
  r.metrics[0][2] = PairMetrics{};  // an error: counted, never reached
  const auto d = pare::eval::batchPlot(r, BatchPlotKind::CumulativeRe);
  QCOMPARE(d.series.size(), std::size_t{1});
  const auto& s = d.series[0];
  QCOMPARE(s.x, (std::vector<double>{1.0, 3.0}));
  QCOMPARE(s.y, (std::vector<double>{1.0 / 3.0, 2.0 / 3.0}));
  QCOMPARE(s.pairs, (std::vector<int>{1, 0}));
  QCOMPARE(d.xMax, 3.0);
  QVERIFY(pare::eval::batchPlot(results(2, 1), BatchPlotKind::CumulativeRe).series.empty());
}

void TestBatchResults::rateByOverlapBinsPerEngine() {
  BatchResults r = results(3, 2);
  r.metrics[0][0] = graded(2.0, 0.05);
  r.metrics[1][0] = graded(30.0, 0.05);
  r.metrics[0][2] = graded(2.0, 0.05);
  r.metrics[1][2] = graded(2.0, 0.05);
  const auto d = pare::eval::batchPlot(r, BatchPlotKind::RateByOverlap);
  QVERIFY(d.bars);
  QCOMPARE(d.series.size(), std::size_t{2});
  QCOMPARE(d.series[0].name, std::string("auto"));
  QCOMPARE(d.series[0].y, (std::vector<double>{1.0, 1.0}));
  QCOMPARE(d.series[1].y, (std::vector<double>{0.0, 1.0}));
  QCOMPARE(d.series[1].x.size(), std::size_t{2});
  QVERIFY(std::abs(d.series[1].x[1] - 0.25) < 1e-12);  // pair 2: overlap 0.25, bin 0.2-0.3
}

void TestBatchResults::engineAgainstEngineGroupsThePairs() {
  QVERIFY(pare::eval::batchPlot(results(2, 1), BatchPlotKind::EngineVsEngine).series.empty());
  BatchResults r = results(5, 2);
  r.metrics[0][0] = graded(2.0, 0.05);
  r.metrics[1][0] = graded(3.0, 0.05);  // both
  r.metrics[0][1] = graded(2.0, 0.05);
  r.metrics[1][1] = graded(120.0, 2.0);  // only the first: drawn at the 45 deg edge
  r.metrics[0][2] = PairMetrics{};       // an error of the first
  r.metrics[1][2] = graded(1.0, 0.05);
  r.metrics[0][3] = graded(30.0, 1.0);  // the second has no result: not drawn
  const auto d = pare::eval::batchPlot(r, BatchPlotKind::EngineVsEngine);
  QVERIFY(d.points);
  QCOMPARE(points(d), 3);
  QCOMPARE(d.series.size(), std::size_t{3});
  QCOMPARE(d.series[0].name, std::string("both registered"));
  QCOMPARE(d.series[1].name, std::string("only the first"));
  QCOMPARE(d.series[1].y, (std::vector<double>{pare::eval::kEngineVsEngineMaxRe}));
  QCOMPARE(d.series[2].name, std::string("only the second"));
  QCOMPARE(d.series[2].x, (std::vector<double>{pare::eval::kEngineVsEngineMaxRe}));
  QCOMPARE(d.series[2].pairs, (std::vector<int>{2}));
}

void TestBatchResults::confidenceTableCountsRegisteredPerLevel() {
  BatchResults r = results(5, 1);
  r.metrics[0][0] = graded(2.0, 0.05, "high");
  r.metrics[0][1] = graded(40.0, 0.05, "high");  // a confident failure: it must show
  r.metrics[0][2] = graded(2.0, 0.05, "low");
  r.metrics[0][3] = graded(2.0, 0.05, "");  // no level: unknown
  r.metrics[0][4] = PairMetrics{};          // an error: not graded
  const auto rows = pare::eval::confidenceTable(r, 0);
  QCOMPARE(rows.size(), std::size_t{3});
  QCOMPARE(rows[0].level, std::string("high"));
  QCOMPARE(rows[0].pairs, 2);
  QCOMPARE(rows[0].registered, 1);
  QCOMPARE(rows[1].level, std::string("low"));
  QCOMPARE(rows[1].registered, 1);
  QCOMPARE(rows[2].level, std::string("unknown"));
  QVERIFY(pare::eval::confidenceTable(r, 1).empty());  // no such engine
}

QTEST_GUILESS_MAIN(TestBatchResults)

#include "tst_batch_results.moc"
