// The results of a set on disk (eval::BatchCache): a stored pair comes back with its metrics and
// result, only for the same files and the same engine setup; a damaged file names itself.

#include <pare/error.hpp>
#include <pare/eval/batch_cache.hpp>

#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>

#include "test_support.hpp"

namespace {

pare::eval::PairSet twoPairs(const std::filesystem::path& dir) {
  pare::eval::PairSet set;
  for (int i = 0; i < 2; ++i) {
    pare::io::PairEntry pair;
    pair.source = dir / ("s" + std::to_string(i) + ".ply");
    pair.target = dir / "t.ply";
    set.pairs.push_back(pair);
    set.names.push_back("s" + std::to_string(i) + "->t");
  }
  return set;
}

pare::eval::PairRun someRun() {
  pare::eval::PairRun run;
  run.metrics.name = "s1->t";
  run.metrics.ran = true;
  run.metrics.status = "ok";
  run.metrics.re = 1.2345678901234;
  run.metrics.te = std::nan("");
  run.metrics.transformOk = true;
  run.metrics.ir = 0.125;
  run.metrics.seconds = 0.75;
  run.metrics.numInliers = 59;
  run.metrics.confidence = "high";
  pare::RegistrationResult r;
  r.engine = "fpfh";
  r.pointMatches.push_back({{1, 2, 3}, {4, 5, 6}, 0.5f, -1});
  run.result = r;
  return run;
}

pare::EngineSettings withSeed(std::int64_t seed) {
  pare::EngineSettings s;
  s.values["fpfh"]["seed"] = seed;
  return s;
}

}  // namespace

class TestBatchCache : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void folderIsBesideTheSet();
  void storedRunComesBack();
  void otherSetupOrFilesAreNotUsed();
  void damagedFileNamesItself();
};

void TestBatchCache::folderIsBesideTheSet() {
  QTemporaryDir dir;
  const std::filesystem::path root = dir.path().toStdString();
  QCOMPARE(pare::eval::BatchCache::folderFor(root / "pairs.txt"), root / "pairs.txt.pare-results");
  QCOMPARE(pare::eval::BatchCache::folderFor(root), root / "pare-results");
}

void TestBatchCache::storedRunComesBack() {
  QTemporaryDir dir;
  const std::filesystem::path root = dir.path().toStdString();
  const auto set = twoPairs(root);
  const pare::eval::BatchCache cache(root / "cache", "fpfh", withSeed(7));
  QVERIFY(!cache.load(set, 1).has_value());
  cache.store(set, 1, someRun());
  QVERIFY(!cache.load(set, 0).has_value());
  const auto back = cache.load(set, 1);
  QVERIFY(back.has_value());
  QCOMPARE(back->metrics.re, 1.2345678901234);
  QVERIFY(std::isnan(back->metrics.te));
  QCOMPARE(*back->metrics.ir, 0.125);
  QVERIFY(!back->metrics.rmse.has_value());
  QCOMPARE(back->metrics.numInliers, 59);
  QCOMPARE(back->metrics.confidence, std::string("high"));
  QVERIFY(back->result.has_value());
  QCOMPARE(back->result->pointMatches.size(), std::size_t{1});
  QCOMPARE(back->result->pointMatches[0].target.z(), 6.0f);
}

void TestBatchCache::otherSetupOrFilesAreNotUsed() {
  QTemporaryDir dir;
  const std::filesystem::path root = dir.path().toStdString();
  auto set = twoPairs(root);
  pare::eval::BatchCache(root / "cache", "fpfh", withSeed(7)).store(set, 1, someRun());
  QVERIFY(!pare::eval::BatchCache(root / "cache", "fpfh", withSeed(8)).load(set, 1));
  QVERIFY(!pare::eval::BatchCache(root / "cache", "icp", withSeed(7)).load(set, 1));
  QVERIFY(pare::eval::BatchCache(root / "cache", "fpfh", withSeed(7)).load(set, 1));
  set.pairs[1].source = root / "other.ply";  // the set now lists other clouds at that place
  QVERIFY(!pare::eval::BatchCache(root / "cache", "fpfh", withSeed(7)).load(set, 1));
}

void TestBatchCache::damagedFileNamesItself() {
  QTemporaryDir dir;
  const std::filesystem::path root = dir.path().toStdString();
  const auto set = twoPairs(root);
  const pare::eval::BatchCache cache(root / "cache", "fpfh", withSeed(7));
  cache.store(set, 0, someRun());
  const std::filesystem::path file = cache.fileOf(set, 0);
  std::ofstream(file, std::ios::trunc) << "{\"format\": \"pare-batch-result\", \"setup\"";
  try {
    (void)cache.load(set, 0);
    QFAIL("a damaged file was read");
  } catch (const pare::IoError& error) {
    QVERIFY2(std::string(error.what()).find(file.string()) != std::string::npos, error.what());
  }
}

QTEST_GUILESS_MAIN(TestBatchCache)

#include "tst_batch_cache.moc"
