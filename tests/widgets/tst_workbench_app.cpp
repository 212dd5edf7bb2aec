// The pare-workbench executable end to end: --screenshot on the bundled sample (with and
// without --run) and the error path. Needs a display (run under xvfb-run).

#include <pare/resources.hpp>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>

#include <array>
#include <cstdint>
#include <cstdlib>

#include "test_support.hpp"

namespace {

using Rgb = std::array<std::uint8_t, 3>;
constexpr Rgb kSourceColor{255, 160, 0};  // pare::ui::CloudView::kSourceColor
constexpr Rgb kTargetColor{0, 110, 255};  // pare::ui::CloudView::kTargetColor

struct Run {
  int exitCode = -1;
  bool finished = false;
  QString out;
  QString err;
};

Run runWorkbench(const QStringList& arguments, int timeoutMs) {
  QProcess process;
  // A private runtime dir keeps Qt's "XDG_RUNTIME_DIR not set" warning out of stderr.
  static QTemporaryDir runtimeDir;
  QFile::setPermissions(runtimeDir.path(),
                        QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.insert(QStringLiteral("XDG_RUNTIME_DIR"), runtimeDir.path());
  process.setProcessEnvironment(environment);
  process.start(QStringLiteral(PARE_WORKBENCH), arguments);
  Run run;
  if (!process.waitForStarted(10000)) {
    run.err = process.errorString();
    return run;
  }
  run.finished = process.waitForFinished(timeoutMs);
  if (!run.finished) {
    process.kill();
    process.waitForFinished(5000);
  }
  run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
  run.out = QString::fromLocal8Bit(process.readAllStandardOutput());
  run.err = QString::fromLocal8Bit(process.readAllStandardError());
  return run;
}

int countNear(const QImage& image, const Rgb& color, int tolerance = 12) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  int count = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const QRgb p = rgb.pixel(x, y);
      count += (std::abs(qRed(p) - color[0]) <= tolerance &&
                std::abs(qGreen(p) - color[1]) <= tolerance &&
                std::abs(qBlue(p) - color[2]) <= tolerance)
                   ? 1
                   : 0;
    }
  }
  return count;
}

QString describe(const Run& run) {
  return QStringLiteral("exit %1 (finished %2)\nstdout: %3\nstderr: %4")
      .arg(run.exitCode)
      .arg(run.finished)
      .arg(run.out, run.err);
}

/// Non-empty lines of @p text.
QStringList lines(const QString& text) { return text.split(QLatin1Char('\n'), Qt::SkipEmptyParts); }

}  // namespace

class TestWorkbenchApp : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase();
  void screenshotOfBundledSample();
  void screenshotAfterRegistration();
  void missingInputFileFails();
  void wrongArgumentCountFails();
  void benchRenderPrintsFramesPerSecond();

private:
  void verifyScreenshot(const QString& png);

  QTemporaryDir dir_;
};

void TestWorkbenchApp::initTestCase() {
  QVERIFY(dir_.isValid());
  QVERIFY2(QFileInfo::exists(QStringLiteral(PARE_WORKBENCH)), PARE_WORKBENCH);
}

void TestWorkbenchApp::verifyScreenshot(const QString& png) {
  QVERIFY2(QFileInfo::exists(png), qPrintable(png));
  const QImage image(png);
  QVERIFY(!image.isNull());
  QCOMPARE(image.size(), QSize(1280, 800));
  const int source = countNear(image, kSourceColor);
  const int target = countNear(image, kTargetColor);
  QVERIFY2(
      source > 2000 && target > 2000,
      qPrintable(QStringLiteral("source pixels %1, target pixels %2").arg(source).arg(target)));
}

void TestWorkbenchApp::screenshotOfBundledSample() {
  const QString png = dir_.filePath(QStringLiteral("sample.png"));
  const Run run = runWorkbench({QStringLiteral("--screenshot"), png}, 120000);
  QVERIFY2(run.finished && run.exitCode == 0, qPrintable(describe(run)));
  verifyScreenshot(png);
}

void TestWorkbenchApp::screenshotAfterRegistration() {
  const QString png = dir_.filePath(QStringLiteral("registered.png"));
  const Run run =
      runWorkbench({QStringLiteral("--run"), QStringLiteral("--screenshot"), png}, 600000);
  QVERIFY2(run.finished && run.exitCode == 0, qPrintable(describe(run)));
  // After a run with a pose the points are coloured by their distance to the other cloud: the
  // overlap green (within a quarter of the radius), the rest grey; no cloud colour is left.
  const QImage image = QImage(png).convertToFormat(QImage::Format_RGB32);
  QVERIFY(!image.isNull());
  int green = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      green += (qGreen(p) > 170 && qRed(p) < 150 && qBlue(p) < 110) ? 1 : 0;
    }
  }
  const int grey = countNear(image, {105, 105, 115});
  qInfo("after the run: %d close-green pixels, %d grey", green, grey);
  QVERIFY2(green > 5000 && grey > 5000, qPrintable(QStringLiteral("%1 / %2").arg(green).arg(grey)));
  // stdout carries the status line: "<engine>: ok · N inliers · T s · RE x° TE y cm" (a unit that
  // fits). The engine is the default a user gets: auto (PARE-Net and FPFH) with the bundled model,
  // else FPFH.
  const QString expected =
      pare::kBundledModelIsDefault ? QStringLiteral("auto: ok") : QStringLiteral("fpfh: ok");
  QVERIFY2(run.out.contains(expected, Qt::CaseInsensitive), qPrintable(describe(run)));
  const QRegularExpression errors(QStringLiteral("RE ([0-9.]+)\u00b0 TE ([0-9.]+) (mm|cm|m)\\b"));
  const auto match = errors.match(run.out);
  QVERIFY2(match.hasMatch(), qPrintable(describe(run)));
  const double unit = match.captured(3) == QLatin1String("mm")   ? 0.001
                      : match.captured(3) == QLatin1String("cm") ? 0.01
                                                                 : 1.0;
  // 3DMatch success thresholds (RE < 15 deg, TE < 0.3 m) on the bundled, well-overlapping pair.
  QVERIFY2(match.captured(1).toDouble() < 15.0 && match.captured(2).toDouble() * unit < 0.3,
           qPrintable(describe(run)));
}

void TestWorkbenchApp::missingInputFileFails() {
  const QString missing = dir_.filePath(QStringLiteral("no_such_cloud.ply"));
  const QString target =
      QString::fromStdString((pare::test::resourcesDir() / "sample" / "ref.npy").string());
  const QString png = dir_.filePath(QStringLiteral("missing.png"));
  const Run run = runWorkbench({missing, target, QStringLiteral("--screenshot"), png}, 60000);
  QVERIFY2(run.finished && run.exitCode == 2, qPrintable(describe(run)));
  const QStringList errLines = lines(run.err);
  QVERIFY2(errLines.size() == 1, qPrintable(describe(run)));
  QVERIFY2(errLines.first().contains(missing), qPrintable(describe(run)));
  QVERIFY(!QFileInfo::exists(png));
}

void TestWorkbenchApp::wrongArgumentCountFails() {
  const QString png = dir_.filePath(QStringLiteral("args.png"));
  const Run run =
      runWorkbench({QStringLiteral("only_one.ply"), QStringLiteral("--screenshot"), png}, 60000);
  QVERIFY2(run.finished && run.exitCode == 2, qPrintable(describe(run)));
  QCOMPARE(lines(run.err).size(), 1);
  QVERIFY(!QFileInfo::exists(png));
}

void TestWorkbenchApp::benchRenderPrintsFramesPerSecond() {
  // The figures are a benchmark (README); this only checks the mode runs and reports both.
  const Run run = runWorkbench(
      {QStringLiteral("--bench-render"), QStringLiteral("--bench-frames"), QStringLiteral("3")},
      120000);
  QVERIFY2(run.finished && run.exitCode == 0, qPrintable(describe(run)));
  const QRegularExpression full(QStringLiteral("full detail: +([0-9.]+) fps +\\((\\d+) points"));
  const QRegularExpression lod(
      QStringLiteral("interacting \\(LOD \\d+\\): +([0-9.]+) fps +\\((\\d+) points"));
  const auto f = full.match(run.out);
  const auto l = lod.match(run.out);
  QVERIFY2(f.hasMatch() && l.hasMatch(), qPrintable(describe(run)));
  QVERIFY(f.captured(1).toDouble() > 0.0 && l.captured(1).toDouble() > 0.0);
  QCOMPARE(f.captured(2).toInt(), 15953 + 18977);  // the bundled pair, every point
  QVERIFY(l.captured(2).toInt() <= f.captured(2).toInt());
  const Run bad = runWorkbench(
      {QStringLiteral("--bench-render"), QStringLiteral("--bench-frames"), QStringLiteral("zero")},
      60000);
  QVERIFY2(bad.finished && bad.exitCode == 2 && bad.err.contains(QStringLiteral("--bench-frames")),
           qPrintable(describe(bad)));
}

QTEST_GUILESS_MAIN(TestWorkbenchApp)

#include "tst_workbench_app.moc"
