// The scriptable pare-workbench flags (--engine, --view, --run, --transform, --colour,
// --screenshot), checked on the saved screenshots: match lines in green and red, distance colours
// that tell the right pose from a wrong one, the colour bar. Needs a display (run under xvfb-run).

#include <pare/io/transform_io.hpp>
#include <pare/widgets/model/match_analysis.hpp>
#include <pare/widgets/palette.hpp>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QProcess>
#include <QTemporaryDir>

#include <cmath>
#include <cstdlib>
#include <fstream>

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

/// Pixels in columns [x0, x1) near @p color.
int countNearIn(const QImage& image, const pare::Rgb& color, int x0, int x1, int tolerance = 12) {
  return countNear(image.copy(x0, 0, x1 - x0, image.height()), color, tolerance);
}

/// The first and last column of the 3D view. Its top rows are bare background: from the
/// window's centre column there, walk left and right to the view's edges.
std::pair<int, int> viewColumns(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  const auto isBackground = [&rgb](int x, int y) {
    const QRgb p = rgb.pixel(x, y);
    return std::abs(qRed(p) - palette::kBackground[0]) < 4 &&
           std::abs(qGreen(p) - palette::kBackground[1]) < 4 &&
           std::abs(qBlue(p) - palette::kBackground[2]) < 4;
  };
  const int centre = rgb.width() / 2;
  int top = 0;
  while (top < rgb.height() / 4 && !isBackground(centre, top)) ++top;
  int left = centre;
  int right = centre;
  while (left > 0 && isBackground(left - 1, top + 2)) --left;
  while (right + 1 < rgb.width() && isBackground(right + 1, top + 2)) ++right;
  return {left, right};
}

/// The 3D view's part of a screenshot.
QImage viewPart(const QImage& image) {
  const auto [left, right] = viewColumns(image);
  return image.copy(left, 0, right - left + 1, image.height());
}

/// Pixels of the distance ramp's near half (green to yellow-green, distance < r / 4).
int countCloseGreen(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  int count = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const QRgb p = rgb.pixel(x, y);
      count += (qGreen(p) > 170 && qRed(p) < 150 && qBlue(p) < 110) ? 1 : 0;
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
  void distanceColoursTellRightFromWrong();
  void colourBarFollowsTheColourMode();
  void colourModesRender();
  void badColourAndTransformAreRejected();

private:
  /// Writes the ground truth of the bundled pair turned 25 deg about z and moved 0.6 m: a wrong
  /// pose of the kind an engine returns.
  QString wrongPoseFile();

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
                  QStringLiteral("--view"), QStringLiteral("side-by-side"),
                  QStringLiteral("--colour"), QStringLiteral("cloud")},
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
      screenshot({QStringLiteral("--engine"), QStringLiteral("fpfh"), QStringLiteral("--run"),
                  QStringLiteral("--colour"), QStringLiteral("cloud")},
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

QString TestWorkbenchScript::wrongPoseFile() {
  const QString path = dir_.filePath(QStringLiteral("wrong.txt"));
  const Eigen::Isometry3d gt =
      pare::io::readTransform(QStringLiteral(PARE_RESOURCES_DIR "/sample/gt.npy").toStdString());
  Eigen::Isometry3d wrong = gt;
  wrong.prerotate(Eigen::AngleAxisd(25.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  wrong.pretranslate(Eigen::Vector3d(0.6, 0.3, 0.0));
  std::ofstream(path.toStdString()) << pare::io::formatTransform(wrong);
  return path;
}

void TestWorkbenchScript::distanceColoursTellRightFromWrong() {
  const QString gt = QStringLiteral(PARE_RESOURCES_DIR "/sample/gt.npy");
  const QImage right = screenshot(
      {QStringLiteral("--transform"), gt, QStringLiteral("--colour"), QStringLiteral("distance")},
      QStringLiteral("distance_right.png"));
  const QImage wrong = screenshot({QStringLiteral("--transform"), wrongPoseFile(),
                                   QStringLiteral("--colour"), QStringLiteral("distance")},
                                  QStringLiteral("distance_wrong.png"));
  QVERIFY(!right.isNull() && !wrong.isNull());
  // The same pair, the same camera: under the right pose the overlap is green, under the wrong
  // one almost every point is grey (no point of the other cloud within r).
  const QImage rightView = viewPart(right);
  const QImage wrongView = viewPart(wrong);
  const int greenRight = countCloseGreen(rightView);
  const int greenWrong = countCloseGreen(wrongView);
  const int greyRight = countNear(rightView, palette::kBeyondRadius, 6);
  const int greyWrong = countNear(wrongView, palette::kBeyondRadius, 6);
  qInfo("close green: right %d wrong %d; grey: right %d wrong %d", greenRight, greenWrong,
        greyRight, greyWrong);
  QVERIFY2(greenRight > 5000 && greenRight > 4 * greenWrong,
           qPrintable(QStringLiteral("green right %1 wrong %2").arg(greenRight).arg(greenWrong)));
  QVERIFY2(greyWrong > greyRight + 5000,
           qPrintable(QStringLiteral("grey right %1 wrong %2").arg(greyRight).arg(greyWrong)));
  // Neither cloud colour is left.
  QCOMPARE(countNear(rightView, palette::kSource, 6), 0);
  QCOMPARE(countNear(rightView, palette::kTarget, 6), 0);
}

void TestWorkbenchScript::colourBarFollowsTheColourMode() {
  const QImage distance = screenshot({QStringLiteral("--colour"), QStringLiteral("distance")},
                                     QStringLiteral("bar_distance.png"));
  const QImage cloud = screenshot({QStringLiteral("--colour"), QStringLiteral("cloud")},
                                  QStringLiteral("bar_cloud.png"));
  QVERIFY(!distance.isNull() && !cloud.isNull());
  // The bar sits at the right edge of the 3D view.
  const auto [viewLeft, viewRight] = viewColumns(distance);
  qInfo("view columns %d-%d", viewLeft, viewRight);
  QVERIFY2(viewRight > viewLeft + 200, "no 3D view background found");
  const int x0 = viewRight - 120;
  const int x1 = viewRight + 1;
  for (const double t : {0.0, 0.5, 1.0}) {
    const pare::Rgb c = pare::ui::distanceRampColor(t);
    const int withBar = countNearIn(distance, c, x0, x1, 14);
    const int without = countNearIn(cloud, c, x0, x1, 14);
    qInfo("ramp %.1f: %d pixels with the bar, %d without", t, withBar, without);
    QVERIFY2(withBar > 150 && without < 20,
             qPrintable(QStringLiteral("t %1: %2 / %3").arg(t).arg(withBar).arg(without)));
  }
  QVERIFY(countNearIn(distance, palette::kBeyondRadius, x0, x1, 6) > 40);  // the beyond swatch
}

void TestWorkbenchScript::colourModesRender() {
  const QImage height = screenshot({QStringLiteral("--colour"), QStringLiteral("height")},
                                   QStringLiteral("height.png"));
  const QImage rgb =
      screenshot({QStringLiteral("--colour"), QStringLiteral("rgb")}, QStringLiteral("rgb.png"));
  QVERIFY(!height.isNull() && !rgb.isNull());
  // Height: the blue-green-yellow ramp, no cloud colours. The bundled pair has no RGB, so rgb
  // draws the plain cloud colours.
  QVERIFY(countNear(viewPart(height), pare::ui::rampColor(0.5), 14) > 500);
  QCOMPARE(countNear(viewPart(height), palette::kSource, 6), 0);
  QVERIFY(countNear(rgb, palette::kSource, 6) > 2000);
  QVERIFY(countNear(rgb, palette::kTarget, 6) > 2000);
}

void TestWorkbenchScript::badColourAndTransformAreRejected() {
  Run run = runWorkbench({QStringLiteral("--colour"), QStringLiteral("rainbow"),
                          QStringLiteral("--screenshot"), dir_.filePath(QStringLiteral("z.png"))},
                         60000);
  QVERIFY2(run.finished && run.exitCode == 2, qPrintable(describe(run)));
  QVERIFY2(run.err.contains(QStringLiteral("--colour")), qPrintable(describe(run)));
  const QString missing = dir_.filePath(QStringLiteral("no-such-transform.txt"));
  run = runWorkbench({QStringLiteral("--transform"), missing, QStringLiteral("--screenshot"),
                      dir_.filePath(QStringLiteral("z.png"))},
                     60000);
  QVERIFY2(run.finished && run.exitCode == 2, qPrintable(describe(run)));
  QVERIFY2(run.err.contains(QStringLiteral("no-such-transform.txt")), qPrintable(describe(run)));
  QVERIFY(!QFileInfo::exists(dir_.filePath(QStringLiteral("z.png"))));
}

QTEST_GUILESS_MAIN(TestWorkbenchScript)

#include "tst_workbench_script.moc"
