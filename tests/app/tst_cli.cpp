// The pare CLI run as a process: exit codes, parsed output, written files, malformed inputs.
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>

#include "cli_run.hpp"
#include "test_support.hpp"
#ifdef PARE_WITH_TORCH
#include <pare/learned/parenet.hpp>
#include <pare/resources.hpp>
#endif

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>

#include <cmath>
#include <csignal>
#include <fstream>

using namespace pare;
using pare::test::field;
using pare::test::Run;
using pare::test::runPare;
using pare::test::writeBytes;

namespace {

QString demo(const char* file) {
  return QString::fromStdString((test::sharedDir() / "3dmatch-demo-geotr" / file).string());
}

}  // namespace

class TestCli : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void helpForEveryVerb_data();
  void helpForEveryVerb();
  void enginesListsTheCatalogue();
  void registerDemoPairWritesOutputs();
  void malformedInputGivesExit2_data();
  void malformedInputGivesExit2();
  void badOptionsGiveExit2();
  void evalPairsFile();
  void evalReportsUnreadablePairAsFailure();
  void evalRotatedSourceKeepsGroundTruthFrame();
  void outputsAreCheckedFirstAndWrittenTogether();
  void transformOutputFollowsItsExtension();
  void evalWithoutPairsGivesExit2();
  void bundledModelAndDefaultEngine();
  void defaultEngineFollowsTheScale();
  void benchCancelsAndNamesTheBaseline();
  void trainStopsCleanlyOnSignal_data();
  void trainStopsCleanlyOnSignal();
};

void TestCli::helpForEveryVerb_data() {
  QTest::addColumn<QStringList>("args");
  QTest::newRow("top") << QStringList{"--help"};
  QTest::newRow("register") << QStringList{"register", "--help"};
  QTest::newRow("eval") << QStringList{"eval", "--help"};
  QTest::newRow("sim") << QStringList{"sim", "--help"};
  QTest::newRow("train") << QStringList{"train", "--help"};
  QTest::newRow("engines") << QStringList{"engines", "--help"};
}

void TestCli::helpForEveryVerb() {
  QFETCH(QStringList, args);
  const Run r = runPare(args);
  QCOMPARE(r.exitCode, 0);
  QVERIFY(r.out.contains("usage: pare"));
}

void TestCli::enginesListsTheCatalogue() {
  // `pare engines --json` is the catalogue the verbs parse with, and every option's flag is in
  // the help of a verb that runs engines.
  Run r = runPare({"engines", "--json"});
  QCOMPARE(r.exitCode, 0);
  QJsonParseError error{};
  const QJsonObject root = QJsonDocument::fromJson(r.out.toUtf8(), &error).object();
  QVERIFY2(error.error == QJsonParseError::NoError, qPrintable(error.errorString()));
  const Run help = runPare({"register", "--help"});
  const QJsonArray engines = root["engines"].toArray();
  QStringList names;
  int options = 0;
  for (const QJsonValue& e : engines) {
    names << e["name"].toString();
    for (const QJsonValue& o : e["options"].toArray()) {
      ++options;
      const QString where = e["name"].toString() + "." + o["key"].toString();
      QVERIFY2(!o["help"].toString().isEmpty() && o.toObject().contains("default"),
               qPrintable(where));
      QVERIFY2(help.out.contains(o["flag"].toString() + " ") ||
                   help.out.contains(o["flag"].toString() + "\n"),
               qPrintable(where + " " + o["flag"].toString()));
    }
  }
#ifdef PARE_WITH_TORCH
  QCOMPARE(names, (QStringList{"auto", "parenet", "fpfh", "icp"}));
#else
  QCOMPARE(names, (QStringList{"fpfh", "icp"}));
#endif
  QVERIFY(options > 30);
  QVERIFY(!root["default_engine"]["rule"].toString().isEmpty());
  // An option's range is enforced with the flag in the message, for every engine that has it.
  r = runPare({"register", "a.ply", "b.ply", "--seed", "-3"});
  QVERIFY2(r.exitCode == 2 && r.err.contains("--seed must be between 0 and"), qPrintable(r.err));
  r = runPare({"register", "a.ply", "b.ply", "--icp-method", "magic"});
  QVERIFY2(r.exitCode == 2 && r.err.contains("--icp-method must be one of point-to-point"),
           qPrintable(r.err));
  // The text listing names every engine.
  r = runPare({"engines"});
  QCOMPARE(r.exitCode, 0);
  for (const QString& name : names) QVERIFY2(r.out.contains("\n" + name + ": "), qPrintable(name));
}

void TestCli::registerDemoPairWritesOutputs() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  QTemporaryDir dir;
  const QString ply = dir.filePath("aligned.ply"), txt = dir.filePath("T.txt"),
                json = dir.filePath("r.json");
  // FPFH named: the outputs are the point here, and its accuracy on the demo pair is known.
  const Run r =
      runPare({"register", demo("src.npy"), demo("ref.npy"), "--engine", "fpfh", "--gt",
               demo("gt.npy"), "--out", ply, "--out-transform", txt, "--json", json, "--quiet"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  QVERIFY(r.out.contains("status: ok"));
  QVERIFY2(QRegularExpression("\nconfidence: (high|medium|low)").match(r.out).hasMatch(),
           qPrintable(r.out));
  const double re = field(r.out, "RE"), te = field(r.out, "TE");
  QVERIFY2(re < 3.0 && te < 0.1, qPrintable(r.out));
  // --out-transform: full precision, and it is what the aligned PLY was made with.
  const Eigen::Isometry3d T = io::readTransform(txt.toStdString());
  const Eigen::Isometry3d gt = io::readTransform(demo("gt.npy").toStdString());
  PARE_EXPECT_POSE_NEAR(gt, T, 3.0, 0.1);
  const PointCloud src = io::readCloud(demo("src.npy").toStdString());
  const PointCloud aligned = io::readCloud(ply.toStdString());
  QCOMPARE(aligned.size(), src.size());  // full resolution, not the voxelised cloud
  for (std::size_t i : {std::size_t(0), src.size() / 2, src.size() - 1}) {  // input order kept
    const Eigen::Vector3d expected = T * src.points[i].cast<double>();
    QVERIFY((aligned.points[i].cast<double>() - expected).norm() < 1e-5);
  }
  // The JSON parses and says what the run said: engine, status, the same pose, stage timings.
  QFile jsonFile(json);
  QVERIFY(jsonFile.open(QIODevice::ReadOnly));
  QJsonParseError error;
  const QJsonObject o = QJsonDocument::fromJson(jsonFile.readAll(), &error).object();
  QVERIFY2(error.error == QJsonParseError::NoError, qPrintable(error.errorString()));
  QCOMPARE(o["engine"].toString(), QString("fpfh"));
  QCOMPARE(o["status"].toString(), QString("ok"));
  const QJsonArray rows = o["T_target_source"].toArray();
  QCOMPARE(rows.size(), 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      QVERIFY(std::abs(rows[i].toArray()[j].toDouble() - T.matrix()(i, j)) < 1e-9);
  }
  QVERIFY(o["num_inliers"].toInt() > 0);
  QVERIFY(o["timings"].toObject().contains("ransac"));
  QVERIFY(o["total_seconds"].toDouble() > 0.0);
  QVERIFY(!o.contains("pick"));           // a single engine chose nothing between engines
  QVERIFY(!o.contains("point_matches"));  // only with --json-matches (they can be large)
  // --json-matches: every point match, in the clouds' frames, so the pose can be checked on them.
  const QString full = dir.filePath("full.json");
  const Run m = runPare({"register", demo("src.npy"), demo("ref.npy"), "--engine", "fpfh", "--json",
                         full, "--json-matches", "--quiet"});
  QVERIFY2(m.exitCode == 0, qPrintable(m.err));
  QFile fullFile(full);
  QVERIFY(fullFile.open(QIODevice::ReadOnly));
  const QJsonObject f = QJsonDocument::fromJson(fullFile.readAll()).object();
  const QJsonArray matches = f["point_matches"].toArray();
  QCOMPARE(matches.size(), f["num_point_matches"].toInt());
  QVERIFY(!matches.isEmpty());
  const auto point = [](const QJsonValue& v) {
    const QJsonArray a = v.toArray();
    return Eigen::Vector3d(a[0].toDouble(), a[1].toDouble(), a[2].toDouble());
  };
  int near = 0;
  for (const QJsonValue& match : matches) {
    const QJsonObject mo = match.toObject();
    near += (gt * point(mo["source"]) - point(mo["target"])).norm() < 0.1;
  }
  QVERIFY2(near >= 10, qPrintable(QString::number(near)));  // the true matches are in the list
  QVERIFY(f.contains("superpoint_matches"));
  QCOMPARE(runPare({"register", demo("src.npy"), demo("ref.npy"), "--json-matches"}).exitCode, 2);
}

void TestCli::malformedInputGivesExit2_data() {
  QTest::addColumn<QString>("name");
  QTest::addColumn<QByteArray>("bytes");
  QTest::addColumn<QString>("problemWord");
  const std::string plyHeader =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  QTest::newRow("missing") << "missing.ply" << QByteArray() << "";
  QTest::newRow("empty ply") << "empty.ply" << QByteArray("") << "empty";
  QTest::newRow("truncated ply") << "trunc.ply"
                                 << QByteArray::fromStdString(plyHeader + std::string(50, '\0'))
                                 << "truncated";
  QTest::newRow("bad header ply") << "bad.ply" << QByteArray("plyx\nformat ascii 1.0\n") << "";
  QTest::newRow("nan xyz") << "nan.xyz" << QByteArray("0 0 0\n1 nan 0\n0 1 0\n") << "";
  QTest::newRow("ragged csv") << "ragged.csv" << QByteArray("1,2,3\n4,5\n") << "";
  QTest::newRow("bad npy") << "bad.npy" << QByteArray("NOTNUMPY") << "";
  QTest::newRow("kitti size") << "scan.bin" << QByteArray(30, '\0') << "";
  QTest::newRow("pcd count")
      << "lies.pcd"
      << QByteArray(
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA ascii\n0 0 0\n1 1 1\n")
      << "";
}

void TestCli::malformedInputGivesExit2() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/ref.npy");
  QFETCH(QString, name);
  QFETCH(QByteArray, bytes);
  QFETCH(QString, problemWord);
  QTemporaryDir dir;
  const QString bad = dir.filePath(name);
  if (name != "missing.ply") writeBytes(bad, bytes.toStdString());
  const QString out = dir.filePath("out.ply"), txt = dir.filePath("T.txt");
  const Run r =
      runPare({"register", bad, demo("ref.npy"), "--out", out, "--out-transform", txt, "--quiet"});
  QCOMPARE(r.exitCode, 2);
  const QStringList lines = r.err.trimmed().split('\n');
  QVERIFY2(lines.size() == 1, qPrintable(r.err));
  QVERIFY2(lines[0].contains(name), qPrintable(lines[0]));  // names the file
  if (!problemWord.isEmpty())
    QVERIFY2(lines[0].contains(problemWord, Qt::CaseInsensitive), qPrintable(lines[0]));
  QVERIFY(!QFile::exists(out));  // nothing written when registration cannot run
  QVERIFY(!QFile::exists(txt));
  QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::NoDotAndDotDot).size(),
           name == "missing.ply" ? 0 : 1);
}

void TestCli::badOptionsGiveExit2() {
  for (const QStringList& args :
       {QStringList{"register", "a.ply"}, QStringList{"register", "a", "b", "--bogus"},
        QStringList{"register", "a", "b", "--engine", "nope"},
        QStringList{"register", "a", "b", "--voxel", "abc"}, QStringList{"frobnicate"},
        QStringList{"eval", "/nonexistent/pairs.txt"}}) {
    const Run r = runPare(args);
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err.trimmed().split('\n').size(), 1);
    QVERIFY(r.err.startsWith("pare: error: "));
  }
#ifdef PARE_WITH_TORCH
  if (std::filesystem::exists(test::sharedDir() / "3dmatch-demo-geotr/ref.npy")) {
    const Run r = runPare({"register", demo("src.npy"), demo("ref.npy"), "--engine", "parenet",
                           "--weights", "random", "--verify-starts", "0"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--verify-starts must be between 1 and"), qPrintable(r.err));
  }
#endif
}

void TestCli::evalPairsFile() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  QTemporaryDir dir;
  const QString csv = dir.filePath("rows.csv");
  const QString pairs =
      QString::fromStdString((test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt").string());
  const Run r =
      runPare({"eval", pairs, "--engine", "fpfh", "--limit", "2", "--csv", csv, "--quiet"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  const auto m = QRegularExpression(R"(TR \(RE < 15 deg, TE < 0.3 m\): (\d+)/(\d+))").match(r.out);
  QVERIFY2(m.hasMatch(), qPrintable(r.out));
  QCOMPARE(m.captured(2).toInt(), 2);
  QCOMPARE(m.captured(1).toInt(), 2);  // both 3DMatch pairs (79 %, 48 % overlap) register
  QVERIFY(r.out.contains("median RE"));
  QFile f(csv);
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QStringList rows = QString::fromUtf8(f.readAll()).trimmed().split('\n');
  QCOMPARE(rows.size(), 3);  // header + 2 pairs
  QVERIFY(rows[1].startsWith("cloud_bin_1->cloud_bin_0,"));
  // The ground-truth-free confidence: both pairs register with many, well separated inliers.
  QVERIFY(rows[0].endsWith(",confidence"));
  QVERIFY2(rows[1].endsWith(",high") && rows[2].endsWith(",high"), qPrintable(rows.join('\n')));
  QVERIFY2(r.out.contains("confidence: high 2 (2 OK)"), qPrintable(r.out));
}

void TestCli::evalRotatedSourceKeepsGroundTruthFrame() {
  // The rotated benchmark turns the source by a large random rotation; FPFH is rotation
  // invariant, so the pair still registers, and RE/TE are measured against the pair's own GT
  // (a frame mix-up would show as an RE of tens of degrees).
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const QString pairs =
      QString::fromStdString((test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt").string());
  const Run r = runPare(
      {"eval", pairs, "--engine", "fpfh", "--limit", "1", "--rotate-source", "3", "--quiet"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  const auto m = QRegularExpression(R"(RE +([0-9.]+) deg +TE +([0-9.]+) m)").match(r.out);
  QVERIFY2(m.hasMatch(), qPrintable(r.out));
  QVERIFY2(m.captured(1).toDouble() < 5.0 && m.captured(2).toDouble() < 0.15, qPrintable(r.out));
  QVERIFY(runPare({"eval", pairs, "--rotate-source", "-1"}).exitCode == 2);
}

void TestCli::evalReportsUnreadablePairAsFailure() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  QTemporaryDir dir;
  const QString pairs = dir.filePath("pairs.txt");
  writeBytes(pairs, (demo("src.npy") + " " + demo("ref.npy") +
                     " 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n" + dir.filePath("gone.ply") + " " +
                     demo("ref.npy") + " 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n")
                        .toStdString());
  const Run r = runPare({"eval", pairs, "--engine", "icp", "--quiet"});
  QCOMPARE(r.exitCode, 0);
  QVERIFY2(r.out.contains("ERROR") && r.out.contains("gone.ply"), qPrintable(r.out));
  QVERIFY(r.out.contains("summary: engine icp, 2 pairs"));
  QVERIFY2(r.err.contains("gone.ply"), qPrintable(r.err));  // a typo must be visible on stderr too
}

void TestCli::outputsAreCheckedFirstAndWrittenTogether() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  QTemporaryDir dir;
  const QString txt = dir.filePath("T.txt"), json = dir.filePath("r.json");
  // An unwritable --out: refused before the registration runs, and no other output appears.
  Run r = runPare({"register", demo("src.npy"), demo("ref.npy"), "--out", "/nonexistent-dir/a.ply",
                   "--out-transform", txt, "--json", json, "--quiet"});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains("/nonexistent-dir") && r.err.trimmed().split('\n').size() == 1,
           qPrintable(r.err));
  QVERIFY2(!r.out.contains("engine:"), qPrintable(r.out));  // nothing ran
  QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::NoDotAndDotDot).size(), 0);
  // A cloud output that is not .ply would be PLY bytes under another name: refused.
  r = runPare(
      {"register", demo("src.npy"), demo("ref.npy"), "--out", dir.filePath("a.pcd"), "--quiet"});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains("a.pcd") && r.err.contains(".ply"), qPrintable(r.err));
  QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::NoDotAndDotDot).size(), 0);
}

void TestCli::transformOutputFollowsItsExtension() {
  // --out-transform T.npy / T.json write those formats, so --init reads them back.
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  QTemporaryDir dir;
  for (const char* name : {"T.npy", "T.json"}) {
    const QString file = dir.filePath(name);
    Run r = runPare({"register", demo("src.npy"), demo("ref.npy"), "--engine", "fpfh",
                     "--out-transform", file, "--quiet"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const Eigen::Isometry3d T = io::readTransform(file.toStdString());
    PARE_EXPECT_POSE_NEAR(io::readTransform(demo("gt.npy").toStdString()), T, 3.0, 0.15);
    r = runPare({"register", demo("src.npy"), demo("ref.npy"), "--engine", "icp", "--init", file,
                 "--quiet"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  }
}

void TestCli::evalWithoutPairsGivesExit2() {
  QTemporaryDir dir;
  const QString pairs = dir.filePath("pairs.txt");
  writeBytes(pairs, "# only a comment\n\n");
  const Run r = runPare({"eval", pairs, "--quiet"});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains("no pairs"), qPrintable(r.err));
}

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"

void TestCli::bundledModelAndDefaultEngine() {
#ifndef PARE_WITH_TORCH
  QSKIP("built without LibTorch: pare has no PARE-Net engine");
#else
  // Without --engine, pare runs FPFH unless a PARE-Net option is given or a bundled model is
  // declared fit for the default (kBundledModelIsDefault): then auto; `--engine parenet` finds
  // the bundled model without --weights (the 5 cm indoor model stands in for the 3dmatch one);
  // an explicit --config needs its own model file.
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  QTemporaryDir resources;
  QVERIFY(QDir(resources.path()).mkpath("models"));
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("PARE_RESOURCES", resources.path());
  const QStringList pair{"register", demo("src.npy"), demo("ref.npy"), "--quiet"};
  Run r = runPare(pair, env);
  QVERIFY2(r.exitCode == 0 && r.out.contains("engine: fpfh"), qPrintable(r.out + r.err));

  const QString model = resources.filePath("models/parenet-3dmatch-5cm.pt");
  saveParenetModel(*makeParenetModel(parenetConfigByName("3dmatch-5cm")), model.toStdString());
  // Random weights: a wrong pose (exit 1) is fine, the engine and the model are the point.
  r = runPare(pair, env);
  const char* expected = pare::kBundledModelIsDefault ? "engine: auto" : "engine: fpfh";
  QVERIFY2((r.exitCode == 0 || r.exitCode == 1) && r.out.contains(expected),
           qPrintable(r.out + r.err));
  r = runPare(pair + QStringList{"--engine", "parenet"}, env);
  QVERIFY2((r.exitCode == 0 || r.exitCode == 1) && r.out.contains("engine: parenet"),
           qPrintable(r.out + r.err));
  QVERIFY2(r.out.contains("note: model " + model + ", config 3dmatch-5cm"), qPrintable(r.out));

  r = runPare(pair + QStringList{"--config", "3dmatch"}, env);
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains("parenet-3dmatch.pt is absent"), qPrintable(r.err));
  r = runPare(pair + QStringList{"--engine", "fpfh"}, env);
  QVERIFY2(r.exitCode == 0 && r.out.contains("engine: fpfh"), qPrintable(r.out + r.err));
#endif
}

void TestCli::defaultEngineFollowsTheScale() {
#ifndef PARE_WITH_TORCH
  QSKIP("built without LibTorch: pare has no PARE-Net engine");
#else
  // Two 15 cm bunny scans: the bundled model would see one superpoint. Without --engine, register
  // runs auto, which runs FPFH alone and says why; --engine parenet refuses, with the reason.
  if (!pare::kBundledModelIsDefault || pare::defaultIndoorModelFile(test::resourcesDir()).empty()) {
    QSKIP("no bundled PARE-Net model is the default");
  }
  PARE_REQUIRE_SHARED("stanford-bunny/bun045.ply");
  const QString dir = QString::fromStdString((test::sharedDir() / "stanford-bunny").string());
  const QStringList pair{"register", dir + "/bun045.ply", dir + "/bun000.ply", "--quiet"};
  Run r = runPare(pair);
  QVERIFY2(r.exitCode == 0 && r.out.contains("engine: auto"), qPrintable(r.out + r.err));
  QVERIFY2(QRegularExpression(
               "note: auto: FPFH alone: the source cloud gives about [0-3] superpoints at the "
               "0.4 m voxel")
               .match(r.out)
               .hasMatch(),
           qPrintable(r.out));
  r = runPare(pair + QStringList{"--engine", "parenet"});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains("superpoints") && r.err.contains("--engine fpfh"), qPrintable(r.err));
  // The room-scale demo pair runs both engines: no such note, and one saying whose candidate won.
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  QTemporaryDir out;
  const QString json = out.filePath("r.json");
  r = runPare({"register", demo("src.npy"), demo("ref.npy"), "--quiet", "--gt", demo("gt.npy"),
               "--json", json});
  QVERIFY2(r.exitCode == 0 && r.out.contains("engine: auto") && !r.out.contains("FPFH alone"),
           qPrintable(r.out + r.err));
  QFile jsonFile(json);
  QVERIFY(jsonFile.open(QIODevice::ReadOnly));
  const QJsonObject pick = QJsonDocument::fromJson(jsonFile.readAll()).object()["pick"].toObject();
  QVERIFY2(pick["engine"].toString() == "parenet" || pick["engine"].toString() == "fpfh",
           qPrintable(pick["engine"].toString()));
  QVERIFY(pick["support"].toInt() > pick["runner_up_support"].toInt());
  QVERIFY2(QRegularExpression("note: auto: (parenet|fpfh)'s candidate won").match(r.out).hasMatch(),
           qPrintable(r.out));
  QVERIFY2(field(r.out, "RE") < 5.0 && field(r.out, "TE") < 0.2, qPrintable(r.out));
#endif
}

void TestCli::benchCancelsAndNamesTheBaseline() {
  // --cancel-after 0: the run must stop at its first progress report and say how long that took.
  // Without Open3D the baseline line must say so, not fail or print a ratio.
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  const QString pair = demo("src.npy") + ":" + demo("ref.npy");
  Run r = runPare({"bench", pair, "--engine", "fpfh", "--cancel-after", "0"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
  QVERIFY2(r.out.contains("status cancelled"), qPrintable(r.out));
  QVERIFY2(
      QRegularExpression(
          "cancel asked at 0.000 s \\(after stage ''\\), seen in '[a-z ]+', run returned [0-9.]+ s "
          "later \\(cancelled\\)")
          .match(r.out)
          .hasMatch(),
      qPrintable(r.out));
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("PARE_PYTHON", "/nonexistent/python3");
  r = runPare({"bench", pair, "--engine", "fpfh"}, env);
  QVERIFY2(r.exitCode == 0 && r.out.contains("status ok"), qPrintable(r.out + r.err));
  QVERIFY2(r.out.contains("open3d   baseline not run: no Open3D for /nonexistent/python3"),
           qPrintable(r.out));
  QVERIFY2(!r.out.contains("x\n"), qPrintable(r.out));
}

void TestCli::trainStopsCleanlyOnSignal_data() {
  QTest::addColumn<int>("signal");
  QTest::newRow("SIGTERM (kill)") << int{SIGTERM};
  QTest::newRow("SIGINT (Ctrl-C)") << int{SIGINT};
}

void TestCli::trainStopsCleanlyOnSignal() {
#ifndef PARE_WITH_TORCH
  QSKIP("built without LibTorch: pare has no trainer");
#else
  // Someone stops a long run with Ctrl-C or kill: it ends after the step it is in, with a
  // checkpoint of that step (not only the last periodic one, here never reached) and last.pt,
  // exits with 128 + the signal, and the next run resumes from that step.
  QFETCH(int, signal);
  QTemporaryDir dir;
  const auto sample = test::resourcesDir() / "sample";
  io::PairEntry pair;
  pair.source = sample / "src.npy";
  pair.target = sample / "ref.npy";
  pair.labels = {"demo"};
  pair.T_target_source = io::readTransform(sample / "gt.npy");
  const QString pairs = dir.filePath("pairs.txt");
  io::writePairsFile(pairs.toStdString(), {pair});
  const QString run = dir.filePath("run");
  const QStringList train{"train", "--config",           "3dmatch-5cm", pairs,       "--out",
                          run,     "--checkpoint-every", "1000",        "--threads", "1"};
  QProcess p;
  // A background job inherits an ignored SIGINT (which pare then keeps ignoring); the test
  // decides the child's disposition itself.
  p.setChildProcessModifier([] { std::signal(SIGINT, SIG_DFL); });
  p.start(PARE_CLI, train + QStringList{"--iterations", "1000"});
  QVERIFY(p.waitForStarted());
  QByteArray out;
  while (!out.contains("[2/1000]") && p.waitForReadyRead(300000)) out += p.readAllStandardOutput();
  QVERIFY2(out.contains("[2/1000]"), out.constData());
  QCOMPARE(::kill(static_cast<pid_t>(p.processId()), signal), 0);
  QVERIFY(p.waitForFinished(300000));
  out += p.readAllStandardOutput();
  QCOMPARE(p.exitStatus(), QProcess::NormalExit);
  QCOMPARE(p.exitCode(), 128 + signal);
  const auto m =
      QRegularExpression(R"(stopping after iteration (\d+))").match(QString::fromUtf8(out));
  QVERIFY2(m.hasMatch(), out.constData());
  const int stoppedAt = m.captured(1).toInt();
  QVERIFY(stoppedAt >= 2 && stoppedAt < 1000);
  QVERIFY2(QFile::exists(run + QString("/checkpoint-%1.pt").arg(stoppedAt)), out.constData());
  QVERIFY(QFile::exists(run + "/last.pt"));
  QFile state(run + "/checkpoint.state");
  QVERIFY(state.open(QIODevice::ReadOnly));
  QVERIFY2(QString::fromUtf8(state.readAll()).contains(QString("\niteration %1\n").arg(stoppedAt)),
           "state of another step");

  const Run r =
      runPare(train + QStringList{"--iterations", QString::number(stoppedAt + 1), "--quiet"});
  QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
  QVERIFY2(r.out.contains(QString("resumed from iteration %1").arg(stoppedAt)), qPrintable(r.out));
#endif
}
