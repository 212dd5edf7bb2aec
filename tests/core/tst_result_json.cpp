// RegistrationResult as JSON: resultToJson() with every list and resultFromJson() give back the
// same result (the workbench's workspace keeps engine results this way), bit for bit in the
// transforms; damaged text is an error naming the text and the member.

#include <pare/error.hpp>
#include <pare/io/result_json.hpp>

#include <QtTest>

#include <cmath>
#include <string>

#include "test_support.hpp"

namespace {

Eigen::Isometry3d pose(double angle, double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, 0.5, 0.8).normalized()));
  T.pretranslate(Eigen::Vector3d(x, -0.25, 1.0 / 3.0));
  return T;
}

pare::RegistrationResult fullResult() {
  pare::RegistrationResult r;
  r.engine = "auto";
  r.status = pare::RegistrationStatus::NotConverged;
  r.message = "stopped at 30 iterations";
  r.notes = {"auto: parenet's candidate won", "a second note \xc3\xa9"};
  r.T_target_source = pose(0.4, 0.1);
  r.numInliers = 478;
  r.inlierRmse = 0.0581;
  r.fitness = std::nan("");
  r.sourceSuperpoints = {{0.1f, 0.2f, 0.3f}, {1.0f / 3.0f, -2.0f, 5.5f}};
  r.targetSuperpoints = {{-1.0f, 0.0f, 0.25f}};
  r.superpointMatches = {{0, 0, 0.75f}, {1, 0, 0.125f}};
  r.pointMatches = {{{0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}, 0.9f, 1},
                    {{1e-7f, -3.5f, 2.0f}, {7.0f, 8.0f, 9.0f}, 0.1f, -1}};
  for (int i = 0; i < 3; ++i) {
    pare::Hypothesis h;
    h.T_target_source = pose(0.1 * i, 0.01 * i);
    h.numInliers = 100 - i;
    h.fromMatches = {i, 1};
    h.engine = i == 2 ? "fpfh" : "parenet";
    r.hypotheses.push_back(h);
  }
  r.numHypothesesScored = 2000;
  r.winningHypothesis = 1;
  r.fitCheck = pare::PoseFitCheck{0.333, 0.05, 3, 0.02, 2};
  r.pick = pare::EnginePick{"parenet", "fpfh", 60, 4};
  r.timings = {{"parenet backbone", 0.256}, {"fpfh ransac", 0.008}, {"verification", 0.125}};
  r.sizes = {{"source points", 15953}, {"target points", 18977}};
  return r;
}

pare::io::ResultJsonOptions everything() {
  pare::io::ResultJsonOptions options;
  options.includeMatches = true;
  options.includeLayers = true;
  return options;
}

}  // namespace

class TestResultJson : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void roundTripKeepsEverything();
  void listsLeftOutComeBackEmpty();
  void damagedTextNamesTheMember();
};

void TestResultJson::roundTripKeepsEverything() {
  const pare::RegistrationResult in = fullResult();
  const pare::RegistrationResult out =
      pare::io::resultFromJson(pare::io::resultToJson(in, everything()), "test");
  QCOMPARE(out.engine, in.engine);
  QCOMPARE(out.status, in.status);
  QCOMPARE(out.message, in.message);
  QCOMPARE(out.notes, in.notes);
  QVERIFY(out.T_target_source.matrix() == in.T_target_source.matrix());  // bit for bit
  QCOMPARE(out.numInliers, in.numInliers);
  QCOMPARE(out.inlierRmse, in.inlierRmse);
  QVERIFY(std::isnan(out.fitness));  // written as null
  QVERIFY(out.sourceSuperpoints == in.sourceSuperpoints);
  QVERIFY(out.targetSuperpoints == in.targetSuperpoints);
  QCOMPARE(out.superpointMatches.size(), in.superpointMatches.size());
  QCOMPARE(out.superpointMatches[1].sourceIndex, 1);
  QCOMPARE(out.superpointMatches[1].score, 0.125f);
  QCOMPARE(out.pointMatches.size(), in.pointMatches.size());
  for (std::size_t i = 0; i < in.pointMatches.size(); ++i) {
    QVERIFY(out.pointMatches[i].source == in.pointMatches[i].source);
    QVERIFY(out.pointMatches[i].target == in.pointMatches[i].target);
    QCOMPARE(out.pointMatches[i].score, in.pointMatches[i].score);
    QCOMPARE(out.pointMatches[i].superpointMatch, in.pointMatches[i].superpointMatch);
  }
  QCOMPARE(out.hypotheses.size(), in.hypotheses.size());
  for (std::size_t i = 0; i < in.hypotheses.size(); ++i) {
    QVERIFY(out.hypotheses[i].T_target_source.matrix() ==
            in.hypotheses[i].T_target_source.matrix());
    QCOMPARE(out.hypotheses[i].numInliers, in.hypotheses[i].numInliers);
    QCOMPARE(out.hypotheses[i].fromMatches, in.hypotheses[i].fromMatches);
    QCOMPARE(out.hypotheses[i].engine, in.hypotheses[i].engine);
  }
  QCOMPARE(out.numHypothesesScored, in.numHypothesesScored);
  QCOMPARE(out.winningHypothesis, in.winningHypothesis);
  QVERIFY(out.fitCheck.has_value());
  QCOMPARE(out.fitCheck->fitness, 0.333);
  QCOMPARE(out.fitCheck->distinctPoses, std::size_t{3});
  QCOMPARE(out.fitCheck->runnerUpHypothesis, 2);
  QVERIFY(out.pick.has_value());
  QCOMPARE(out.pick->runnerUpEngine, std::string("fpfh"));
  QCOMPARE(out.pick->runnerUpSupport, std::size_t{4});
  QCOMPARE(out.timings.size(), in.timings.size());
  for (std::size_t i = 0; i < in.timings.size(); ++i) {
    QCOMPARE(out.timings[i].stage, in.timings[i].stage);  // in execution order
    QCOMPARE(out.timings[i].seconds, in.timings[i].seconds);
  }
  QVERIFY(out.sizes == in.sizes);
  // Written again, the text is the same.
  QCOMPARE(pare::io::resultToJson(out, everything()), pare::io::resultToJson(in, everything()));
}

void TestResultJson::listsLeftOutComeBackEmpty() {
  const pare::RegistrationResult out =
      pare::io::resultFromJson(pare::io::resultToJson(fullResult()), "summary");
  QCOMPARE(out.hypotheses.size(), std::size_t{3});
  QVERIFY(out.hypotheses[0].engine.empty());
  QVERIFY(out.pointMatches.empty());
  QVERIFY(out.sourceSuperpoints.empty());
  QVERIFY(out.superpointMatches.empty());
  QCOMPARE(out.numInliers, std::size_t{478});
}

void TestResultJson::damagedTextNamesTheMember() {
  const std::string good = pare::io::resultToJson(fullResult(), everything());
  const auto problem = [](const std::string& text) {
    try {
      (void)pare::io::resultFromJson(text, "ws.json");
    } catch (const pare::InvalidInput& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  QVERIFY(problem(good.substr(0, good.size() / 2)).find("ws.json: not JSON") == 0);
  QVERIFY(problem("[1, 2]").find("ws.json") == 0);
  std::string badStatus = good;
  badStatus.replace(badStatus.find("\"not-converged\""), 15, "\"sideways\"");
  QVERIFY2(problem(badStatus).find("'status'") != std::string::npos, problem(badStatus).c_str());
  std::string badMatrix = good;
  const auto at = badMatrix.find("\"T_target_source\": [[");
  badMatrix.replace(at, 21, "\"T_target_source\": [[\"x\", ");
  QVERIFY2(problem(badMatrix).find("'T_target_source'") != std::string::npos,
           problem(badMatrix).c_str());
  std::string badWinner = good;
  badWinner.replace(badWinner.find("\"winning_hypothesis\": 1"), 23, "\"winning_hypothesis\": 7");
  QVERIFY2(problem(badWinner).find("'winning_hypothesis'") != std::string::npos,
           problem(badWinner).c_str());
}

QTEST_GUILESS_MAIN(TestResultJson)

#include "tst_result_json.moc"
