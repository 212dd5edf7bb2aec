// 3DMatch / 3DLoMatch benchmark files: the real redkitchen gt files, both 8-scene benchmarks,
// malformed records, and turning scenes into pairs with fragments found on disk.

#include <pare/error.hpp>
#include <pare/eval/pair_list.hpp>
#include <pare/eval/threedmatch.hpp>
#include <pare/io/pairs_file.hpp>

#include <QTemporaryDir>

#include <cmath>
#include <fstream>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pare::eval::BenchmarkScene;

namespace QTest {
template <>
inline char* toString(const std::filesystem::path& p) {
  return qstrdup(p.string().c_str());
}
template <>
inline char* toString(const std::string& s) {
  return qstrdup(s.c_str());
}
}  // namespace QTest

namespace {

const char* const kMeta = "3dmatch-benchmark-meta";
const char* const kRedkitchen = "3dmatch-benchmark-meta/3DMatch/7-scenes-redkitchen";

// The 3DMatch gt.log rotations are not exactly orthonormal (redkitchen: max |RᵀR − I| = 5e-4); the
// reader projects them onto SO(3) (transformFromRowMajor), moving entries by up to 2e-4. Rotation
// entries are compared within 1e-3 (plus an orthonormality check), translations exactly.
bool near(double a, double b, double tol = 1e-3) { return std::abs(a - b) <= tol; }

bool orthonormal(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix3d rot = transform.linear();
  return (rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12 &&
         rot.determinant() > 0.0;
}

fs::path writeText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
  return file;
}

void touch(const fs::path& file) { writeText(file, "fake fragment\n"); }

fs::path tmpPath(const QTemporaryDir& dir) {
  return fs::path(dir.path().toStdString()).lexically_normal();
}

const std::string kIdentityRows = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";

}  // namespace

class TstThreeDMatch : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void readsRedkitchenGtLog();
  void readsRedkitchenGtInfo();
  void readsRedkitchenGtOverlap();
  void readsBothBenchmarks_data();
  void readsBothBenchmarks();
  void readsASceneFolderAsRoot();
  void rejectsMalformedRecords_data();
  void rejectsMalformedRecords();
  void rejectsFoldersWithoutGtLog();
  void findsFragments();
  void buildsBenchmarkPairs();
  void benchmarkPairsRoundTripThroughPairsFile();
  void readPairListTakesEveryForm();
  void redkitchenPairsMatchTheSharedPairsFile();
};

void TstThreeDMatch::readsRedkitchenGtLog() {
  PARE_REQUIRE_SHARED(kRedkitchen);
  // Independent parse (python3): 2530 lines = 506 records of 5 lines.
  const auto log = pare::eval::readGtLog(pare::test::sharedDir() / kRedkitchen / "gt.log");
  QCOMPARE(log.size(), std::size_t(506));
  QCOMPARE(log[0].id0, 0);
  QCOMPARE(log[0].id1, 1);
  QCOMPARE(log[0].numFragments, 60);
  const Eigen::Matrix4d& first = log[0].T_target_source.matrix();
  QVERIFY(near(first(0, 0), 9.96926560e-01));
  QCOMPARE(first(0, 3), -1.15576939e-01);
  QVERIFY(near(first(1, 0), -6.61289946e-02));
  QCOMPARE(first(2, 3), 1.14874890e-01);
  QCOMPARE(first(3, 3), 1.0);
  for (const auto& e : log) QVERIFY(orthonormal(e.T_target_source));
  // Record 100: "5 16 60", second matrix row 2.23830760e-01 9.24398860e-01 3.08594716e-01
  // -2.44720609e-01.
  QCOMPARE(log[100].id0, 5);
  QCOMPARE(log[100].id1, 16);
  const Eigen::Matrix4d& mid = log[100].T_target_source.matrix();
  QVERIFY(near(mid(1, 0), 2.23830760e-01));
  QVERIFY(near(mid(1, 1), 9.24398860e-01));
  QVERIFY(near(mid(1, 2), 3.08594716e-01));
  QCOMPARE(mid(1, 3), -2.44720609e-01);
  QCOMPARE(log.back().id0, 58);
  QCOMPARE(log.back().id1, 59);
  QCOMPARE(log.back().T_target_source.matrix()(2, 3), 1.04580463e-01);
}

void TstThreeDMatch::readsRedkitchenGtInfo() {
  PARE_REQUIRE_SHARED(kRedkitchen);
  const auto info = pare::eval::readGtInfo(pare::test::sharedDir() / kRedkitchen / "gt.info");
  QCOMPARE(info.size(), std::size_t(506));  // 3542 lines = 506 records of 7 lines
  const auto& a = info.at({0, 1});
  QCOMPARE(a(0, 0), 5000.0);
  QCOMPARE(a(1, 1), 5000.0);
  QCOMPARE(a(0, 4), 1.08436729e+04);
  QCOMPARE(a(4, 0), 1.08436729e+04);
  QCOMPARE(a(3, 3), 2.66481113e+04);
  QCOMPARE(a(3, 4), -3.41289291e+01);
  QVERIFY((a - a.transpose()).cwiseAbs().maxCoeff() == 0.0);
  const auto& b = info.at({5, 16});  // row 3: 0 -9.65467578e+03 2.39759811e+02 2.13830801e+04 ...
  QCOMPARE(b(3, 1), -9.65467578e+03);
  QCOMPARE(b(3, 2), 2.39759811e+02);
  QCOMPARE(b(3, 3), 2.13830801e+04);
  QCOMPARE(b(3, 5), -4.70149902e+03);
  QCOMPARE(info.at({58, 59})(5, 5), 5.26718896e+03);
}

void TstThreeDMatch::readsRedkitchenGtOverlap() {
  PARE_REQUIRE_SHARED(kRedkitchen);
  // "i,j,overlap" for every pair of the scene, not only the benchmark's: 1770 lines.
  const auto ov =
      pare::eval::readGtOverlap(pare::test::sharedDir() / kRedkitchen / "gt_overlap.log");
  QCOMPARE(ov.size(), std::size_t(1770));
  QCOMPARE(ov.at({0, 1}), 0.8017);
  QCOMPARE(ov.at({0, 2}), 0.4621);
  QCOMPARE(ov.at({57, 59}), 0.4611);
  QCOMPARE(ov.at({58, 59}), 0.7272);
}

void TstThreeDMatch::readsBothBenchmarks_data() {
  QTest::addColumn<QString>("benchmark");
  QTest::addColumn<int>("pairs");
  QTest::addColumn<int>("recallPairs");  // id1 > id0 + 1 (spec §8.1)
  QTest::addColumn<int>("redkitchenPairs");
  QTest::newRow("3DMatch") << "3DMatch" << 1623 << 1279 << 506;
  QTest::newRow("3DLoMatch") << "3DLoMatch" << 1781 << 1726 << 525;
}

void TstThreeDMatch::readsBothBenchmarks() {
  QFETCH(QString, benchmark);
  QFETCH(int, pairs);
  QFETCH(int, recallPairs);
  QFETCH(int, redkitchenPairs);
  PARE_REQUIRE_SHARED(kMeta);
  const auto scenes =
      pare::eval::readBenchmark(pare::test::sharedDir() / kMeta / benchmark.toStdString());
  QCOMPARE(scenes.size(), std::size_t(8));
  QCOMPARE(scenes.front().name, std::string("7-scenes-redkitchen"));
  QCOMPARE(scenes.back().name, std::string("sun3d-mit_lab_hj-lab_hj_tea_nov_2_2012_scan1_erika"));
  QCOMPARE(static_cast<int>(scenes.front().gtLog.size()), redkitchenPairs);
  int total = 0;
  int recall = 0;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const BenchmarkScene& s = scenes[i];
    if (i > 0) QVERIFY(scenes[i - 1].name < s.name);
    QCOMPARE(s.gtInfo.size(), s.gtLog.size());
    QVERIFY(!s.gtOverlap.empty());
    for (const auto& e : s.gtLog) {
      QVERIFY(s.gtInfo.count({e.id0, e.id1}) == 1);
      QVERIFY(s.gtOverlap.count({e.id0, e.id1}) == 1);
      if (e.id1 > e.id0 + 1) ++recall;
    }
    total += static_cast<int>(s.gtLog.size());
  }
  QCOMPARE(total, pairs);
  QCOMPARE(recall, recallPairs);
}

void TstThreeDMatch::readsASceneFolderAsRoot() {
  const fs::path scene = pare::test::testDataDir() / "eval/mini/3DMatch/scene-a";
  const auto scenes = pare::eval::readBenchmark(scene);
  QCOMPARE(scenes.size(), std::size_t(1));
  QCOMPARE(scenes[0].name, std::string("scene-a"));
  QCOMPARE(scenes[0].gtLog.size(), std::size_t(3));
  QCOMPARE(scenes[0].gtInfo.size(), std::size_t(2));
  QCOMPARE(scenes[0].gtOverlap.size(), std::size_t(2));
  // A trailing slash does not change the name.
  QCOMPARE(pare::eval::readBenchmarkScene(scene.string() + "/").name, std::string("scene-a"));

  const auto both = pare::eval::readBenchmark(pare::test::testDataDir() / "eval/mini/3DMatch");
  QCOMPARE(both.size(), std::size_t(2));
  QCOMPARE(both[1].name, std::string("scene-b"));
  QVERIFY(both[1].gtInfo.empty());  // optional files absent
  QVERIFY(both[1].gtOverlap.empty());
  const auto& rot = both[0].gtLog[0].T_target_source;  // 90 deg about z, t = (0.5, 0, 0.25)
  QCOMPARE(rot.matrix()(0, 1), -1.0);
  QCOMPARE(rot.matrix()(1, 0), 1.0);
  QCOMPARE(rot.translation().x(), 0.5);
  QCOMPARE(rot.translation().z(), 0.25);
  const auto& info = both[0].gtInfo.at({0, 1});
  QCOMPARE(info(0, 4), 20.0);
  QCOMPARE(info(5, 0), -30.0);
  QCOMPARE(info(5, 5), 600.0);
}

void TstThreeDMatch::rejectsMalformedRecords_data() {
  QTest::addColumn<QString>("fileName");
  QTest::addColumn<QString>("content");
  QTest::addColumn<QString>("expected");  // start of IoError::problem()
  const QString id = QString::fromStdString(kIdentityRows);
  QTest::newRow("log header 2 fields")
      << "gt.log" << ("0 1\n" + id) << "line 1: expected a record header 'id0 id1 numFragments'";
  QTest::newRow("log short row") << "gt.log"
                                 << "0 1 3\n1 0 0 0\n0 1 0\n0 0 1 0\n0 0 0 1\n"
                                 << "line 3: expected matrix row of pair (0, 1) (4 values), "
                                    "found 3 values";
  QTest::newRow("log bad number") << "gt.log"
                                  << "0 1 3\n1 0 0 0\n0 1 x 0\n0 0 1 0\n0 0 0 1\n"
                                  << "line 3: bad number 'x'";
  QTest::newRow("log truncated") << "gt.log" << ("0 1 3\n" + id + "0 2 3\n1 0 0 0\n0 1 0 0\n")
                                 << "line 8: unexpected end of file: expected matrix row of pair "
                                    "(0, 2)";
  QTest::newRow("log extra row") << "gt.log" << ("0 1 3\n" + id + "0 0 0 1\n")
                                 << "line 6: expected a record header";
  QTest::newRow("log non-rigid") << "gt.log"
                                 << ("0 1 3\n" + id +
                                     "\n0 2 3\n2 0 0 0\n0 1 0 0\n"
                                     "0 0 1 0\n0 0 0 1\n")
                                 << "line 11: ";
  QTest::newRow("log negative id")
      << "gt.log" << ("-1 1 3\n" + id) << "line 1: bad fragment id '-1'";
  QTest::newRow("log fractional id")
      << "gt.log" << ("0 1.5 3\n" + id) << "line 1: bad fragment id '1.5'";
  QTest::newRow("log empty") << "gt.log"
                             << ""
                             << "file is empty";
  QTest::newRow("info short row") << "gt.info"
                                  << "0 1 3\n1 0 0 0 0 0\n0 1 0 0 0 0\n0 0 1 0 0\n"
                                  << "line 4: expected matrix row of pair (0, 1) (6 values), "
                                     "found 5 values";
  const QString info6 =
      "1 0 0 0 0 0\n0 1 0 0 0 0\n0 0 1 0 0 0\n0 0 0 1 0 0\n0 0 0 0 1 0\n"
      "0 0 0 0 0 1\n";
  QTest::newRow("info duplicate") << "gt.info" << ("0 1 3\n" + info6 + "0 1 3\n" + info6)
                                  << "line 14: duplicate pair (0, 1) (record at line 8)";
  QTest::newRow("info nan") << "gt.info" << ("0 1 3\n" + info6.left(info6.size() - 2) + "nan\n")
                            << "line 7: non-finite value";
  QTest::newRow("overlap 2 fields") << "gt_overlap.log"
                                    << "0,1,0.5\n0,2\n"
                                    << "line 2: expected 'id0 id1 overlap', found 2 values";
  QTest::newRow("overlap bad number") << "gt_overlap.log"
                                      << "0,1,abc\n"
                                      << "line 1: bad number 'abc'";
  QTest::newRow("overlap > 1") << "gt_overlap.log"
                               << "0,1,1.5\n"
                               << "line 1: overlap '1.5' is outside [0, 1]";
  QTest::newRow("overlap duplicate") << "gt_overlap.log"
                                     << "0,1,0.5\n0 1 0.6\n"
                                     << "line 2: duplicate pair (0, 1)";
}

void TstThreeDMatch::rejectsMalformedRecords() {
  QFETCH(QString, fileName);
  QFETCH(QString, content);
  QFETCH(QString, expected);
  QTemporaryDir tmp;
  QVERIFY(tmp.isValid());
  const fs::path file = writeText(tmpPath(tmp) / fileName.toStdString(), content.toStdString());
  try {
    if (fileName == "gt.log") (void)pare::eval::readGtLog(file);
    if (fileName == "gt.info") (void)pare::eval::readGtInfo(file);
    if (fileName == "gt_overlap.log") (void)pare::eval::readGtOverlap(file);
    QFAIL("no exception");
  } catch (const pare::IoError& e) {
    QCOMPARE(e.file(), file);
    QVERIFY2(e.problem().rfind(expected.toStdString(), 0) == 0, e.what());
  }
  // The same file inside a scene folder fails the scene the same way.
  if (fileName == "gt.log") {
    QVERIFY_THROWS_EXCEPTION(pare::IoError, (void)pare::eval::readBenchmarkScene(tmpPath(tmp)));
  }
}

void TstThreeDMatch::rejectsFoldersWithoutGtLog() {
  QTemporaryDir tmp;
  const fs::path root = tmpPath(tmp);
  fs::create_directories(root / "scene" / "sub");
  writeText(root / "scene" / "gt.info", "");
  try {
    (void)pare::eval::readBenchmark(root);
    QFAIL("no exception");
  } catch (const pare::IoError& e) {
    QCOMPARE(e.file(), root);
    QVERIFY2(e.problem().find("no gt.log") != std::string::npos, e.what());
  }
  QVERIFY_THROWS_EXCEPTION(pare::IoError, (void)pare::eval::readBenchmark(root / "absent"));
  try {
    (void)pare::eval::readBenchmarkScene(root / "scene");
    QFAIL("no exception");
  } catch (const pare::IoError& e) {
    QCOMPARE(e.file(), root / "scene" / "gt.log");
    QVERIFY2(e.problem().find("not found") != std::string::npos, e.what());
  }
}

void TstThreeDMatch::findsFragments() {
  QTemporaryDir tmp;
  const fs::path root = tmpPath(tmp);
  BenchmarkScene scene;
  scene.name = "kitchen";
  scene.folder = root / "bench" / "kitchen";
  const fs::path fragments = root / "fragments";
  touch(scene.folder / "cloud_bin_0.ply");
  touch(fragments / "kitchen" / "cloud_bin_0.ply");  // shadowed by the scene folder's
  touch(fragments / "kitchen" / "cloud_bin_1.pcd");
  touch(fragments / "kitchen" / "cloud_bin_1.ply");  // .ply before .pcd
  touch(fragments / "kitchen" / "cloud_bin_2.npy");
  touch(fragments / "kitchen" / "cloud_bin_3.bin");
  touch(fragments / "kitchen" / "cloud_bin_4.xyz");
  touch(fragments / "kitchen" / "cloud_bin_5.txt");                   // not a fragment extension
  touch(fragments / "other" / "cloud_bin_6.ply");                     // another scene's
  fs::create_directories(fragments / "kitchen" / "cloud_bin_7.ply");  // a folder, not a file

  QCOMPARE(pare::eval::findFragment(scene, 0, fragments), scene.folder / "cloud_bin_0.ply");
  QCOMPARE(pare::eval::findFragment(scene, 0), scene.folder / "cloud_bin_0.ply");
  QCOMPARE(pare::eval::findFragment(scene, 1, fragments),
           fragments / "kitchen" / "cloud_bin_1.ply");
  QCOMPARE(pare::eval::findFragment(scene, 1), fs::path());  // no fragments root
  QCOMPARE(pare::eval::findFragment(scene, 2, fragments),
           fragments / "kitchen" / "cloud_bin_2.npy");
  QCOMPARE(pare::eval::findFragment(scene, 3, fragments),
           fragments / "kitchen" / "cloud_bin_3.bin");
  QCOMPARE(pare::eval::findFragment(scene, 4, fragments),
           fragments / "kitchen" / "cloud_bin_4.xyz");
  QCOMPARE(pare::eval::findFragment(scene, 5, fragments), fs::path());
  QCOMPARE(pare::eval::findFragment(scene, 6, fragments), fs::path());
  QCOMPARE(pare::eval::findFragment(scene, 7, fragments), fs::path());
  QCOMPARE(pare::eval::findFragment(scene, 10, fragments), fs::path());  // not cloud_bin_1*
}

void TstThreeDMatch::buildsBenchmarkPairs() {
  const auto scenes = pare::eval::readBenchmark(pare::test::testDataDir() / "eval/mini/3DMatch");
  QTemporaryDir tmp;
  const fs::path fragments = tmpPath(tmp);
  touch(fragments / "scene-a" / "cloud_bin_0.ply");
  touch(fragments / "scene-a" / "cloud_bin_1.ply");
  touch(fragments / "scene-a" / "cloud_bin_2.pcd");
  touch(fragments / "scene-b" / "cloud_bin_0.ply");  // cloud_bin_3 missing: (0, 3) skipped

  int missing = -7;
  const auto pairs = pare::eval::benchmarkPairs(scenes, fragments, &missing);
  QCOMPARE(missing, 1);
  QCOMPARE(pairs.size(), std::size_t(3));
  const pare::io::PairEntry& p = pairs[1];                        // gt.log record "0 2 3"
  QCOMPARE(p.source, fragments / "scene-a" / "cloud_bin_2.pcd");  // id1 = source
  QCOMPARE(p.target, fragments / "scene-a" / "cloud_bin_0.ply");  // id0 = target
  QCOMPARE(p.sourceId, 2);
  QCOMPARE(p.targetId, 0);
  QCOMPARE(p.scene, std::string("scene-a"));
  QCOMPARE(p.labels, std::vector<std::string>{"3DMatch"});  // the folder above the scene
  QCOMPARE(p.overlap, 0.35);
  QVERIFY(p.hasGroundTruth);
  QVERIFY(p.T_target_source.matrix().isApprox(scenes[0].gtLog[1].T_target_source.matrix(), 0.0));
  QCOMPARE(p.T_target_source.translation(), Eigen::Vector3d(1, 2, 3));
  QCOMPARE(pairs[0].overlap, 0.8);
  QCOMPARE(pairs[2].overlap, -1.0);  // (1, 2) has no gt_overlap line
  QCOMPARE(pairs[2].sourceId, 2);
  QCOMPARE(pairs[2].targetId, 1);

  // Fragments in the scene folder itself, no fragments root; label falls back to the scene.
  const fs::path sceneDir = fragments / "plain" / "my-scene";
  fs::create_directories(sceneDir);
  fs::copy_file(scenes[1].folder / "gt.log", sceneDir / "gt.log");
  touch(sceneDir / "cloud_bin_0.ply");
  touch(sceneDir / "cloud_bin_3.xyz");
  const auto own = pare::eval::benchmarkPairs(pare::eval::readBenchmark(sceneDir), {});
  QCOMPARE(own.size(), std::size_t(1));
  QCOMPARE(own[0].source, sceneDir / "cloud_bin_3.xyz");
  QCOMPARE(own[0].labels, std::vector<std::string>{"my-scene"});
  QCOMPARE(own[0].overlap, -1.0);
}

void TstThreeDMatch::benchmarkPairsRoundTripThroughPairsFile() {
  const auto scenes = pare::eval::readBenchmark(pare::test::testDataDir() / "eval/mini/3DMatch");
  QTemporaryDir tmp;
  const fs::path dir = tmpPath(tmp);
  for (const char* f : {"cloud_bin_0.ply", "cloud_bin_1.ply", "cloud_bin_2.pcd"}) {
    touch(dir / "scene-a" / f);
  }
  const auto pairs = pare::eval::benchmarkPairs(scenes, dir);
  QCOMPARE(pairs.size(), std::size_t(3));
  pare::io::writePairsFile(dir / "pairs.txt", pairs);
  const auto back = pare::io::readPairsFile(dir / "pairs.txt");
  QCOMPARE(back.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    QCOMPARE(back[i].source, pairs[i].source);
    QCOMPARE(back[i].target, pairs[i].target);
    QCOMPARE(back[i].scene, pairs[i].scene);
    QCOMPARE(back[i].sourceId, pairs[i].sourceId);
    QCOMPARE(back[i].targetId, pairs[i].targetId);
    QCOMPARE(back[i].overlap, pairs[i].overlap);
    QCOMPARE(back[i].labels, pairs[i].labels);
    QVERIFY(back[i].T_target_source.isApprox(pairs[i].T_target_source, 1e-15));
  }
}

void TstThreeDMatch::readPairListTakesEveryForm() {
  // One reader for eval, bench and the workbench: a benchmark folder (fragments under a root), its
  // gt.log, a pairs file; and clear errors for an empty file or a benchmark without fragments.
  const fs::path mini = pare::test::testDataDir() / "eval/mini/3DMatch";
  QTemporaryDir tmp;
  const fs::path dir = tmpPath(tmp);
  for (const char* f : {"cloud_bin_0.ply", "cloud_bin_1.ply", "cloud_bin_2.pcd"})
    touch(dir / "scene-a" / f);
  const pare::eval::PairList folder = pare::eval::readPairList(mini, dir);
  QCOMPARE(folder.pairs.size(), std::size_t(3));
  QCOMPARE(folder.missing, 1);  // scene-b's pair: no fragments
  QCOMPARE(folder.scenes.size(), std::size_t(2));
  pare::io::writePairsFile(dir / "pairs.txt", folder.pairs);
  const pare::eval::PairList file = pare::eval::readPairList(dir / "pairs.txt");
  QCOMPARE(file.pairs.size(), std::size_t(3));
  QVERIFY(file.scenes.empty());
  QCOMPARE(file.pairs[2].source, folder.pairs[2].source);
  // A scene's gt.log names its folder; fragments beside it.
  for (const char* f : {"gt.log", "cloud_bin_0.ply", "cloud_bin_3.ply"}) {
    fs::create_directories(dir / "b");
    fs::copy_file(
        std::string(f) == "gt.log" ? mini / "scene-b" / f : dir / "scene-a" / "cloud_bin_0.ply",
        dir / "b" / f);
  }
  QCOMPARE(pare::eval::readPairList(dir / "b" / "gt.log").pairs.size(), std::size_t(1));
  writeText(dir / "empty.txt", "# only a comment\n\n");
  try {
    (void)pare::eval::readPairList(dir / "empty.txt");
    QFAIL("an empty pairs file was accepted");
  } catch (const pare::IoError& e) {
    QVERIFY2(std::string(e.what()).find("empty.txt") != std::string::npos &&
                 std::string(e.what()).find("no pairs") != std::string::npos,
             e.what());
  }
  try {
    (void)pare::eval::readPairList(mini);  // no fragments beside gt.log
    QFAIL("a benchmark without fragments was accepted");
  } catch (const pare::IoError& e) {
    QVERIFY2(std::string(e.what()).find("missing") != std::string::npos, e.what());
  }
}

void TstThreeDMatch::redkitchenPairsMatchTheSharedPairsFile() {
  // The 4 redkitchen fragments of ../shared (0, 1, 4, 7) as a fragments root: the 3DMatch gt.log
  // has 4 of their 6 pairs (1->0, 4->0, 4->1, 7->4), the other 502 records are missing.
  PARE_REQUIRE_SHARED(kRedkitchen);
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const fs::path raw = pare::test::sharedDir() / "3dmatch-redkitchen-raw";
  QTemporaryDir tmp;
  const fs::path root = tmpPath(tmp);
  fs::create_directories(root / "7-scenes-redkitchen");
  for (const char* f :
       {"cloud_bin_0.ply", "cloud_bin_1.ply", "cloud_bin_4.ply", "cloud_bin_7.pcd"}) {
    fs::create_symlink(raw / f, root / "7-scenes-redkitchen" / f);
  }
  const BenchmarkScene scene =
      pare::eval::readBenchmarkScene(pare::test::sharedDir() / kRedkitchen);
  int missing = 0;
  const auto pairs = pare::eval::benchmarkPairs({scene}, root, &missing);
  QCOMPARE(pairs.size(), std::size_t(4));
  QCOMPARE(missing, 502);
  QCOMPARE(pairs[0].overlap, 0.8017);  // gt_overlap.log, not the pairs file's measured 0.786

  const auto shared = pare::io::readPairsFile(raw / "pairs.txt");
  int matched = 0;
  for (const auto& p : pairs) {
    QCOMPARE(p.labels, std::vector<std::string>{"3DMatch"});
    for (const auto& s : shared) {
      if (s.sourceId != p.sourceId || s.targetId != p.targetId) continue;
      ++matched;
      QCOMPARE(s.labels, std::vector<std::string>{"3DMatch"});
      QCOMPARE(p.source.filename(), s.source.filename());
      // pairs.txt was generated from gt.log with 9 significant digits.
      const double diff =
          (p.T_target_source.matrix() - s.T_target_source.matrix()).cwiseAbs().maxCoeff();
      QVERIFY2(diff < 1e-8, qPrintable(QString("pair %1: %2").arg(p.sourceId).arg(diff)));
    }
  }
  QCOMPARE(matched, 4);
}

QTEST_APPLESS_MAIN(TstThreeDMatch)
#include "tst_threedmatch.moc"
