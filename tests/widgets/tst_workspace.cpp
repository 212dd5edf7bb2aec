// Workspace files: JSON round trip (transforms bit-identical), settings, relative paths,
// errors that name the file, and restoring a session from the bundled sample.

#include <pare/error.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/workspace.hpp>

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QUndoStack>

#include <cstring>

#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

namespace {

using pare::ui::Workspace;

bool identical(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

/// Awkward doubles: no short decimal form, tiny and large magnitudes.
Eigen::Isometry3d awkwardPose(int seed) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.1 + seed / 3.0,
                             Eigen::Vector3d(1.0 / 3.0, std::sqrt(2.0), M_PI).normalized()));
  T.pretranslate(Eigen::Vector3d(1e-17 * seed, 12345.678901234567 / (seed + 1), -1.0 / 7.0));
  return T;
}

Workspace sampleWorkspace() {
  Workspace w;
  w.sourcePath = QStringLiteral("/data/scene/cloud_bin_6.ply");
  w.targetPath = QStringLiteral("/data/scene/cloud_bin_0.ply");
  w.groundTruthPath = QStringLiteral("/data/scene/gt.txt");
  for (int i = 0; i < 4; ++i) {
    w.history.push_back({QStringLiteral("step %1 \u00b0").arg(i), awkwardPose(i), nullptr, -1});
  }
  w.historyIndex = 2;
  w.engineSettings.engine = "icp";
  const pare::Catalogue& c = pare::ui::engineCatalogue();
  c.set(w.engineSettings, "fpfh", "voxel_size", 0.0375);
  c.set(w.engineSettings, "fpfh", "seed", std::int64_t{2147483647});
  c.set(w.engineSettings, "fpfh", "mutual_filter", false);
  c.set(w.engineSettings, "fpfh", "adapt_voxel", false);  // the default is true
  c.set(w.engineSettings, "icp", "distance_fixed", true);
  c.set(w.engineSettings, "icp", "method", std::string("gicp"));
  c.set(w.engineSettings, "icp", "max_correspondence_distance", 0.123456789);
  c.set(w.engineSettings, "parenet", "weights", std::string("/models/run 7/best.pt"));
  c.set(w.engineSettings, "parenet", "config", std::string("3dmatch-5cm"));
  c.set(w.engineSettings, "parenet", "reference_knn_order", true);
  c.set(w.engineSettings, "parenet", "num_threads", std::int64_t{3});
  c.set(w.engineSettings, "parenet", "verify_with_icp", false);
  c.set(w.engineSettings, "parenet", "verify_starts", std::int64_t{40});
  c.set(w.engineSettings, "parenet", "grid_placements", std::int64_t{5});
  c.set(w.engineSettings, "auto", "grid_placements", std::int64_t{2});
  w.viewConfig.mode = pare::ui::ViewMode::SideBySide;
  w.viewConfig.colorMode = pare::ui::ColorMode::Height;
  w.viewConfig.pointSize = 3.5f;
  w.viewConfig.inlierRadius = 0.075;
  w.viewConfig.layerVisible = {true, false, true, true, false, true};
  return w;
}

}  // namespace

class TestWorkspace : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void jsonRoundTripIsExact();
  void missingSettingsKeepDefaults();
  void invalidJsonIsRejected();
  void nonRigidTransformIsRejected();
  void fileRoundTripAndRelativePaths();
  void missingFileNamesIt();
  void sessionSaveAndRestore();
  void restoreFailureLeavesSessionUnchanged();
  void engineResultsSurviveTheWorkspace();
};

void TestWorkspace::jsonRoundTripIsExact() {
  const Workspace original = sampleWorkspace();
  const Workspace back =
      pare::ui::workspaceFromJson(pare::ui::workspaceToJson(original), QStringLiteral("test"));
  QCOMPARE(back.sourcePath, original.sourcePath);
  QCOMPARE(back.targetPath, original.targetPath);
  QCOMPARE(back.groundTruthPath, original.groundTruthPath);
  QCOMPARE(back.historyIndex, 2);
  QCOMPARE(back.history.size(), original.history.size());
  for (std::size_t i = 0; i < back.history.size(); ++i) {
    QCOMPARE(back.history[i].label, original.history[i].label);
    QVERIFY2(identical(back.history[i].T_target_source, original.history[i].T_target_source),
             qPrintable(QStringLiteral("history entry %1 changed").arg(i)));
  }
  const pare::Catalogue& c = pare::ui::engineCatalogue();
  QCOMPARE(back.engineSettings.engine, std::string("icp"));
  QVERIFY(back.engineSettings == original.engineSettings);
  const pare::FpfhRansacConfig fpfh = pare::ui::fpfhConfig(back.engineSettings);
  const pare::IcpConfig icp = pare::ui::icpConfig(back.engineSettings);
  const pare::ParenetEngineConfig parenet =
      pare::parenetEngineConfig(back.engineSettings.of("parenet"));
  QCOMPARE(fpfh.voxelSize, 0.0375);
  QCOMPARE(fpfh.adaptVoxel, false);
  QCOMPARE(icp.adaptVoxel, true);
  QCOMPARE(icp.distanceFixed, true);
  QCOMPARE(fpfh.seed, std::uint64_t{2147483647});
  QCOMPARE(fpfh.mutualFilter, false);
  QCOMPARE(fpfh.maxIterations, pare::FpfhRansacConfig{}.maxIterations);
  QCOMPARE(icp.method, pare::IcpMethod::Gicp);
  QCOMPARE(icp.maxCorrespondenceDistance, 0.123456789);
  QCOMPARE(pare::ui::parenetModelFile(back.engineSettings),
           std::filesystem::path("/models/run 7/best.pt"));
  QCOMPARE(pare::optionText(c.value(back.engineSettings, "parenet", "config")),
           std::string("3dmatch-5cm"));
  QCOMPARE(parenet.referenceKnnOrder, true);
  QCOMPARE(parenet.numThreads, 3);
  QCOMPARE(parenet.verifyWithIcp, false);
  QCOMPARE(parenet.verifyCandidates, 40);
  QCOMPARE(parenet.gridPlacements, 5);
  QCOMPARE(parenet.voxelizeInput, pare::ParenetEngineConfig{}.voxelizeInput);
  QCOMPARE(pare::optionInt(c.value(back.engineSettings, "auto", "grid_placements")),
           std::int64_t{2});
  QVERIFY(back.viewConfig == original.viewConfig);
}

void TestWorkspace::missingSettingsKeepDefaults() {
  const QByteArray json = R"({"format": "pare-workbench-workspace", "version": 1,
                              "source": "a.ply", "target": "b.ply"})";
  const Workspace w = pare::ui::workspaceFromJson(json, QStringLiteral("minimal"));
  QCOMPARE(w.sourcePath, QStringLiteral("a.ply"));
  QVERIFY(w.history.empty());
  QVERIFY(w.viewConfig == pare::ui::ViewConfig{});
  QCOMPARE(pare::ui::fpfhConfig(w.engineSettings).voxelSize, pare::FpfhRansacConfig{}.voxelSize);
  QVERIFY(w.engineSettings.values.empty());
  QCOMPARE(w.engineSettings.engine, std::string());  // the catalogue's default engine
}

void TestWorkspace::invalidJsonIsRejected() {
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput,
                           pare::ui::workspaceFromJson("{not json", QStringLiteral("x")));
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::ui::workspaceFromJson(R"({"format": "other", "version": 1})", QStringLiteral("x")));
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::ui::workspaceFromJson(R"({"format": "pare-workbench-workspace", "version": 99})",
                                  QStringLiteral("x")));
  // An engine option of the wrong type or out of range names the file and the option; an
  // option this version does not know (a newer file's) is skipped; a seed written as text (as
  // older versions did) is read.
  const auto engineJson = [](const char* engine) {
    return QByteArray(R"({"format": "pare-workbench-workspace", "version": 1, "engine": )") +
           engine + "}";
  };
  for (const char* bad : {R"({"fpfh": {"voxel_size": "five"}})", R"({"fpfh": {"voxel_size": -1}})",
                          R"({"icp": {"method": "magic"}})",
                          R"({"parenet": {"grid_placements": 2.5}})", R"({"name": "nope"})"}) {
    try {
      (void)pare::ui::workspaceFromJson(engineJson(bad), QStringLiteral("w.json"));
      QFAIL(bad);
    } catch (const pare::InvalidInput& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.startsWith(QStringLiteral("w.json: engine.")), qPrintable(what));
    }
  }
  const Workspace w = pare::ui::workspaceFromJson(
      engineJson(R"({"fpfh": {"seed": "77", "future_option": 3}, "future_engine": {"x": 1}})"),
      QStringLiteral("w"));
  QCOMPARE(pare::ui::fpfhConfig(w.engineSettings).seed, std::uint64_t{77});
}

void TestWorkspace::nonRigidTransformIsRejected() {
  const QByteArray json = R"({"format": "pare-workbench-workspace", "version": 1,
      "history": {"index": 0, "entries": [{"label": "bad",
      "T_target_source": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]}})";
  try {
    (void)pare::ui::workspaceFromJson(json, QStringLiteral("ws.json"));
    QFAIL("a scaled matrix was accepted");
  } catch (const pare::InvalidInput& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(QStringLiteral("ws.json")), error.what());
  }
}

void TestWorkspace::fileRoundTripAndRelativePaths() {
  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("sub/ws.json"));
  QVERIFY(QDir().mkpath(dir.filePath(QStringLiteral("sub"))));
  Workspace w = sampleWorkspace();
  w.sourcePath = QStringLiteral("clouds/src.ply");  // relative: resolved against sub/
  pare::ui::saveWorkspaceFile(file, w);
  QCOMPARE(QDir(dir.filePath(QStringLiteral("sub"))).entryList(QDir::Files),
           QStringList{QStringLiteral("ws.json")});  // no temporary left behind
  const Workspace back = pare::ui::loadWorkspaceFile(file);
  QCOMPARE(back.sourcePath, QDir::cleanPath(dir.filePath(QStringLiteral("sub/clouds/src.ply"))));
  QCOMPARE(back.targetPath, w.targetPath);
  QVERIFY(identical(back.history[3].T_target_source, w.history[3].T_target_source));
}

void TestWorkspace::missingFileNamesIt() {
  QTemporaryDir dir;
  const QString missing = dir.filePath(QStringLiteral("none.json"));
  try {
    (void)pare::ui::loadWorkspaceFile(missing);
    QFAIL("a missing workspace was read");
  } catch (const pare::IoError& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(missing), error.what());
  }
  QFile broken(dir.filePath(QStringLiteral("broken.json")));
  QVERIFY(broken.open(QIODevice::WriteOnly));
  broken.write("[1, 2");
  broken.close();
  QVERIFY_THROWS_EXCEPTION(pare::IoError, (void)pare::ui::loadWorkspaceFile(broken.fileName()));
}

void TestWorkspace::sessionSaveAndRestore() {
  pare::ui::Session original;
  Workspace input;
  input.sourcePath = samplePath("src.npy");
  input.targetPath = samplePath("ref.npy");
  input.groundTruthPath = samplePath("gt.npy");
  input.history = {{QStringLiteral("initial"), Eigen::Isometry3d::Identity(), nullptr, -1},
                   {QStringLiteral("manual"), awkwardPose(1), nullptr, -1},
                   {QStringLiteral("accept hypothesis #4"), awkwardPose(2), nullptr, -1}};
  input.historyIndex = 1;
  input.viewConfig.mode = pare::ui::ViewMode::SideBySide;
  pare::ui::applyWorkspace(original, input);
  QCOMPARE(original.source()->size(), std::size_t{15953});
  QCOMPARE(original.target()->size(), std::size_t{18977});
  QVERIFY(original.groundTruth().has_value());
  QVERIFY(identical(original.alignment(), awkwardPose(1)));
  QCOMPARE(original.viewConfig().mode, pare::ui::ViewMode::SideBySide);

  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("ws.json"));
  pare::ui::saveWorkspaceFile(file, pare::ui::captureWorkspace(original));
  pare::ui::Session restored;
  pare::ui::applyWorkspace(restored, pare::ui::loadWorkspaceFile(file));
  QCOMPARE(restored.sourcePath(), QFileInfo(input.sourcePath).absoluteFilePath());
  QCOMPARE(restored.historyIndex(), 1);
  QCOMPARE(restored.undoStack().count(), 2);
  QVERIFY(identical(restored.alignment(), awkwardPose(1)));
  restored.undoStack().redo();
  QVERIFY(identical(restored.alignment(), awkwardPose(2)));
  QVERIFY(identical(*restored.groundTruth(), *original.groundTruth()));
}

void TestWorkspace::restoreFailureLeavesSessionUnchanged() {
  pare::ui::Session session;
  Workspace bad;
  bad.sourcePath = samplePath("src.npy");
  bad.targetPath = QStringLiteral("/nonexistent/cloud.ply");
  try {
    pare::ui::applyWorkspace(session, bad);
    QFAIL("a missing target was accepted");
  } catch (const pare::IoError& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(bad.targetPath), error.what());
  }
  QVERIFY(!session.source());
  QVERIFY(session.sourcePath().isEmpty());
}

void TestWorkspace::engineResultsSurviveTheWorkspace() {
  // A saved failure case reopens as it was: the engine result (matches, hypotheses, confidence,
  // timings) and the hypothesis accepted from it, not only the transforms.
  pare::ui::Session original;
  Workspace input;
  input.sourcePath = samplePath("src.npy");
  input.targetPath = samplePath("ref.npy");
  pare::ui::applyWorkspace(original, input);
  pare::RegistrationResult result;
  result.engine = "fpfh";
  result.T_target_source = awkwardPose(3);
  result.numInliers = 42;
  result.timings = {{"fpfh features", 0.123}, {"fpfh ransac", 0.0456}};
  for (int i = 0; i < 5; ++i) {
    result.pointMatches.push_back({Eigen::Vector3f(0.1f * i, 0.2f, 0.3f),
                                   Eigen::Vector3f(0.4f, 0.5f * i, 0.6f), 0.9f - 0.1f * i, -1});
    pare::Hypothesis h;
    h.T_target_source = awkwardPose(i);
    h.numInliers = 40 - i;
    h.fromMatches = {i};
    result.hypotheses.push_back(h);
  }
  result.winningHypothesis = 0;
  original.applyEngineResult(result);
  QVERIFY(original.acceptHypothesis(2));
  const std::string confidence = original.confidence().summary;

  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("ws.json"));
  pare::ui::saveWorkspaceFile(file, pare::ui::captureWorkspace(original));
  pare::ui::Session restored;
  pare::ui::applyWorkspace(restored, pare::ui::loadWorkspaceFile(file));
  QCOMPARE(restored.undoStack().count(), 2);
  QCOMPARE(restored.state().acceptedHypothesis, 2);
  QVERIFY(identical(restored.alignment(), awkwardPose(2)));
  const pare::RegistrationResult* back = restored.result();
  QVERIFY(back != nullptr);
  QCOMPARE(back->engine, std::string("fpfh"));
  QCOMPARE(back->pointMatches.size(), std::size_t{5});
  QCOMPARE(back->hypotheses.size(), std::size_t{5});
  QVERIFY(identical(back->hypotheses[4].T_target_source, awkwardPose(4)));
  QCOMPARE(back->pointMatches[3].score, 0.9f - 0.3f);
  QCOMPARE(back->timings.size(), std::size_t{2});
  QCOMPARE(back->timings[1].seconds, 0.0456);
  QCOMPARE(restored.confidence().summary, confidence);
  // Both entries show the one result (stored once in the file).
  const auto history = restored.history();
  QVERIFY(history[1].result && history[1].result == history[2].result);
  restored.undoStack().undo();
  QCOMPARE(restored.state().acceptedHypothesis, -1);
  QVERIFY(restored.result() != nullptr);
  QVERIFY(identical(restored.alignment(), awkwardPose(3)));
  // A damaged result names the file and the entry.
  QFile f(file);
  QVERIFY(f.open(QIODevice::ReadOnly));
  QByteArray text = f.readAll();
  f.close();
  text.replace("\"status\": \"ok\"", "\"status\": \"sideways\"");
  try {
    (void)pare::ui::workspaceFromJson(text, QStringLiteral("ws.json"));
    QFAIL("a damaged result was accepted");
  } catch (const pare::InvalidInput& error) {
    QVERIFY2(QString::fromUtf8(error.what()).startsWith(QStringLiteral("ws.json: result 0")),
             error.what());
  }
}

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QApplication app(argc, argv);
  TestWorkspace test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_workspace.moc"
