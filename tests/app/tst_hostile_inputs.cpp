// Hostile inputs against the pare CLI (issue 29): no crash, no silent wrong answer, every error
// on one line naming the file. Every input is made here.
#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/npy.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/registration/input_check.hpp>

#include "cli_run.hpp"
#include "test_support.hpp"
#ifdef PARE_WITH_TORCH
#include <pare/learned/parenet.hpp>
#endif

#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <signal.h>
#include <unistd.h>

using namespace pare;
using pare::test::field;
using pare::test::Run;
using pare::test::runPare;
using pare::test::writeBytes;
namespace fs = std::filesystem;

namespace {

QString sample(const char* file) {
  return QString::fromStdString((test::resourcesDir() / "sample" / file).string());
}

std::string path(const QTemporaryDir& dir, const char* name) {
  return dir.filePath(name).toStdString();
}

QStringList lines(const QString& text) { return text.trimmed().split('\n', Qt::SkipEmptyParts); }

/// A flat 1.2 m x 1.2 m floor (z = 0, 2 cm grid) or, with @p line, 3 000 points on the x axis.
PointCloud degenerateCloud(bool line) {
  PointCloud c;
  if (line) {
    for (int i = 0; i < 3000; ++i)
      c.points.emplace_back(0.001f * static_cast<float>(i), 0.0f, 0.0f);
    return c;
  }
  c.points = test::floorGrid(60, 0.02f);
  return c;
}

/// @p cloud's points + @p shift, written as an N x 3 float64 .npy (what georeferenced data are).
void writeShiftedNpy(const std::string& file, const PointCloud& cloud,
                     const Eigen::Vector3d& shift) {
  std::vector<double> values;
  values.reserve(3 * cloud.size());
  for (const auto& p : cloud.points) {
    for (int k = 0; k < 3; ++k) values.push_back(static_cast<double>(p[k]) + shift[k]);
  }
  std::ofstream(file, std::ios::binary) << io::encodeNpyFloat64(values.data(), cloud.size(), 3);
}

Eigen::Isometry3d translation(const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = t;
  return T;
}

}  // namespace

class TestHostileInputs : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void icpOnFlatDataDoesNotAbort_data();
  void icpOnFlatDataDoesNotAbort();
  void absurdInitialPoseIsRefused();
  void georeferencedPairKeepsItsPrecision();
  void duplicatePointsKeepAUsableVoxel();
  void sceneInMillimetresGetsAVoxelThatFits();
  void smallObjectInMillimetresIsNotAFalseSuccess();
  void byteOrderMarkIsSkipped();
  void pairWithoutGroundTruthCountsInNoRate();
  void outputsMayNotShareAFileAndStreamsAreAppended();
  void rowsBeyondTheDeclaredCountAreNoted();
  void damagedModelFilesGiveOneLine();
  void endlessOrHugeInputsAreRefused();
  void unwritableOutputsAreRefusedBeforeTheRun();
  void rejectedCloudIsNamed();
  void temporariesOfDeadWritersAreSwept();
  void signalDuringAWriteLeavesNoTemporary();
};

void TestHostileInputs::icpOnFlatDataDoesNotAbort_data() {
  QTest::addColumn<bool>("line");
  QTest::addColumn<QStringList>("engine");
  for (const bool line : {false, true}) {
    const char* shape = line ? "line" : "plane";
    for (const char* method : {"point-to-plane", "point-to-point", "gicp"}) {
      QTest::newRow(qPrintable(QString("%1, icp %2").arg(shape, method)))
          << line << QStringList{"--engine", "icp", "--icp-method", method};
    }
    QTest::newRow(qPrintable(QString("%1, fpfh").arg(shape)))
        << line << QStringList{"--engine", "fpfh"};
  }
}

void TestHostileInputs::icpOnFlatDataDoesNotAbort() {
  // Exactly planar or collinear clouds give point-to-plane ICP a singular system (a NaN pose used
  // to reach the k-d tree and abort). Now: no crash, a finite pose, and "degenerate" when the
  // update was not finite (then the pose is the start).
  QFETCH(bool, line);
  QFETCH(QStringList, engine);
  QTemporaryDir dir;
  const std::string file = path(dir, "flat.ply");
  io::writePly(file, degenerateCloud(line));
  const QString txt = dir.filePath("T.txt");
  const Run r =
      runPare(QStringList{"register", QString::fromStdString(file), QString::fromStdString(file),
                          "--quiet", "--out-transform", txt} +
              engine);
  QVERIFY2(!r.crashed && (r.exitCode == 0 || r.exitCode == 1), qPrintable(r.err));
  QVERIFY2(r.out.contains("status: "), qPrintable(r.out));
  QVERIFY2(!r.out.contains("nan", Qt::CaseInsensitive), qPrintable(r.out));
  if (r.out.contains("status: degenerate")) {
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.out.contains("1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1"));  // the start pose
    QVERIFY(!QFile::exists(txt));
  } else if (r.exitCode == 0) {
    const Eigen::Isometry3d T = io::readTransform(txt.toStdString());
    QVERIFY(T.matrix().allFinite());
  }
}

void TestHostileInputs::absurdInitialPoseIsRefused() {
  QTemporaryDir dir;
  const QString out = dir.filePath("aligned.ply");
  for (const double t : {1e30, 1e20, 1e6}) {
    const QString init = dir.filePath("init.txt");
    writeBytes(init, io::formatTransform(translation({t, 0.0, 0.0})));
    const Run r = runPare({"register", sample("src.npy"), sample("ref.npy"), "--engine", "icp",
                           "--init", init, "--out", out, "--quiet"});
    QVERIFY2(!r.crashed && r.exitCode == 2, qPrintable(QString("t = %1: %2").arg(t).arg(r.err)));
    QCOMPARE(lines(r.err).size(), 1);
    QVERIFY2(r.err.contains("initial transform puts the source"), qPrintable(r.err));
    QVERIFY(!QFile::exists(out));
  }
  // A start a metre off is a start.
  const QString init = dir.filePath("near.txt");
  writeBytes(init, io::formatTransform(translation({0.2, 0.0, 0.0})));
  const Run r = runPare({"register", sample("src.npy"), sample("ref.npy"), "--engine", "icp",
                         "--init", init, "--quiet"});
  QVERIFY2(r.exitCode == 0 || r.exitCode == 1, qPrintable(r.err));
}

void TestHostileInputs::georeferencedPairKeepsItsPrecision() {
  // The sample pair moved to UTM-like coordinates (float64 on disk) registers as well as it does
  // where it is, and every output is in the files' coordinates.
  QTemporaryDir dir;
  const PointCloud src = io::readCloud(sample("src.npy").toStdString());
  const PointCloud tgt = io::readCloud(sample("ref.npy").toStdString());
  const Eigen::Isometry3d gt = io::readTransform(sample("gt.npy").toStdString());
  const Eigen::Vector3d shift(512345.25, 5412345.75, 231.5);
  writeShiftedNpy(path(dir, "src.npy"), src, shift);
  writeShiftedNpy(path(dir, "tgt.npy"), tgt, shift);
  const Eigen::Isometry3d gtShifted = translation(shift) * gt * translation(-shift);
  writeBytes(dir.filePath("gt.txt"), io::formatTransform(gtShifted));

  const Run plain = runPare({"register", sample("src.npy"), sample("ref.npy"), "--engine", "fpfh",
                             "--gt", sample("gt.npy"), "--quiet"});
  const QString T = dir.filePath("T.txt"), ply = dir.filePath("aligned.ply");
  const Run moved =
      runPare({"register", dir.filePath("src.npy"), dir.filePath("tgt.npy"), "--engine", "fpfh",
               "--gt", dir.filePath("gt.txt"), "--out-transform", T, "--out", ply, "--quiet"});
  QVERIFY2(plain.exitCode == 0, qPrintable(plain.err));
  QVERIFY2(moved.exitCode == 0, qPrintable(moved.err));
  QVERIFY2(moved.out.contains("large coordinates"), qPrintable(moved.out));
  const double rmsePlain = field(plain.out, "RMSE"), rmseMoved = field(moved.out, "RMSE");
  qInfo("RMSE %.4f m where it is, %.4f m moved; RE %.3f / %.3f deg", rmsePlain, rmseMoved,
        field(plain.out, "RE"), field(moved.out, "RE"));
  QVERIFY2(rmsePlain < 0.1 && rmseMoved < 0.1, qPrintable(moved.out));
  QVERIFY(std::abs(field(plain.out, "RE") - field(moved.out, "RE")) < 1.0);
  QVERIFY(field(moved.out, "TE") < 0.2);
  // The written transform is between the files' coordinates: it maps the moved source onto the
  // moved target as the ground truth does.
  const Eigen::Isometry3d estimate = io::readTransform(T.toStdString());
  // (Compared at the offset: there a 1 deg error is not 100 km.)
  PARE_EXPECT_POSE_NEAR(gt, toLocalFrame(estimate, shift, shift), 3.0, 0.2);
  const PointCloud aligned = io::readCloud(ply.toStdString());
  QCOMPARE(aligned.size(), src.size());
  QVERIFY(!aligned.origin.isZero());
  for (const std::size_t i : {std::size_t(0), src.size() / 2, src.size() - 1}) {
    const Eigen::Vector3d file = src.points[i].cast<double>() + shift;
    const Eigen::Vector3d written = aligned.points[i].cast<double>() + aligned.origin;
    QVERIFY2((written - estimate * file).norm() < 1e-3,
             qPrintable(QString::number((written - estimate * file).norm())));
    QVERIFY((written - gtShifted * file).norm() < 0.3);
  }
}

void TestHostileInputs::duplicatePointsKeepAUsableVoxel() {
  // 1 500 points on a 1 m box (too few at the 5 cm default, so the voxel shrinks): stored twice,
  // or with 11 % extra points at the origin, they must give the same voxel, not 1e-7 m.
  PointCloud clean;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 1500; ++i) {
    Eigen::Vector3f p(u(rng), u(rng), u(rng));
    p[i % 3] = (i / 3) % 2 ? 1.0f : 0.0f;
    clean.points.push_back(p);
  }
  PointCloud twice = clean;
  twice.points.insert(twice.points.end(), clean.points.begin(), clean.points.end());
  PointCloud zeros = clean;
  zeros.points.insert(zeros.points.end(), 185, Eigen::Vector3f::Zero());
  QCOMPARE(distinctPoints(twice), clean.size());
  const double v = adaptedVoxelSize(clean, clean, 0.05, 2000, 60000);
  const double vTwice = adaptedVoxelSize(twice, twice, 0.05, 2000, 60000);
  const double vZeros = adaptedVoxelSize(zeros, zeros, 0.05, 2000, 60000);
  qInfo("adapted voxel: %.3g m clean, %.3g m doubled, %.3g m with zeros", v, vTwice, vZeros);
  QCOMPARE(vTwice, v);
  QVERIFY(vZeros >= v / 1.6 && vZeros <= v * 1.6);
  QVERIFY(v > 1e-3);
  // The CLI on the doubled cloud: the note names a voxel of that size.
  QTemporaryDir dir;
  const std::string file = path(dir, "twice.ply");
  io::writePly(file, twice);
  const Run r = runPare({"register", QString::fromStdString(file), QString::fromStdString(file),
                         "--engine", "fpfh", "--quiet"});
  QVERIFY2(!r.crashed && (r.exitCode == 0 || r.exitCode == 1), qPrintable(r.err));
  const auto m = QRegularExpression("voxel ([0-9.e+-]+) m").match(r.out);
  QVERIFY2(m.hasMatch() && m.captured(1).toDouble() > 1e-3, qPrintable(r.out));
}

void TestHostileInputs::sceneInMillimetresGetsAVoxelThatFits() {
  // The sample pair in millimetres (3 000 "m" across, 25 "m" apart): the default engine must
  // register it (auto runs FPFH alone, its voxel grown to the spacing), not fail or report a
  // 1-inlier "ok".
  QTemporaryDir dir;
  PointCloud src = io::readCloud(sample("src.npy").toStdString()),
             tgt = io::readCloud(sample("ref.npy").toStdString());
  for (auto* c : {&src, &tgt}) {
    for (auto& p : c->points) p *= 1000.0f;
  }
  io::writePly(path(dir, "src.ply"), src);
  io::writePly(path(dir, "tgt.ply"), tgt);
  Eigen::Isometry3d gt = io::readTransform(sample("gt.npy").toStdString());
  gt.translation() *= 1000.0;
  writeBytes(dir.filePath("gt.txt"), io::formatTransform(gt));
  const Run r = runPare({"register", dir.filePath("src.ply"), dir.filePath("tgt.ply"), "--gt",
                         dir.filePath("gt.txt"), "--quiet"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
  qInfo("RE %.3f deg, TE %.1f mm", field(r.out, "RE"), field(r.out, "TE"));
  QVERIFY2(field(r.out, "RE") < 5.0 && field(r.out, "TE") < 200.0, qPrintable(r.out));
  QVERIFY2(r.out.contains("engine: auto") && r.out.contains("note: auto: FPFH alone"),
           qPrintable(r.out));
}

void TestHostileInputs::smallObjectInMillimetresIsNotAFalseSuccess() {
  // The Stanford bunny scans (397 points each) in millimetres: 150 "m" across, points "metres"
  // apart. FPFH must register it (its voxel grown towards the spacing), and the default engine
  // must be FPFH too (the model would see every point as its own superpoint), never a wrong "ok".
  PARE_REQUIRE_SHARED("pcl-bunny/pair.txt");
  QTemporaryDir dir;
  const auto pairs = io::readPairsFile(test::sharedDir() / "pcl-bunny/pair.txt");
  PointCloud src = io::readCloud(pairs.at(0).source), tgt = io::readCloud(pairs.at(0).target);
  for (auto* c : {&src, &tgt}) {
    c->normals.clear();
    for (auto& p : c->points) p *= 1000.0f;
  }
  io::writePly(path(dir, "src.ply"), src);
  io::writePly(path(dir, "tgt.ply"), tgt);
  Eigen::Isometry3d gt = pairs.at(0).T_target_source;
  gt.translation() *= 1000.0;
  writeBytes(dir.filePath("gt.txt"), io::formatTransform(gt));
  for (const QStringList& engine :
       {QStringList{}, QStringList{"--engine", "fpfh"}, QStringList{"--engine", "auto"}}) {
    const Run r = runPare(QStringList{"register", dir.filePath("src.ply"), dir.filePath("tgt.ply"),
                                      "--gt", dir.filePath("gt.txt"), "--quiet"} +
                          engine);
    const QString name = engine.isEmpty() ? QString("default") : engine.back();
    qInfo("%s: exit %d, RE %.2f deg, TE %.1f mm", qPrintable(name), r.exitCode, field(r.out, "RE"),
          field(r.out, "TE"));
    QVERIFY2(r.exitCode == 0 && field(r.out, "RE") < 5.0 && field(r.out, "TE") < 10.0,
             qPrintable(name + ": " + r.out + r.err));
  }
}

void TestHostileInputs::byteOrderMarkIsSkipped() {
  QTemporaryDir dir;
  const std::string bom = "\xEF\xBB\xBF";
  writeBytes(dir.filePath("header.csv"), bom + "z,y,x\n3,2,1\n6,5,4\n9,8,7\n");
  const PointCloud named = io::readCloud(path(dir, "header.csv"));
  QCOMPARE(named.size(), std::size_t(3));
  QCOMPARE(named.points[0], Eigen::Vector3f(1, 2, 3));  // the header's order, not x,y,z
  writeBytes(dir.filePath("plain.xyz"), bom + "1 2 3\n4 5 6\n7 8 9\n");
  const PointCloud plain = io::readCloud(path(dir, "plain.xyz"));
  QCOMPARE(plain.size(), std::size_t(3));  // the first point is not taken for a header
  QCOMPARE(plain.points[0], Eigen::Vector3f(1, 2, 3));
  writeBytes(dir.filePath("wide.xyz"),
             std::string("\xFF\xFE", 2) + std::string("1\0 \0002\0 \0003\0\n\0", 12));
  QVERIFY_THROWS_EXCEPTION(IoError, (void)io::readCloud(path(dir, "wide.xyz")));
}

void TestHostileInputs::pairWithoutGroundTruthCountsInNoRate() {
  QTemporaryDir dir;
  const Eigen::Isometry3d gt = io::readTransform(sample("gt.npy").toStdString());
  std::string matrix;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix += " " + std::to_string(gt.matrix()(r, c));
  const std::string src = sample("src.npy").toStdString(), tgt = sample("ref.npy").toStdString();
  writeBytes(dir.filePath("pairs.txt"),
             src + " " + tgt + matrix + "\n" + src + " " + tgt + " unknown\n");
  const QString csv = dir.filePath("rows.csv");
  const Run r =
      runPare({"eval", dir.filePath("pairs.txt"), "--engine", "fpfh", "--csv", csv, "--quiet"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  QVERIFY2(r.out.contains("no ground truth"), qPrintable(r.out));
  QVERIFY2(r.out.contains("summary: engine fpfh, 1 pairs"), qPrintable(r.out));
  QVERIFY2(r.out.contains("1 more pair without ground truth"), qPrintable(r.out));
  QVERIFY2(r.out.contains("TR (RE < 15 deg, TE < 0.3 m): 1/1"), qPrintable(r.out));
  QVERIFY2(r.out.contains("RR (RMSE < 0.2 m): 1/1 recall pairs"), qPrintable(r.out));
  QFile f(csv);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QStringList rows = QString::fromUtf8(f.readAll()).trimmed().split('\n');
  QCOMPARE(rows.size(), 3);
  QVERIFY(rows[0].contains(",has_ground_truth,"));
}

void TestHostileInputs::outputsMayNotShareAFileAndStreamsAreAppended() {
  QTemporaryDir dir;
  QVERIFY(QDir(dir.path()).mkdir("sub"));
  const QString x = dir.filePath("x.out");
  QVERIFY(QFile::link(x, dir.filePath("link.out")));
  for (const QStringList& outputs :
       {QStringList{"--json", x, "--out-transform", x},
        QStringList{"--json", x, "--out-transform", dir.filePath("link.out")},
        QStringList{"--json", x, "--out-transform", dir.filePath("sub/../x.out")}}) {
    const Run r = runPare(QStringList{"register", sample("src.npy"), sample("ref.npy"), "--engine",
                                      "fpfh", "--quiet"} +
                          outputs);
    QVERIFY2(r.exitCode == 2, qPrintable(r.err));
    QCOMPARE(lines(r.err).size(), 1);
    QVERIFY2(r.err.contains("same file"), qPrintable(r.err));
    QVERIFY(r.out.isEmpty());  // refused before the run
    QVERIFY(!QFile::exists(x));
  }
  // `--out-transform /dev/stdout > f`: f keeps the report printed before the transform.
  QProcess p;
  p.setStandardOutputFile(dir.filePath("report.txt"));
  p.start(PARE_CLI, {"register", sample("src.npy"), sample("ref.npy"), "--engine", "fpfh",
                     "--quiet", "--out-transform", "/dev/stdout"});
  QVERIFY(p.waitForFinished(600000));
  QCOMPARE(p.exitCode(), 0);
  QFile f(dir.filePath("report.txt"));
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QString text = QString::fromUtf8(f.readAll());
  QVERIFY2(text.startsWith("engine: fpfh\nstatus: ok\n"), qPrintable(text));
  const QStringList all = lines(text);
  QVERIFY(all.size() > 8);
  QVERIFY2(all.back() == "0 0 0 1", qPrintable(text));  // the transform, appended
}

void TestHostileInputs::rowsBeyondTheDeclaredCountAreNoted() {
  QTemporaryDir dir;
  const auto notesOf = [&dir](const char* name, const std::string& bytes) {
    writeBytes(dir.filePath(name), bytes);
    std::vector<std::string> notes;
    const PointCloud c = io::readCloud(path(dir, name), &notes);
    return std::pair{c.size(), notes};
  };
  const std::string plyAscii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n";
  auto [n, notes] = notesOf("extra.ply", plyAscii);
  QCOMPARE(n, std::size_t(3));
  QVERIFY(notes.size() == 1 && notes[0].find("2 rows after the 3 vertices") != std::string::npos);
  PointCloud three;
  three.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  io::writePly(path(dir, "bin.ply"), three);
  std::string binary;
  {
    std::ifstream in(path(dir, "bin.ply"), std::ios::binary);
    binary.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::tie(n, notes) = notesOf("trailing.ply", binary + std::string(24, '\x01'));
  QCOMPARE(n, std::size_t(3));
  QVERIFY(notes.size() == 1 &&
          notes[0].find("24 bytes after the last element") != std::string::npos);
  std::tie(n, notes) = notesOf("ok.ply", binary);
  QVERIFY(notes.empty());
  std::tie(n, notes) =
      notesOf("extra.pcd",
              "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
              "POINTS 2\nDATA ascii\n0 0 0\n1 1 1\n2 2 2\n");
  QCOMPARE(n, std::size_t(2));
  QVERIFY(notes.size() == 1 && notes[0].find("1 rows after the 2 points") != std::string::npos);
  std::tie(n, notes) = notesOf("count.pts", "2\n0 0 0\n1 1 1\n2 2 2\n");
  QCOMPARE(n, std::size_t(3));
  QVERIFY(notes.size() == 1 && notes[0].find("says 2 points, the file has 3") != std::string::npos);
  // The CLI says so.
  const Run r = runPare({"register", dir.filePath("extra.ply"), dir.filePath("extra.ply"),
                         "--engine", "icp", "--quiet"});
  QVERIFY2(r.out.contains("note: " + dir.filePath("extra.ply") + ": 2 rows after"),
           qPrintable(r.out + r.err));
}

void TestHostileInputs::damagedModelFilesGiveOneLine() {
#ifndef PARE_WITH_TORCH
  QSKIP("built without LibTorch");
#else
  QTemporaryDir dir;
  const std::string good = path(dir, "good.pt");
  saveParenetModel(*makeParenetModel(parenetConfigByName("3dmatch-5cm")), good);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  QVERIFY(bytes.size() > 1000000);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] =
      static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);  // inside the weights
  writeBytes(dir.filePath("flipped.pt"), flipped);
  writeBytes(dir.filePath("empty.pt"), "");
  writeBytes(dir.filePath("noise.pt"), std::string(5000, '\x5a'));
  writeBytes(dir.filePath("cut.pt"), bytes.substr(0, bytes.size() / 3));
  const Run ok = runPare({"model-info", "--weights", QString::fromStdString(good)});
  QVERIFY2(ok.exitCode == 0, qPrintable(ok.err));
  for (const char* name : {"flipped.pt", "empty.pt", "noise.pt", "cut.pt"}) {
    for (const QStringList& args :
         {QStringList{"model-info", "--weights", dir.filePath(name)},
          QStringList{"register", sample("src.npy"), sample("ref.npy"), "--engine", "parenet",
                      "--weights", dir.filePath(name), "--quiet"}}) {
      const Run r = runPare(args);
      QVERIFY2(!r.crashed && r.exitCode == 2, qPrintable(QString(name) + ": " + r.err));
      QVERIFY2(lines(r.err).size() == 1, qPrintable(QString(name) + ": " + r.err));
      QVERIFY2(r.err.contains(name), qPrintable(r.err));
      QVERIFY2(!r.err.contains("frame #"), qPrintable(r.err));
    }
  }
  const Run r = runPare({"model-info", "--weights", dir.filePath("flipped.pt")});
  QVERIFY2(r.err.contains("checksum") || r.err.contains("corrupt"), qPrintable(r.err));
#endif
}

void TestHostileInputs::endlessOrHugeInputsAreRefused() {
  QTemporaryDir dir;
  QVERIFY(QFile::link("/dev/zero", dir.filePath("zero.ply")));
  Run r = runPare({"register", dir.filePath("zero.ply"), sample("ref.npy"), "--quiet"});
  QVERIFY2(r.exitCode == 2 && lines(r.err).size() == 1, qPrintable(r.err));
  QVERIFY2(r.err.contains("zero.ply") && r.err.contains("device"), qPrintable(r.err));
  // A sparse file larger than the memory (no byte of it is read).
  { std::ofstream(path(dir, "huge.ply")) << "ply\n"; }
  fs::resize_file(path(dir, "huge.ply"), std::uintmax_t(1) << 42);  // 4 TiB
  r = runPare({"register", dir.filePath("huge.ply"), sample("ref.npy"), "--quiet"});
  QVERIFY2(r.exitCode == 2 && lines(r.err).size() == 1, qPrintable(r.err));
  QVERIFY2(r.err.contains("huge.ply") && r.err.contains("out of memory"), qPrintable(r.err));
#ifdef PARE_WITH_TORCH
  // PARE-Net's memory estimate against the process's limit, before the run: under a 300 MB data
  // limit the sample pair (about 400 MB predicted) is refused with the numbers.
  QProcess p;
  p.start(
      "/bin/sh",
      {"-c", QString("ulimit -d 300000 && exec '%1' register '%2' '%3' --engine parenet --quiet")
                 .arg(PARE_CLI, sample("src.npy"), sample("ref.npy"))});
  QVERIFY(p.waitForFinished(600000));
  const QString err = QString::fromUtf8(p.readAllStandardError());
  QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 2, qPrintable(err));
  QVERIFY2(lines(err).size() == 1, qPrintable(err));
  QVERIFY2(err.contains("PARE-Net would need") || err.contains("out of memory"), qPrintable(err));
#endif
}

void TestHostileInputs::unwritableOutputsAreRefusedBeforeTheRun() {
  QTemporaryDir dir;
  QElapsedTimer clock;
  clock.start();
  for (const QString& out : {QString("/proc/aligned.ply"), dir.filePath("missing/aligned.ply")}) {
    const Run r = runPare({"register", sample("src.npy"), sample("ref.npy"), "--engine", "fpfh",
                           "--out", out, "--quiet"});
    QVERIFY2(r.exitCode == 2 && lines(r.err).size() == 1, qPrintable(r.err));
    QVERIFY2(r.err.contains(out) && r.err.contains("cannot write"), qPrintable(r.err));
    QVERIFY(r.out.isEmpty());
  }
  writeBytes(dir.filePath("pairs.txt"),
             sample("src.npy").toStdString() + " " + sample("ref.npy").toStdString() + "\n");
  const Run r = runPare({"eval", dir.filePath("pairs.txt"), "--engine", "fpfh", "--csv",
                         dir.filePath("missing/rows.csv"), "--quiet"});
  QVERIFY2(r.exitCode == 2 && lines(r.err).size() == 1, qPrintable(r.err));
  QVERIFY2(r.err.contains("rows.csv"), qPrintable(r.err));
  QVERIFY(!r.out.contains("[1/"));  // no pair ran
  if (::geteuid() != 0) {
    writeBytes(dir.filePath("locked.ply"), "ply\n");
    QFile::setPermissions(dir.filePath("locked.ply"), QFileDevice::Permissions());
    const Run locked =
        runPare({"register", dir.filePath("locked.ply"), sample("ref.npy"), "--quiet"});
    QVERIFY2(locked.exitCode == 2 && locked.err.contains("ermission denied"),
             qPrintable(locked.err));
  } else {
    qInfo("running as root: the permission-denied input is not tried (root reads every file)");
  }
}

void TestHostileInputs::rejectedCloudIsNamed() {
  QTemporaryDir dir;
  PointCloud two;
  two.points = {{0, 0, 0}, {1, 0, 0}};
  io::writePly(path(dir, "two.ply"), two);
  for (const char* engine : {"icp", "fpfh"}) {
    const Run r = runPare(
        {"register", dir.filePath("two.ply"), sample("ref.npy"), "--engine", engine, "--quiet"});
    QVERIFY2(r.exitCode == 2 && lines(r.err).size() == 1, qPrintable(r.err));
    QVERIFY2(r.err.contains(dir.filePath("two.ply") + ": source cloud has 2 points"),
             qPrintable(r.err));
  }
}

void TestHostileInputs::temporariesOfDeadWritersAreSwept() {
  // `kill -9` mid-write leaves NAME.tmp-PID-N; the next write into that folder removes those of
  // processes that no longer exist, and leaves a live process's.
  QTemporaryDir dir;
  QProcess dead;
  dead.start("/bin/true");
  QVERIFY(dead.waitForFinished());
  const qint64 deadPid = dead.processId() > 0 ? dead.processId() : 999999;
  const QString stale = dir.filePath(QString("aligned.ply.tmp-%1-0").arg(deadPid));
  const QString live = dir.filePath("other.ply.tmp-1-0");  // pid 1 is alive
  writeBytes(stale, "partial");
  writeBytes(live, "partial");
  const Run r = runPare({"register", sample("src.npy"), sample("ref.npy"), "--engine", "icp",
                         "--out-transform", dir.filePath("T.txt"), "--quiet"});
  QVERIFY2(r.exitCode == 0 || r.exitCode == 1, qPrintable(r.err));
  QVERIFY(!QFile::exists(stale));
  QVERIFY(QFile::exists(live));
}

void TestHostileInputs::signalDuringAWriteLeavesNoTemporary() {
  // SIGTERM while the aligned cloud is being written: the temporary goes with the process.
  QTemporaryDir dir;
  PointCloud big;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 4.0f);
  for (int i = 0; i < 6000000; ++i)
    big.points.emplace_back(u(rng), u(rng), 0.05f * std::sin(u(rng)));
  io::writePly(path(dir, "big.ply"), big);
  int caught = 0;
  for (int attempt = 0; attempt < 3 && caught == 0; ++attempt) {
    const QString outDir = dir.filePath(QString("out%1").arg(attempt));
    QVERIFY(QDir().mkpath(outDir));
    QProcess p;
    p.start(PARE_CLI, {"register", dir.filePath("big.ply"), dir.filePath("big.ply"), "--engine",
                       "icp", "--voxel", "0.2", "--out", outDir + "/aligned.ply", "--quiet"});
    QVERIFY(p.waitForStarted());
    while (p.state() == QProcess::Running) {
      if (!QDir(outDir).entryList({"aligned.ply.tmp-*"}, QDir::Files).isEmpty()) {
        ::kill(static_cast<pid_t>(p.processId()), SIGTERM);
        ++caught;
        break;
      }
      p.waitForFinished(1);
    }
    p.waitForFinished(60000);
    QVERIFY(QDir(outDir).entryList({"*.tmp-*"}, QDir::Files).isEmpty());
  }
  if (caught == 0) QSKIP("the write was too quick to be interrupted in three tries");
}

QTEST_GUILESS_MAIN(TestHostileInputs)
#include "tst_hostile_inputs.moc"
