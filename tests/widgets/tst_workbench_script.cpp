// The scriptable pare-workbench flags (--engine, --view, --run, --screenshot), checked on the
// saved screenshots: match lines in green and red. Needs a display (run under xvfb-run).

#include <pare/widgets/palette.hpp>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QProcess>
#include <QTemporaryDir>

#include <cstdlib>

#include "test_support.hpp"

namespace {

namespace palette = pare::ui::palette;

struct Run {
  int exitCode = -1;
  bool finished = false;
  QString out;
  QString err;
};

Run runWorkbench(const QStringList& arguments, int timeoutMs) {
  static QTemporaryDir runtimeDir;  // keeps Qt's XDG_RUNTIME_DIR warning out of stderr
  QFile::setPermissions(runtimeDir.path(),
                        QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.insert(QStringLiteral("XDG_RUNTIME_DIR"), runtimeDir.path());
  QProcess process;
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

int countNear(const QImage& image, const pare::Rgb& color, int tolerance = 10) {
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

}  // namespace

class TestWorkbenchScript : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase();
  void sideBySideScreenshotShowsGreenAndRedMatches();
  void overlayScreenshotShowsMatchLines();
  void engineFlagRunsIcp();
  void badViewIsRejected();
  void badEngineIsRejected();

private:
  QImage screenshot(const QStringList& arguments, const QString& name, Run* run = nullptr);

  QTemporaryDir dir_;
};

void TestWorkbenchScript::initTestCase() {
  QVERIFY(dir_.isValid());
  QVERIFY2(QFileInfo::exists(QStringLiteral(PARE_WORKBENCH)), PARE_WORKBENCH);
}

QImage TestWorkbenchScript::screenshot(const QStringList& arguments, const QString& name,
                                       Run* out) {
  const QString png = dir_.filePath(name);
  const Run run =
      runWorkbench(arguments + QStringList{QStringLiteral("--screenshot"), png}, 600000);
  if (out != nullptr) {
    *out = run;
  }
  if (!run.finished || run.exitCode != 0) {
    qWarning("%s", qPrintable(describe(run)));
    return {};
  }
  const QString keep = qEnvironmentVariable("PARE_TEST_SCREENSHOT_DIR");
  if (!keep.isEmpty()) {
    QFile::copy(png, QDir(keep).filePath(name));
  }
  return QImage(png);
}

void TestWorkbenchScript::sideBySideScreenshotShowsGreenAndRedMatches() {
  Run run;
  // FPFH named: its matches on the bundled pair are the known mix of inliers and outliers.
  const QImage image =
      screenshot({QStringLiteral("--engine"), QStringLiteral("fpfh"), QStringLiteral("--run"),
                  QStringLiteral("--view"), QStringLiteral("side-by-side")},
                 QStringLiteral("side_by_side.png"), &run);
  QVERIFY2(!image.isNull(), qPrintable(describe(run)));
  QCOMPARE(image.size(), QSize(1280, 800));
  const int green = countNear(image, palette::kInlier);
  const int red = countNear(image, palette::kOutlier);
  const int source = countNear(image, palette::kSource);
  const int target = countNear(image, palette::kTarget);
  qInfo("side by side: green %d, red %d, source %d, target %d", green, red, source, target);
  QVERIFY2(green > 500 && red > 500,
           qPrintable(QStringLiteral("green %1 red %2").arg(green).arg(red)));
  QVERIFY(source > 2000 && target > 2000);
  QVERIFY2(run.out.contains(QStringLiteral("fpfh: ok")), qPrintable(describe(run)));
}

void TestWorkbenchScript::overlayScreenshotShowsMatchLines() {
  const QImage image =
      screenshot({QStringLiteral("--engine"), QStringLiteral("fpfh"), QStringLiteral("--run")},
                 QStringLiteral("overlay.png"));
  QVERIFY(!image.isNull());
  // Under ground truth most FPFH matches are outliers: red lines dominate, some green remain.
  const int green = countNear(image, palette::kInlier);
  const int red = countNear(image, palette::kOutlier);
  qInfo("overlay: green %d, red %d", green, red);
  QVERIFY2(red > 500 && green > 20,
           qPrintable(QStringLiteral("green %1 red %2").arg(green).arg(red)));
}

void TestWorkbenchScript::engineFlagRunsIcp() {
  Run run;
  const QImage image =
      screenshot({QStringLiteral("--engine"), QStringLiteral("icp"), QStringLiteral("--run")},
                 QStringLiteral("icp.png"), &run);
  QVERIFY2(!image.isNull(), qPrintable(describe(run)));
  QVERIFY2(run.out.startsWith(QStringLiteral("icp: ")), qPrintable(describe(run)));
  QVERIFY(run.out.contains(QStringLiteral("T_target_source:")));
}

void TestWorkbenchScript::badViewIsRejected() {
  const Run run =
      runWorkbench({QStringLiteral("--view"), QStringLiteral("sideways"),
                    QStringLiteral("--screenshot"), dir_.filePath(QStringLiteral("x.png"))},
                   60000);
  QVERIFY2(run.finished && run.exitCode == 2, qPrintable(describe(run)));
  QVERIFY2(run.err.contains(QStringLiteral("--view")), qPrintable(describe(run)));
  QCOMPARE(run.err.trimmed().count(QLatin1Char('\n')), 0);  // one line
  QVERIFY(!QFileInfo::exists(dir_.filePath(QStringLiteral("x.png"))));
}

void TestWorkbenchScript::badEngineIsRejected() {
  const Run run =
      runWorkbench({QStringLiteral("--engine"), QStringLiteral("magic"), QStringLiteral("--run"),
                    QStringLiteral("--screenshot"), dir_.filePath(QStringLiteral("y.png"))},
                   60000);
  QVERIFY2(run.finished && run.exitCode == 2, qPrintable(describe(run)));
  QVERIFY2(run.err.contains(QStringLiteral("--engine")), qPrintable(describe(run)));
}

QTEST_GUILESS_MAIN(TestWorkbenchScript)

#include "tst_workbench_script.moc"
