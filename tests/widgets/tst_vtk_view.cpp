// The Qt 6 <-> VTK bridge and the cloud view: real OpenGL rendering (run under xvfb-run).

#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QApplication>
#include <QImage>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QRect>
#include <QSignalSpy>
#include <QWheelEvent>

#include <cstdlib>
#include <memory>

#include "test_support.hpp"

namespace {

using pare::Rgb;
using pare::ui::CloudView;

constexpr int kViewWidth = 400;
constexpr int kViewHeight = 300;

/// A regular grid of n x n points on the plane z = @p z, x in [x0, x1], y in [-0.5, 0.5].
pare::PointCloud planeCloud(float x0, float x1, float z, int n = 80) {
  pare::PointCloud cloud;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float u = static_cast<float>(i) / static_cast<float>(n - 1);
      const float v = static_cast<float>(j) / static_cast<float>(n - 1);
      cloud.points.emplace_back(x0 + u * (x1 - x0), v - 0.5f, z);
    }
  }
  return cloud;
}

bool near(QRgb pixel, const Rgb& color, int tolerance = 12) {
  return std::abs(qRed(pixel) - color[0]) <= tolerance &&
         std::abs(qGreen(pixel) - color[1]) <= tolerance &&
         std::abs(qBlue(pixel) - color[2]) <= tolerance;
}

struct PixelCounts {
  int source = 0;
  int target = 0;
  int background = 0;
  int other = 0;
  int total = 0;
};

PixelCounts countPixels(const QImage& image) {
  PixelCounts counts;
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const QRgb pixel = rgb.pixel(x, y);
      if (near(pixel, CloudView::kSourceColor)) {
        ++counts.source;
      } else if (near(pixel, CloudView::kTargetColor)) {
        ++counts.target;
      } else if (near(pixel, CloudView::kBackgroundColor)) {
        ++counts.background;
      } else {
        ++counts.other;
      }
      ++counts.total;
    }
  }
  return counts;
}

/// Fraction of pixels that differ by more than a small tolerance.
double differingFraction(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) {
    return 1.0;
  }
  const QImage ra = a.convertToFormat(QImage::Format_RGB32);
  const QImage rb = b.convertToFormat(QImage::Format_RGB32);
  long differing = 0;
  for (int y = 0; y < ra.height(); ++y) {
    for (int x = 0; x < ra.width(); ++x) {
      const QRgb pa = ra.pixel(x, y);
      const Rgb cb{static_cast<std::uint8_t>(qRed(rb.pixel(x, y))),
                   static_cast<std::uint8_t>(qGreen(rb.pixel(x, y))),
                   static_cast<std::uint8_t>(qBlue(rb.pixel(x, y)))};
      differing += near(pa, cb, 8) ? 0 : 1;
    }
  }
  return static_cast<double>(differing) / (static_cast<double>(ra.width()) * ra.height());
}

/// Bounding box of the pixels close to @p color.
QRect boxOf(const QImage& image, const Rgb& color) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  QRect box;
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      if (near(rgb.pixel(x, y), color)) {
        box |= QRect(x, y, 1, 1);
      }
    }
  }
  return box;
}

/// A left-button drag from @p start to @p end: press, one move, release.
struct Drag {
  Drag(QWidget& w, const QPointF& start, const QPointF& end)
      : press(QEvent::MouseButtonPress, start, w.mapToGlobal(start), Qt::LeftButton, Qt::LeftButton,
              Qt::NoModifier),
        move(QEvent::MouseMove, end, w.mapToGlobal(end), Qt::NoButton, Qt::LeftButton,
             Qt::NoModifier),
        release(QEvent::MouseButtonRelease, end, w.mapToGlobal(end), Qt::LeftButton, Qt::NoButton,
                Qt::NoModifier) {}
  QMouseEvent press;
  QMouseEvent move;
  QMouseEvent release;
};

QString describe(const PixelCounts& c) {
  return QStringLiteral("source %1, target %2, background %3, other %4 of %5")
      .arg(c.source)
      .arg(c.target)
      .arg(c.background)
      .arg(c.other)
      .arg(c.total);
}

}  // namespace

class TestVtkView : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void emptyViewIsBackground();
  void drawsBothCloudsInTheirColours();
  void backgroundAroundTheClouds();
  void sourcePoseMovesOnlyTheSource();
  void orbitChangesTheImage();
  void resetViewRestoresTheImage();
  void panAndZoomChangeTheImage();
  void mouseDragOrbitsAndKeyResets();
  void emptyCloudHidesLayer();
  void survivesReparenting();
  void levelOfDetailWhileInteracting();
  void dragAndWheelAreInteractions();

private:
  QImage render() { return view_->grabFramebuffer(); }
  void showClouds();

  std::unique_ptr<CloudView> view_;
};

void TestVtkView::init() {
  view_ = std::make_unique<CloudView>();
  view_->resize(kViewWidth, kViewHeight);
  view_->show();
  QVERIFY(QTest::qWaitForWindowExposed(view_.get()));
}

void TestVtkView::cleanup() { view_.reset(); }

void TestVtkView::showClouds() {
  view_->setSourceCloud(planeCloud(-1.0f, -0.05f, 0.0f));
  view_->setTargetCloud(planeCloud(0.05f, 1.0f, 0.2f));
  view_->resetView();
}

void TestVtkView::emptyViewIsBackground() {
  const QImage image = render();
  QVERIFY(!image.isNull());
  const PixelCounts counts = countPixels(image);
  QVERIFY2(counts.background == counts.total, qPrintable(describe(counts)));
  QCOMPARE(qAlpha(image.pixel(0, 0)), 255);  // opaque: Qt composes the widget as it is
}

void TestVtkView::drawsBothCloudsInTheirColours() {
  showClouds();
  QCOMPARE(view_->sourcePointCount(), std::size_t{6400});
  QCOMPARE(view_->targetPointCount(), std::size_t{6400});
  const PixelCounts counts = countPixels(render());
  QVERIFY2(counts.source > 2000, qPrintable(describe(counts)));
  QVERIFY2(counts.target > 2000, qPrintable(describe(counts)));
  QVERIFY2(counts.other < counts.total / 50, qPrintable(describe(counts)));
}

void TestVtkView::backgroundAroundTheClouds() {
  showClouds();
  const QImage image = render().convertToFormat(QImage::Format_RGB32);
  // The clouds sit side by side in the middle: the top and bottom bands are empty.
  const int band = image.height() / 10;
  for (int y : {0, band / 2, image.height() - 1 - band / 2, image.height() - 1}) {
    for (int x = 0; x < image.width(); x += 7) {
      QVERIFY2(near(image.pixel(x, y), CloudView::kBackgroundColor),
               qPrintable(QStringLiteral("pixel (%1, %2) is not background").arg(x).arg(y)));
    }
  }
  const PixelCounts counts = countPixels(image);
  QVERIFY2(counts.background > counts.total / 4, qPrintable(describe(counts)));
}

void TestVtkView::sourcePoseMovesOnlyTheSource() {
  showClouds();
  const PixelCounts before = countPixels(render());
  // Move the source far out of view: its pixels vanish, the target's stay.
  view_->setSourcePose(Eigen::Isometry3d(Eigen::Translation3d(0.0, 100.0, 0.0)));
  const PixelCounts after = countPixels(render());
  QVERIFY2(after.source < before.source / 50, qPrintable(describe(after)));
  QVERIFY2(std::abs(after.target - before.target) < before.target / 10,
           qPrintable(describe(after)));
  QVERIFY(view_->sourcePose().translation().isApprox(Eigen::Vector3d(0.0, 100.0, 0.0)));
}

void TestVtkView::orbitChangesTheImage() {
  showClouds();
  const QImage before = render();
  view_->orbit(40.0, 25.0);
  const QImage after = render();
  QVERIFY2(differingFraction(before, after) > 0.05,
           qPrintable(QString::number(differingFraction(before, after))));
  const PixelCounts counts = countPixels(after);
  QVERIFY2(counts.source > 200 && counts.target > 200, qPrintable(describe(counts)));
}

void TestVtkView::resetViewRestoresTheImage() {
  showClouds();
  const QImage home = render();
  view_->orbit(70.0, -30.0);
  view_->zoom(2.0);
  QVERIFY(differingFraction(home, render()) > 0.05);
  view_->resetView();
  QVERIFY2(differingFraction(home, render()) < 0.01,
           qPrintable(QString::number(differingFraction(home, render()))));
}

void TestVtkView::panAndZoomChangeTheImage() {
  showClouds();
  const QImage home = render();
  const QRect homeSource = boxOf(home, CloudView::kSourceColor);
  QVERIFY(homeSource.isValid());
  // Drag right: the scene follows the cursor by about the same number of pixels.
  view_->pan(60.0, 0.0);
  const QRect panned = boxOf(render(), CloudView::kSourceColor);
  const double ratio = view_->devicePixelRatioF();
  QVERIFY2(std::abs(panned.left() - homeSource.left() - 60.0 * ratio) < 6.0 * ratio,
           qPrintable(QStringLiteral("source moved from x=%1 to x=%2")
                          .arg(homeSource.left())
                          .arg(panned.left())));
  QVERIFY(std::abs(panned.width() - homeSource.width()) <= 2);
  view_->resetView();
  // Closer: the source's extent on screen grows by about the zoom factor.
  view_->zoom(1.5);
  const QRect zoomed = boxOf(render(), CloudView::kSourceColor);
  QVERIFY2(
      zoomed.height() > homeSource.height() * 1.3,
      qPrintable(QStringLiteral("height %1 -> %2").arg(homeSource.height()).arg(zoomed.height())));
}

void TestVtkView::mouseDragOrbitsAndKeyResets() {
  showClouds();
  const QImage home = render();
  Drag drag(*view_, QPointF(200.0, 150.0), QPointF(260.0, 170.0));
  QSignalSpy moved(view_.get(), &pare::ui::VtkView::cameraChanged);
  QApplication::sendEvent(view_.get(), &drag.press);
  QApplication::sendEvent(view_.get(), &drag.move);
  QApplication::sendEvent(view_.get(), &drag.release);
  QCOMPARE(moved.count(), 1);
  QVERIFY(differingFraction(home, render()) > 0.05);

  QKeyEvent key(QEvent::KeyPress, Qt::Key_R, Qt::NoModifier, QStringLiteral("r"));
  QApplication::sendEvent(view_.get(), &key);
  QCOMPARE(moved.count(), 2);
  QVERIFY(differingFraction(home, render()) < 0.01);
}

void TestVtkView::levelOfDetailWhileInteracting() {
  showClouds();  // 6400 points per cloud
  view_->setLevelOfDetailBudget(1000);
  const PixelCounts full = countPixels(render());
  QCOMPARE(view_->drawnPointCount(), std::size_t{12800});
  view_->setInteracting(true);
  // Every 7th point (ceil(6400 / 1000)): 915 per cloud, both still drawn in their colours.
  QCOMPARE(view_->drawnPointCount(), std::size_t{2 * 915});
  const PixelCounts lod = countPixels(render());
  QVERIFY2(lod.source > 200 && lod.target > 200, qPrintable(describe(lod)));
  QVERIFY2(lod.source < full.source && lod.target < full.target, qPrintable(describe(lod)));
  // Per-point colours follow into the reduced cloud.
  view_->setSourceColors(std::vector<pare::Rgb>(6400, pare::Rgb{40, 220, 60}));
  const QImage green = render();
  QCOMPARE(countPixels(green).source, 0);
  int greenPixels = 0;
  for (int y = 0; y < green.height(); ++y)
    for (int x = 0; x < green.width(); ++x) greenPixels += near(green.pixel(x, y), {40, 220, 60});
  QVERIFY(greenPixels > 200);
  view_->setInteracting(false);
  QCOMPARE(view_->drawnPointCount(), std::size_t{12800});
  view_->setLevelOfDetailBudget(0);  // 0: never reduced
  view_->setInteracting(true);
  QCOMPARE(view_->drawnPointCount(), std::size_t{12800});
}

void TestVtkView::dragAndWheelAreInteractions() {
  showClouds();
  Drag drag(*view_, QPointF(200.0, 150.0), QPointF(260.0, 170.0));
  QSignalSpy clicked(view_.get(), &pare::ui::VtkView::clicked);
  QApplication::sendEvent(view_.get(), &drag.press);
  QVERIFY(!view_->isInteracting());  // a press alone is not a drag
  QApplication::sendEvent(view_.get(), &drag.move);
  QVERIFY(view_->isInteracting());
  QApplication::sendEvent(view_.get(), &drag.release);
  QVERIFY(!view_->isInteracting());
  QCOMPARE(clicked.count(), 0);  // a drag is not a click
  QTest::mouseClick(view_.get(), Qt::LeftButton, Qt::NoModifier, QPoint(100, 100));
  QCOMPARE(clicked.count(), 1);
  QCOMPARE(clicked.first().first().toPoint(), QPoint(100, 100));
  QWheelEvent wheel(QPointF(100, 100), view_->mapToGlobal(QPointF(100, 100)), QPoint(),
                    QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view_.get(), &wheel);
  QVERIFY(view_->isInteracting());
  QTRY_VERIFY_WITH_TIMEOUT(!view_->isInteracting(), 2000);  // ends after the wheel stops
}

void TestVtkView::emptyCloudHidesLayer() {
  showClouds();
  view_->setTargetCloud(pare::PointCloud{});
  QCOMPARE(view_->targetPointCount(), std::size_t{0});
  const PixelCounts counts = countPixels(render());
  QVERIFY2(counts.target == 0 && counts.source > 2000, qPrintable(describe(counts)));
}

void TestVtkView::survivesReparenting() {
  showClouds();
  QVERIFY(countPixels(render()).source > 2000);
  // Moving the widget into another window destroys its GL context and creates a new one: VTK
  // releases its resources in the old context and initialises again in the new one.
  QWidget container;
  container.resize(kViewWidth, kViewHeight);
  view_->setParent(&container);
  view_->setGeometry(0, 0, kViewWidth, kViewHeight);
  container.show();
  QVERIFY(QTest::qWaitForWindowExposed(&container));
  const PixelCounts counts = countPixels(render());
  QVERIFY2(counts.source > 2000 && counts.target > 2000, qPrintable(describe(counts)));
  view_->setParent(nullptr);  // back to a top-level before the container dies
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();  // before QApplication, as the app does
  QApplication app(argc, argv);
  TestVtkView test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_vtk_view.moc"
