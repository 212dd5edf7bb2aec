// Pairs files: the two shared examples, every label form, malformed lines, write/read round trip.

#include <pare/error.hpp>
#include <pare/io/pairs_file.hpp>

#include <QTemporaryDir>

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pare::io::PairEntry;

// Readable QCOMPARE failures for the std types compared here.
namespace QTest {
template <>
inline char* toString(const std::filesystem::path& p) {
  return qstrdup(p.string().c_str());
}
template <>
inline char* toString(const std::string& s) {
  return qstrdup(s.c_str());
}
template <>
inline char* toString(const std::vector<std::string>& v) {
  std::string text = "{";
  for (const auto& s : v) text += (text.size() > 1 ? ", \"" : "\"") + s + "\"";
  return qstrdup((text + "}").c_str());
}
}  // namespace QTest

namespace {

// The 3DMatch ground truth is not exactly rigid (redkitchen gt.log: max |RᵀR − I| = 5e-4), and the
// reader projects rotations onto SO(3) (transformFromRowMajor), which moves rotation entries by up
// to 2e-4 there. Rotation entries are therefore compared within 1e-3 (plus an orthonormality
// check); translations are kept exactly.
constexpr double kRotationTol = 1e-3;

bool near(double a, double b, double tol = kRotationTol) { return std::abs(a - b) <= tol; }

fs::path writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  return file;
}

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Eigen::Isometry3d samplePose(double angleDeg, const Eigen::Vector3d& axis,
                             const Eigen::Vector3d& t) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() =
      Eigen::AngleAxisd(angleDeg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  result.translation() = t;
  return result;
}

void compareEntries(const PairEntry& a, const PairEntry& b) {
  QCOMPARE(a.source, b.source);
  QCOMPARE(a.target, b.target);
  QCOMPARE(a.labels, b.labels);
  QCOMPARE(a.hasGroundTruth, b.hasGroundTruth);
  QCOMPARE(a.scene, b.scene);
  QCOMPARE(a.sourceId, b.sourceId);
  QCOMPARE(a.targetId, b.targetId);
  QCOMPARE(a.overlap, b.overlap);  // shortest exact form: bit-identical
  if (a.hasGroundTruth) {
    // %.17g round-trips every double exactly.
    const double diff =
        (a.T_target_source.matrix() - b.T_target_source.matrix()).cwiseAbs().maxCoeff();
    QVERIFY2(diff <= 1e-15, qPrintable(QString("matrix changed by %1").arg(diff)));
  }
}

}  // namespace

class TstPairsFile : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void readsRedkitchenPairs();
  void readsBunnyPair();
  void readsEveryLabelForm();
  void rejectsMalformedLines_data();
  void rejectsMalformedLines();
  void missingFileIsIoError();
  void roundTripsThroughWrite();
  void roundTripsTheRedkitchenFile();
  void namesEveryPairApart();
};

void TstPairsFile::readsRedkitchenPairs() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const fs::path file = pare::test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt";
  const auto pairs = pare::io::readPairsFile(file);
  QCOMPARE(pairs.size(), std::size_t(6));

  const fs::path folder = file.parent_path().lexically_normal();
  const PairEntry& first = pairs[0];
  QCOMPARE(first.source, folder / "cloud_bin_1.ply");
  QCOMPARE(first.target, folder / "cloud_bin_0.ply");
  QCOMPARE(first.labels, std::vector<std::string>{"3DMatch"});
  QCOMPARE(first.overlap, 0.786);
  QCOMPARE(first.sourceId, 1);
  QCOMPARE(first.targetId, 0);
  QCOMPARE(first.scene, std::string());
  QCOMPARE(first.line, 2);  // line 1 is the comment header
  QVERIFY(first.hasGroundTruth);
  QCOMPARE(first.name(), std::string("cloud_bin_1->cloud_bin_0"));
  const Eigen::Matrix4d& m = first.T_target_source.matrix();
  QVERIFY(near(m(0, 0), 0.99692656));
  QVERIFY(near(m(0, 1), 0.0668735757));
  QCOMPARE(m(0, 3), -0.115576939);
  QVERIFY(near(m(1, 0), -0.0661289946));
  QCOMPARE(m(2, 3), 0.11487489);
  QCOMPARE(m(3, 0), 0.0);
  QCOMPARE(m(3, 3), 1.0);
  const Eigen::Matrix3d rot = first.T_target_source.linear();
  QVERIFY((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12);

  // 7 -> 0 is the 3DLoMatch pair, stored as .pcd.
  const PairEntry& lo = pairs[2];
  QCOMPARE(lo.source, folder / "cloud_bin_7.pcd");
  QCOMPARE(lo.labels, std::vector<std::string>{"3DLoMatch"});
  QCOMPARE(lo.overlap, 0.279);
  QCOMPARE(lo.sourceId, 7);
  QCOMPARE(lo.targetId, 0);
  QCOMPARE(lo.T_target_source.matrix()(0, 3), 0.833799395);

  const PairEntry& last = pairs[5];
  QCOMPARE(last.sourceId, 7);
  QCOMPARE(last.targetId, 4);
  QCOMPARE(last.overlap, 0.408);
  QCOMPARE(last.line, 7);
  QCOMPARE(last.T_target_source.matrix()(2, 3), -0.296079597);
}

void TstPairsFile::readsBunnyPair() {
  PARE_REQUIRE_SHARED("pcl-bunny/pair.txt");
  const fs::path file = pare::test::sharedDir() / "pcl-bunny/pair.txt";
  const auto pairs = pare::io::readPairsFile(file);
  QCOMPARE(pairs.size(), std::size_t(1));  // lines 1 and 3 are comments
  const PairEntry& p = pairs[0];
  QCOMPARE(p.line, 2);
  QCOMPARE(p.source.filename(), fs::path("bun4.pcd"));
  QCOMPARE(p.target.filename(), fs::path("bun0.pcd"));
  QVERIFY(p.labels.empty());
  QCOMPARE(p.overlap, -1.0);
  QCOMPARE(p.sourceId, -1);
  QCOMPARE(p.targetId, -1);
  QVERIFY(p.hasGroundTruth);
  const Eigen::Matrix4d& m = p.T_target_source.matrix();
  QVERIFY(near(m(0, 0), 0.826350704));
  QVERIFY(near(m(0, 2), 0.563055871));
  QCOMPARE(m(0, 3), -0.0520211);
  QVERIFY(near(m(2, 0), -0.563140453));
  QCOMPARE(m(2, 3), -0.0109223);
}

void TstPairsFile::readsEveryLabelForm() {
  const fs::path file = pare::test::testDataDir() / "eval/pairs_labels.txt";
  const fs::path dir = file.parent_path().lexically_normal();
  const auto pairs = pare::io::readPairsFile(file);
  QCOMPARE(pairs.size(), std::size_t(7));

  QCOMPARE(pairs[0].line, 2);  // "a.ply b.ply": no ground truth, no labels
  QVERIFY(!pairs[0].hasGroundTruth);
  QVERIFY(pairs[0].labels.empty());
  QCOMPARE(pairs[0].source, dir / "a.ply");
  QVERIFY(pairs[0].T_target_source.matrix().isIdentity(0.0));

  // "3DLoMatch 0.25 extra": benchmark, overlap, one free label.
  QCOMPARE(pairs[1].labels, (std::vector<std::string>{"3DLoMatch", "extra"}));
  QCOMPARE(pairs[1].overlap, 0.25);
  QVERIFY(pairs[1].hasGroundTruth);

  // Quoted path with a space; scene= and overlap= labels.
  QCOMPARE(pairs[2].source, dir / "my scans" / "a b.ply");
  QCOMPARE(pairs[2].scene, std::string("kitchen"));
  QCOMPARE(pairs[2].overlap, 0.4);
  QVERIFY(pairs[2].labels.empty());
  QCOMPARE(pairs[2].T_target_source.matrix()(0, 1), -1.0);
  QCOMPARE(pairs[2].T_target_source.matrix()(0, 3), 0.5);
  QCOMPARE(pairs[2].T_target_source.matrix()(2, 3), 0.25);

  // Line 5 is blank. A numeric first label is not a benchmark: 0.5 stays a label.
  QCOMPARE(pairs[3].line, 6);
  QCOMPARE(pairs[3].labels, (std::vector<std::string>{"7", "0.5"}));
  QCOMPARE(pairs[3].overlap, -1.0);
  QCOMPARE(pairs[3].sourceId, 12);
  QCOMPARE(pairs[3].targetId, 3);

  // 1.5 is no overlap.
  QCOMPARE(pairs[4].labels, (std::vector<std::string>{"mylabel", "1.5"}));
  QCOMPARE(pairs[4].overlap, -1.0);

  // Absolute path kept; a trailing comment; no matrix.
  QCOMPARE(pairs[5].source, fs::path("/abs/p.ply"));
  QVERIFY(!pairs[5].hasGroundTruth);
  QVERIFY(pairs[5].labels.empty());

  // Labels without a matrix: a pair without ground truth.
  QVERIFY(!pairs[6].hasGroundTruth);
  QCOMPARE(pairs[6].labels, std::vector<std::string>{"KITTI"});
}

void TstPairsFile::rejectsMalformedLines_data() {
  QTest::addColumn<QString>("content");
  QTest::addColumn<QString>("expected");  // start of IoError::problem()
  const QString id = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1";
  QTest::newRow("12 numbers") << "a b 1 0 0 0 0 1 0 0 0 0 1 0\n"
                              << "line 1: expected 16 matrix values, found 12";
  QTest::newRow("after a comment") << "# header\n\na b 3DMatch 0.5 1 0 0\n"
                                   << "line 3: expected 16 matrix values, found 4";
  QTest::newRow("bad last number") << "a b 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 x\n"
                                   << "line 1: bad number 'x' (matrix value 16 of 16)";
  QTest::newRow("bad inner number") << "a b 1 0 0 0 0 1 0 0 0 0 1 0 0 0 abc 1\n"
                                    << "line 1: bad number 'abc' (matrix value 15 of 16)";
  QTest::newRow("comma decimal") << "a b 1 0 0 0 0 1 0 0 0 0 1 0,5 0 0 0 1\n"
                                 << "line 1: bad number '0,5' (matrix value 12 of 16)";
  QTest::newRow("scaled") << "c d 2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1\n"
                          << "line 1: ";
  QTest::newRow("shear") << ("a b " + id + "\nc d 1 0.5 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n")
                         << "line 2: ";
  QTest::newRow("last row") << "a b 1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1\n"
                            << "line 1: ";
  QTest::newRow("one field") << "lonely.ply\n"
                             << "line 1: expected 'SRC TGT [LABEL ...] T00 ... T33', found 1 field";
  QTest::newRow("open quote") << "\"a b.ply c.ply\n"
                              << "line 1: unterminated quoted field";
  QTest::newRow("bad overlap=") << ("a b overlap=high " + id + "\n")
                                << "line 1: bad number in label 'overlap=high'";
}

void TstPairsFile::rejectsMalformedLines() {
  QFETCH(QString, content);
  QFETCH(QString, expected);
  QTemporaryDir tmp;
  QVERIFY(tmp.isValid());
  const fs::path file =
      writeText(fs::path(tmp.path().toStdString()) / "pairs.txt", content.toStdString());
  try {
    (void)pare::io::readPairsFile(file);
    QFAIL("no exception");
  } catch (const pare::IoError& e) {
    QCOMPARE(e.file(), file);
    QVERIFY2(e.problem().rfind(expected.toStdString(), 0) == 0, e.what());
    QVERIFY(std::string(e.what()).find(file.string()) == 0);
  }
}

void TstPairsFile::missingFileIsIoError() {
  QTemporaryDir tmp;
  const fs::path file = fs::path(tmp.path().toStdString()) / "absent.txt";
  try {
    (void)pare::io::readPairsFile(file);
    QFAIL("no exception");
  } catch (const pare::IoError& e) {
    QCOMPARE(e.file(), file);
    QVERIFY2(e.problem().find("not found") != std::string::npos, e.what());
  }
}

void TstPairsFile::roundTripsThroughWrite() {
  QTemporaryDir tmp;
  QVERIFY(tmp.isValid());
  const fs::path dir = fs::path(tmp.path().toStdString()).lexically_normal();
  std::vector<PairEntry> pairs(6);
  pairs[0].source = dir / "cloud_bin_1.ply";
  pairs[0].target = dir / "cloud_bin_0.ply";
  pairs[0].labels = {"3DMatch"};
  pairs[0].overlap = 0.786;
  pairs[0].scene = "7-scenes-redkitchen";
  pairs[0].T_target_source = samplePose(37.3, {1, 2, 3}, {0.1, -2.0 / 3.0, 1e-7});
  pairs[1].source = dir / "sub dir" / "a#1.pcd";  // needs quotes
  pairs[1].target = dir / "sub" / "b.ply";
  pairs[1].labels = {"label with space", "x"};
  pairs[1].T_target_source = samplePose(179.9, {0, 0, 1}, {1e6, 3.0, -4.0});
  pairs[2].source = dir / "s.xyz";  // no ground truth, but labels
  pairs[2].target = dir / "t.xyz";
  pairs[2].hasGroundTruth = false;
  pairs[2].labels = {"KITTI", "3"};      // a numeric label is written "3" (else: a matrix value)
  pairs[3].source = "/elsewhere/p.ply";  // absolute, far away
  pairs[3].target = dir / "q.ply";
  pairs[3].overlap = 0.5;  // no benchmark label: written overlap=0.5
  pairs[3].T_target_source = samplePose(1e-6, {1, 0, 0}, {0, 0, 0});
  pairs[4].source = dir / "c.ply";
  pairs[4].target = dir / "d.ply";
  pairs[4].labels = {"3DLoMatch"};
  pairs[4].overlap = 2.5;  // out of [0,1]: written overlap=2.5
  pairs[5].source = dir / "e.ply";
  pairs[5].target = dir / "f.ply";
  pairs[5].labels = {"7", "0.5", "scene=fake"};  // text that looks like a number or a key
  pairs[5].overlap = 0.25;
  for (auto& p : pairs) {
    p.sourceId = p.source.stem() == "cloud_bin_1" ? 1 : -1;
    p.targetId = p.target.stem() == "cloud_bin_0" ? 0 : -1;
  }

  const fs::path file = dir / "out.txt";
  pare::io::writePairsFile(file, pairs);
  const std::string text = readText(file);
  QVERIFY2(
      text.find("\ncloud_bin_1.ply cloud_bin_0.ply 3DMatch 0.786 scene=7-scenes-redkitchen ") !=
          std::string::npos,
      text.c_str());
  QVERIFY2(text.find("\"sub dir/a#1.pcd\" sub/b.ply \"label with space\" x ") != std::string::npos,
           text.c_str());
  QVERIFY2(text.find("\ns.xyz t.xyz KITTI \"3\"\n") != std::string::npos, text.c_str());
  QVERIFY2(
      text.find("\ne.ply f.ply \"7\" 0.25 \"0.5\" \"scene=fake\" 1 0 0 0 ") != std::string::npos,
      text.c_str());
  QVERIFY2(text.find("\n/elsewhere/p.ply q.ply overlap=0.5 ") != std::string::npos, text.c_str());
  QVERIFY2(text.find("c.ply d.ply 3DLoMatch overlap=2.5 ") != std::string::npos, text.c_str());

  const auto back = pare::io::readPairsFile(file);
  QCOMPARE(back.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    compareEntries(back[i], pairs[i]);
    if (QTest::currentTestFailed()) return;
  }
}

void TstPairsFile::namesEveryPairApart() {
  // Views v1 and v2 each hold pair_0000_*: their stems alone would name two rows alike.
  std::vector<PairEntry> pairs(5);
  pairs[0].source = "/d/v1/pair_0000_source.ply";
  pairs[0].target = "/d/v1/pair_0000_target.ply";
  pairs[1].source = "/d/v2/pair_0000_source.ply";
  pairs[1].target = "/d/v2/pair_0000_target.ply";
  pairs[2].source = "/d/cloud_bin_1.ply";  // unique: keeps the short name
  pairs[2].target = "/d/cloud_bin_0.ply";
  pairs[3].source = "/d/v2/pair_0000_source.ply";  // the same pair listed again
  pairs[3].target = "/d/v2/pair_0000_target.ply";
  pairs[3].line = 9;
  pairs[4].source = "rel.ply";  // no folder at all, listed twice
  pairs[4].target = "rel.ply";
  pairs.push_back(pairs[4]);
  const std::vector<std::string> names = pare::io::pairNames(pairs);
  const std::vector<std::string> expected{"v1/pair_0000_source->v1/pair_0000_target",
                                          "v2/pair_0000_source->v2/pair_0000_target (#2)",
                                          "cloud_bin_1->cloud_bin_0",
                                          "v2/pair_0000_source->v2/pair_0000_target (line 9)",
                                          "rel->rel (#5)",
                                          "rel->rel (#6)"};
  QCOMPARE(names, expected);
  QVERIFY(pare::io::pairNames({}).empty());
}

void TstPairsFile::roundTripsTheRedkitchenFile() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const auto pairs =
      pare::io::readPairsFile(pare::test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt");
  QTemporaryDir tmp;
  const fs::path file = fs::path(tmp.path().toStdString()) / "copy.txt";
  pare::io::writePairsFile(file, pairs);
  const auto back = pare::io::readPairsFile(file);
  QCOMPARE(back.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    compareEntries(back[i], pairs[i]);
    if (QTest::currentTestFailed()) return;
  }
}

QTEST_APPLESS_MAIN(TstPairsFile)
#include "tst_pairs_file.moc"
