// Exports: aligned / merged PLY with colours, the 4x4 text at full precision (reads back
// bit-identical), JSON, the 3DMatch .log entry format, atomic writes, the clipboard.

#include <pare/error.hpp>
#include <pare/eval/threedmatch.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/exports.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/session.hpp>

#include <QApplication>
#include <QClipboard>
#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <cstring>
#include <memory>

#include "test_support.hpp"

namespace {

using pare::ui::ExportKind;

bool identical(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

Eigen::Isometry3d awkwardPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.7853981633974483 / 3.0,
                             Eigen::Vector3d(1.0 / 3.0, std::sqrt(2.0), -M_PI).normalized()));
  T.pretranslate(Eigen::Vector3d(0.1 + 0.2, -1.0 / 3.0, 1e-9 / 7.0));
  return T;
}

std::shared_ptr<pare::PointCloud> cloud(int n, float x0, bool withColors) {
  auto c = std::make_shared<pare::PointCloud>();
  for (int i = 0; i < n; ++i) {
    c->points.emplace_back(x0 + 0.01f * static_cast<float>(i), 0.5f, -0.25f);
    if (withColors) {
      c->colors.push_back({static_cast<std::uint8_t>(i), 7, 200});
    }
  }
  return c;
}

QStringList filesIn(const QTemporaryDir& dir) { return QDir(dir.path()).entryList(QDir::Files); }

QByteArray readAll(const QString& path) {
  QFile file(path);
  return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

}  // namespace

class TestExports : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void transformTextReadsBackBitIdentical();
  void transformJsonReadsBackBitIdentical();
  void alignedSourceIsTheMovedSource();
  void mergedPlyKeepsDisplayColours();
  void mergedPlyKeepsOwnColours();
  void logEntryFormat();
  void logEntryIdsFromFileNames();
  void logEntryReadsBackWithTheCoreReader();
  void resultJsonNeedsAResult();
  void failedWriteLeavesNothingBehind();
  void copiesTheMatrixToTheClipboard();

private:
  std::unique_ptr<pare::ui::Session> session_;
  std::unique_ptr<QTemporaryDir> dir_;
};

void TestExports::init() {
  dir_ = std::make_unique<QTemporaryDir>();
  session_ = std::make_unique<pare::ui::Session>();
  session_->setSource(cloud(5, 0.0f, true), QStringLiteral("/x/cloud_bin_6.ply"));
  session_->setTarget(cloud(3, 1.0f, false), QStringLiteral("/x/cloud_bin_0.ply"));
  session_->setManualAlignment(awkwardPose(), QStringLiteral("manual"));
}

void TestExports::transformTextReadsBackBitIdentical() {
  const QString file = dir_->filePath(QStringLiteral("T.txt"));
  pare::ui::exportSession(*session_, ExportKind::TransformText, file.toStdString());
  QVERIFY(identical(pare::io::readTransform(file.toStdString()), awkwardPose()));
  QCOMPARE(filesIn(*dir_), QStringList{QStringLiteral("T.txt")});  // atomic: no temporary left
  const QList<QByteArray> lines = readAll(file).trimmed().split('\n');
  QCOMPARE(lines.size(), 4);
  QCOMPARE(lines[3], QByteArray("0 0 0 1"));
}

void TestExports::transformJsonReadsBackBitIdentical() {
  const QString file = dir_->filePath(QStringLiteral("T.json"));
  pare::ui::exportSession(*session_, ExportKind::TransformJson, file.toStdString());
  QVERIFY(identical(pare::io::readTransform(file.toStdString()), awkwardPose()));
}

void TestExports::alignedSourceIsTheMovedSource() {
  const QString file = dir_->filePath(QStringLiteral("aligned.ply"));
  pare::ui::exportSession(*session_, ExportKind::AlignedSourcePly, file.toStdString());
  const pare::PointCloud back = pare::io::readPly(file.toStdString());
  const pare::PointCloud expected = pare::transformed(*session_->source(), awkwardPose());
  QCOMPARE(back.size(), std::size_t{5});
  for (std::size_t i = 0; i < back.size(); ++i) {
    QCOMPARE(back.points[i], expected.points[i]);  // float32 written and read exactly
  }
  QCOMPARE(back.colors, session_->source()->colors);
}

void TestExports::mergedPlyKeepsDisplayColours() {
  const QString file = dir_->filePath(QStringLiteral("merged.ply"));
  pare::ui::exportSession(*session_, ExportKind::MergedPlyDisplayColors, file.toStdString());
  const pare::PointCloud back = pare::io::readPly(file.toStdString());
  QCOMPARE(back.size(), std::size_t{8});
  QCOMPARE(back.colors.size(), std::size_t{8});
  for (std::size_t i = 0; i < 8; ++i) {
    QVERIFY(back.colors[i] == (i < 5 ? pare::ui::palette::kSource : pare::ui::palette::kTarget));
  }
  QCOMPARE(back.points[5], session_->target()->points[0]);  // the target is not moved
}

void TestExports::mergedPlyKeepsOwnColours() {
  const QString file = dir_->filePath(QStringLiteral("merged_own.ply"));
  pare::ui::exportSession(*session_, ExportKind::MergedPlyOwnColors, file.toStdString());
  const pare::PointCloud back = pare::io::readPly(file.toStdString());
  // The source has RGB of its own; the target has none and gets its display colour.
  for (std::size_t i = 0; i < 5; ++i) {
    QVERIFY(back.colors[i] == session_->source()->colors[i]);
  }
  QVERIFY(back.colors[7] == pare::ui::palette::kTarget);
}

void TestExports::logEntryFormat() {
  const std::string text = pare::ui::formatLogEntry({0, 6, 60}, awkwardPose());
  const QStringList lines =
      QString::fromStdString(text).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
  QCOMPARE(lines.size(), 5);
  QCOMPARE(lines[0], QStringLiteral("0\t6\t60"));
  for (int r = 1; r <= 4; ++r) {
    QCOMPARE(lines[r].split(QLatin1Char('\t')).size(), 4);
  }
  QCOMPARE(lines[4], QStringLiteral("0\t0\t0\t1"));
  // Full precision: each number reads back exactly.
  const double t00 = lines[1].split(QLatin1Char('\t'))[0].toDouble();
  QCOMPARE(std::memcmp(&t00, &awkwardPose().matrix()(0, 0), sizeof(double)), 0);
}

void TestExports::logEntryIdsFromFileNames() {
  const auto config = pare::ui::guessLogEntry(QStringLiteral("/s/cloud_bin_6.ply"),
                                              QStringLiteral("/s/cloud_bin_0.ply"));
  QCOMPARE(config.id0, 0);  // target
  QCOMPARE(config.id1, 6);  // source
  QCOMPARE(config.numFragments, 7);
  const auto fallback = pare::ui::guessLogEntry(QStringLiteral("a.ply"), QStringLiteral("b.ply"));
  QCOMPARE(fallback.id0, 0);
  QCOMPARE(fallback.id1, 1);
}

void TestExports::logEntryReadsBackWithTheCoreReader() {
  const QString file = dir_->filePath(QStringLiteral("est.log"));
  pare::ui::exportSession(*session_, ExportKind::LogEntry, file.toStdString(), {0, 6, 60});
  const auto entries = pare::eval::readGtLog(file.toStdString());
  QCOMPARE(entries.size(), std::size_t{1});
  QCOMPARE(entries[0].id0, 0);
  QCOMPARE(entries[0].id1, 6);
  QCOMPARE(entries[0].numFragments, 60);
  QVERIFY(identical(entries[0].T_target_source, awkwardPose()));
}

void TestExports::resultJsonNeedsAResult() {
  const QString file = dir_->filePath(QStringLiteral("result.json"));
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::ui::exportSession(*session_, ExportKind::ResultJson, file.toStdString()));
  QVERIFY(!QFile::exists(file));
  pare::RegistrationResult result;
  result.engine = "fpfh";
  result.T_target_source = awkwardPose();
  session_->applyEngineResult(result);
  pare::ui::exportSession(*session_, ExportKind::ResultJson, file.toStdString());
  QVERIFY(readAll(file).contains("\"fpfh\""));
}

void TestExports::failedWriteLeavesNothingBehind() {
  // An existing file is left untouched when the export cannot happen...
  const QString existing = dir_->filePath(QStringLiteral("keep.ply"));
  QFile keep(existing);
  QVERIFY(keep.open(QIODevice::WriteOnly));
  keep.write("old contents");
  keep.close();
  pare::ui::Session empty;
  QVERIFY_THROWS_EXCEPTION(
      pare::InvalidInput,
      pare::ui::exportSession(empty, ExportKind::MergedPlyDisplayColors, existing.toStdString()));
  QCOMPARE(readAll(existing), QByteArray("old contents"));
  // ...and a write into a missing folder fails with an IoError naming the file.
  const QString missing = dir_->filePath(QStringLiteral("no/such/dir/T.txt"));
  try {
    pare::ui::exportSession(*session_, ExportKind::TransformText, missing.toStdString());
    QFAIL("wrote into a missing folder");
  } catch (const pare::IoError& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(QStringLiteral("T.txt")), error.what());
  }
  // A target that is a folder cannot be replaced: the write fails and no temporary remains.
  QVERIFY(QDir(dir_->path()).mkdir(QStringLiteral("folder.txt")));
  QVERIFY_THROWS_EXCEPTION(
      pare::IoError,
      pare::ui::exportSession(*session_, ExportKind::TransformText,
                              dir_->filePath(QStringLiteral("folder.txt")).toStdString()));
  QCOMPARE(filesIn(*dir_), QStringList{QStringLiteral("keep.ply")});
}

void TestExports::copiesTheMatrixToTheClipboard() {
  pare::ui::copyMatrixToClipboard(session_->alignment());
  const QString text = QGuiApplication::clipboard()->text();
  if (text.isEmpty()) {
    QSKIP("this platform has no clipboard");
  }
  QCOMPARE(text, QString::fromStdString(pare::io::formatTransform(awkwardPose())));
}

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QApplication app(argc, argv);
  TestExports test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_exports.moc"
