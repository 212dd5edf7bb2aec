// The match layers on screen (real OpenGL, run under xvfb-run): green inlier / red outlier
// lines under ground truth or the estimate, toggling, side-by-side layout, hypothesis inliers.

#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/model/match_analysis.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/scene_binder.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QApplication>
#include <QDir>
#include <QImage>
#include <QUndoStack>

#include <cstdlib>
#include <memory>
#include <random>

#include "test_support.hpp"

namespace {

using pare::Rgb;
using pare::ui::LayerId;
namespace palette = pare::ui::palette;

constexpr int kInliers = 40;
constexpr int kOutliers = 25;

/// A grid of n x n points on z = 0, x and y in [-0.5, 0.5].
std::shared_ptr<pare::PointCloud> grid(int n = 40) {
  auto cloud = std::make_shared<pare::PointCloud>();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      cloud->points.emplace_back(static_cast<float>(i) / (n - 1) - 0.5f,
                                 static_cast<float>(j) / (n - 1) - 0.5f, 0.0f);
    }
  }
  return cloud;
}

/// Exact matches (inliers under identity) then far-off ones (outliers); one hypothesis
/// (identity) built from matches 0, 1, 2.
pare::RegistrationResult matchesResult(const pare::PointCloud& cloud) {
  std::mt19937 rng(7);  // fixed seed
  std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
  pare::RegistrationResult r;
  r.engine = "synthetic";
  for (int k = 0; k < kInliers; ++k) {
    const auto& p = cloud.points[pick(rng)];
    r.pointMatches.push_back({p, p, 1.0f, -1});
  }
  for (int k = 0; k < kOutliers; ++k) {
    Eigen::Vector3f a = cloud.points[pick(rng)];
    Eigen::Vector3f b = -a;  // mirrored: far unless near the centre
    if ((a - b).norm() < 0.3f) {
      b.x() += 0.5f;
    }
    r.pointMatches.push_back({a, b, 0.5f, -1});
  }
  pare::Hypothesis h;
  h.numInliers = kInliers;
  h.fromMatches = {0, 1, 2};
  r.hypotheses = {h};
  r.winningHypothesis = 0;
  r.numInliers = kInliers;
  return r;
}

bool near(QRgb pixel, const Rgb& color, int tolerance = 10) {
  return std::abs(qRed(pixel) - color[0]) <= tolerance &&
         std::abs(qGreen(pixel) - color[1]) <= tolerance &&
         std::abs(qBlue(pixel) - color[2]) <= tolerance;
}

int countNear(const QImage& image, const Rgb& color) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  int count = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      count += near(rgb.pixel(x, y), color) ? 1 : 0;
    }
  }
  return count;
}

}  // namespace

class TestMatchLayersRender : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void sideBySideShowsGreenAndRedLines();
  void overlayClassifiesUnderGroundTruth();
  void withoutGroundTruthUsesTheEstimate();
  void togglingHidesTheLines();
  void filtersChangeTheLinesDrawn();
  void hoveringALineNamesItsMatch();
  void overlayDrawsExactInliersAsTicks();
  void sideBySideShiftsTheSource();
  void flatScenesAreNotSeenEdgeOn();
  void hypothesisLayerShowsInliersAndSeeds();
  void emptyLayersStayHidden();
  void superpointLayersDrawWithScoreColours();
  void colourModesRecolourThePoints();
  void pointSizeChangesTheCoverage();
  void colourBarKeepsTheFittedCloudsClear();

private:
  QImage render() { return view_->grabFramebuffer(); }
  QString counts(const QImage& image) {
    return QStringLiteral("green %1, red %2, source %3, target %4")
        .arg(countNear(image, palette::kInlier))
        .arg(countNear(image, palette::kOutlier))
        .arg(countNear(image, palette::kSource))
        .arg(countNear(image, palette::kTarget));
  }
  void setMode(pare::ui::ViewMode mode) {
    pare::ui::ViewConfig config = session_->viewConfig();
    config.mode = mode;
    session_->setViewConfig(config);
  }

  std::unique_ptr<pare::ui::Session> session_;
  std::unique_ptr<pare::ui::CloudView> view_;
  pare::ui::SceneBinder* binder_ = nullptr;  // owned by view_
};

void TestMatchLayersRender::init() {
  session_ = std::make_unique<pare::ui::Session>();
  view_ = std::make_unique<pare::ui::CloudView>();
  binder_ = new pare::ui::SceneBinder(*session_, *view_);
  view_->resize(480, 320);
  view_->show();
  QVERIFY(QTest::qWaitForWindowExposed(view_.get()));
  auto cloud = grid();
  session_->setSource(cloud, QStringLiteral("src"));
  session_->setTarget(cloud, QStringLiteral("tgt"));
  // These tests read match lines over the cloud colours, every match drawn.
  pare::ui::ViewConfig config = session_->viewConfig();
  config.colorMode = pare::ui::ColorMode::Cloud;
  config.colorModeByUser = true;
  config.matchLimit = 0;
  session_->setViewConfig(config);
  session_->applyEngineResult(matchesResult(*cloud));
}

void TestMatchLayersRender::cleanup() {
  view_.reset();
  session_.reset();
}

void TestMatchLayersRender::sideBySideShowsGreenAndRedLines() {
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  setMode(pare::ui::ViewMode::SideBySide);
  QVERIFY(view_->isLayerShown(LayerId::PointMatches));
  QCOMPARE(view_->layerSize(LayerId::PointMatches), std::size_t{kInliers + kOutliers});
  const QImage image = render();
  const int green = countNear(image, palette::kInlier);
  const int red = countNear(image, palette::kOutlier);
  QVERIFY2(green > 300 && red > 300, qPrintable(counts(image)));
  const QString keep = qEnvironmentVariable("PARE_TEST_SCREENSHOT_DIR");
  if (!keep.isEmpty()) {
    image.save(QDir(keep).filePath(QStringLiteral("tst_match_layers_side_by_side.png")));
  }
}

void TestMatchLayersRender::overlayClassifiesUnderGroundTruth() {
  // The estimate is identity but the truth is a shift: under the truth the exact matches are
  // outliers and nothing is green; under a truth of identity they are short inliers.
  Eigen::Isometry3d T_gt = Eigen::Isometry3d::Identity();
  T_gt.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  session_->setGroundTruth(T_gt);
  const std::vector<pare::ui::MatchLine> lines = binder_->pointMatchLines();
  QCOMPARE(lines.size(), std::size_t{kInliers + kOutliers});
  for (int k = 0; k < kInliers; ++k) {
    QVERIFY(lines[static_cast<std::size_t>(k)].color == palette::kOutlier);
  }
  const QImage image = render();
  QVERIFY2(countNear(image, palette::kOutlier) > 300 &&
               countNear(image, palette::kOutlier) > 5 * countNear(image, palette::kInlier),
           qPrintable(counts(image)));
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  const std::vector<pare::ui::MatchLine> underIdentity = binder_->pointMatchLines();
  QCOMPARE(underIdentity.size(), std::size_t{kInliers + kOutliers});
  // Inliers come last, so they are drawn on top.
  for (std::size_t k = 0; k < underIdentity.size(); ++k) {
    QVERIFY(underIdentity[k].color ==
            (k < std::size_t{kOutliers} ? palette::kOutlier : palette::kInlier));
  }
}

void TestMatchLayersRender::withoutGroundTruthUsesTheEstimate() {
  setMode(pare::ui::ViewMode::SideBySide);
  const QImage identity = render();
  QVERIFY2(countNear(identity, palette::kInlier) > 300, qPrintable(counts(identity)));
  // A far-off estimate makes every match an outlier.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.0, 0.0, 0.4);
  session_->setManualAlignment(far, QStringLiteral("manual"));
  const QImage moved = render();
  QCOMPARE(countNear(moved, palette::kInlier), 0);
  QVERIFY2(countNear(moved, palette::kOutlier) > 300, qPrintable(counts(moved)));
}

void TestMatchLayersRender::filtersChangeTheLinesDrawn() {
  // Pixels, not only the line list: inliers only leaves no red, outliers only no green, and a
  // limit of 10 lines draws far fewer pixels than all 65.
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  setMode(pare::ui::ViewMode::SideBySide);
  const QImage all = render();
  pare::ui::ViewConfig config = session_->viewConfig();
  config.matchFilter = pare::ui::MatchFilter::InliersOnly;
  session_->setViewConfig(config);
  const QImage inliers = render();
  config.matchFilter = pare::ui::MatchFilter::OutliersOnly;
  session_->setViewConfig(config);
  const QImage outliers = render();
  config.matchFilter = pare::ui::MatchFilter::All;
  config.matchLimit = 10;
  session_->setViewConfig(config);
  const QImage ten = render();
  qInfo("all: %s; inliers only: %s; outliers only: %s; best 10: %s", qPrintable(counts(all)),
        qPrintable(counts(inliers)), qPrintable(counts(outliers)), qPrintable(counts(ten)));
  QVERIFY(countNear(all, palette::kInlier) > 300 && countNear(all, palette::kOutlier) > 300);
  QCOMPARE(countNear(inliers, palette::kOutlier), 0);
  QVERIFY(countNear(inliers, palette::kInlier) > 300);
  QCOMPARE(countNear(outliers, palette::kInlier), 0);
  QVERIFY(countNear(outliers, palette::kOutlier) > 300);
  const int allLines = countNear(all, palette::kInlier) + countNear(all, palette::kOutlier);
  const int tenLines = countNear(ten, palette::kInlier) + countNear(ten, palette::kOutlier);
  QVERIFY2(tenLines < allLines / 3,
           qPrintable(QStringLiteral("%1 vs %2").arg(tenLines).arg(allLines)));
}

void TestMatchLayersRender::overlayDrawsExactInliersAsTicks() {
  // Overlay, the truth identity: the 40 exact matches have no length, yet they show (as ticks).
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  pare::ui::ViewConfig config = session_->viewConfig();
  config.matchFilter = pare::ui::MatchFilter::InliersOnly;
  config.layerVisible[pare::ui::layerIndex(LayerId::SourcePoints)] = false;
  config.layerVisible[pare::ui::layerIndex(LayerId::TargetPoints)] = false;
  session_->setViewConfig(config);
  const int green = countNear(render(), palette::kInlier);
  view_->setMinimumLineLength(LayerId::PointMatches, 0.0);  // as they are: zero length
  const int bare = countNear(render(), palette::kInlier);
  qInfo("overlay, inliers only: %d green pixels as ticks, %d without", green, bare);
  QVERIFY2(green > 5 * kInliers && green > 4 * bare,
           qPrintable(QStringLiteral("%1 vs %2").arg(green).arg(bare)));
}

void TestMatchLayersRender::hoveringALineNamesItsMatch() {
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  setMode(pare::ui::ViewMode::SideBySide);
  render();
  // The middle of match 0's line (an exact match: an inlier under the truth).
  const pare::PointMatch& m = session_->result()->pointMatches[0];
  const Eigen::Vector3d a = view_->viewFromSource() * m.source.cast<double>();
  const auto mid = view_->projectToWidget(0.5 * (a + m.target.cast<double>()));
  QVERIFY(mid.has_value());
  const auto found = binder_->matchLineAt(mid->toPoint());
  QVERIFY(found.has_value());
  const QString text = binder_->matchLineText(*found);
  const QString score =
      QString::number(double(session_->result()->pointMatches[*found].score), 'g', 3);
  QVERIFY2(text.startsWith(QStringLiteral("match #%1: score %2,").arg(*found).arg(score)),
           qPrintable(text));
  QVERIFY2(text.contains(QStringLiteral("under the ground truth")), qPrintable(text));
  if (*found < std::size_t{kInliers}) {
    QVERIFY2(text.contains(QStringLiteral("(inlier, r = ")), qPrintable(text));
  }
  QVERIFY(!binder_->matchLineAt(QPoint(1, 1)).has_value());  // a corner: no line
  pare::ui::ViewConfig config = session_->viewConfig();
  config.layerVisible[pare::ui::layerIndex(LayerId::PointMatches)] = false;
  session_->setViewConfig(config);
  QVERIFY(!binder_->matchLineAt(mid->toPoint()).has_value());  // hidden lines say nothing
}

void TestMatchLayersRender::togglingHidesTheLines() {
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  setMode(pare::ui::ViewMode::SideBySide);
  pare::ui::ViewConfig config = session_->viewConfig();
  config.layerVisible[pare::ui::layerIndex(LayerId::PointMatches)] = false;
  session_->setViewConfig(config);
  QVERIFY(!view_->isLayerShown(LayerId::PointMatches));
  const QImage image = render();
  QCOMPARE(countNear(image, palette::kInlier), 0);
  QCOMPARE(countNear(image, palette::kOutlier), 0);
  QVERIFY2(countNear(image, palette::kSource) > 500, qPrintable(counts(image)));
}

void TestMatchLayersRender::sideBySideShiftsTheSource() {
  QCOMPARE(view_->sourceOffset().norm(), 0.0);
  setMode(pare::ui::ViewMode::SideBySide);
  QCOMPARE(view_->viewMode(), pare::ui::ViewMode::SideBySide);
  // Source and target are the same 1 m grid under identity: shifted by its extent and a gap of
  // 0.15 x 1 m.
  QVERIFY(std::abs(view_->sourceOffset().x() - 1.15) < 1e-6);
  // Whatever the pose, the source's box starts past the target's.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(-5.0, 0.0, 0.0);
  far.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  session_->setManualAlignment(far, QStringLiteral("far"));
  double low = 1e30;
  for (const Eigen::Vector3f& p : session_->source()->points) {
    low = std::min(low, (view_->viewFromSource() * p.cast<double>()).x());
  }
  double targetHigh = -1e30;
  for (const Eigen::Vector3f& p : session_->target()->points)
    targetHigh = std::max(targetHigh, double(p.x()));
  QVERIFY2(low > targetHigh + 0.1, qPrintable(QStringLiteral("%1 vs %2").arg(low).arg(targetHigh)));
  session_->undoStack().undo();
  // Overlay: source on top of the identical target, so the target is mostly hidden.
  setMode(pare::ui::ViewMode::Overlay);
  const int hiddenTarget = countNear(render(), palette::kTarget);
  setMode(pare::ui::ViewMode::SideBySide);
  const int shownTarget = countNear(render(), palette::kTarget);
  QVERIFY2(shownTarget > 2 * hiddenTarget + 200,
           qPrintable(QStringLiteral("target pixels %1 vs %2").arg(shownTarget).arg(hiddenTarget)));
}

void TestMatchLayersRender::flatScenesAreNotSeenEdgeOn() {
  // A floor in a camera frame (y down, z forward: 3 m deep, 1.5 m below the camera) and a
  // LiDAR-like ground plane (z up, the sensor 1.7 m above it). Seen from the sensor's own axis
  // the floor is a line; the home view must show it as an area, and side by side must put the
  // clouds apart on screen.
  const auto plane = [](const Eigen::Vector3f& origin, const Eigen::Vector3f& u,
                        const Eigen::Vector3f& v) {
    auto cloud = std::make_shared<pare::PointCloud>();
    for (int i = 0; i < 50; ++i) {
      for (int j = 0; j < 50; ++j) {
        cloud->points.push_back(origin + u * (i / 49.0f) + v * (j / 49.0f));
      }
    }
    return cloud;
  };
  const auto floor = plane({-1.0f, 1.5f, 1.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 3.0f});
  const auto ground = plane({-10.0f, -10.0f, -1.7f}, {20.0f, 0.0f, 0.0f}, {0.0f, 20.0f, 0.0f});
  for (const auto& cloud : {floor, ground}) {
    session_->setSource(cloud, QStringLiteral("src"));
    session_->setTarget(cloud, QStringLiteral("tgt"));
    for (const auto mode : {pare::ui::ViewMode::Overlay, pare::ui::ViewMode::SideBySide}) {
      setMode(mode);
      const QImage image = render().convertToFormat(QImage::Format_RGB32);
      QRect source;
      QRect target;
      for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
          if (near(image.pixel(x, y), palette::kSource)) source |= QRect(x, y, 1, 1);
          if (near(image.pixel(x, y), palette::kTarget)) target |= QRect(x, y, 1, 1);
        }
      }
      const QString what = QStringLiteral("%1, %2: source %3x%4, target %5x%6 at x %7, %8")
                               .arg(cloud == floor ? "floor" : "ground")
                               .arg(static_cast<int>(mode))
                               .arg(source.width())
                               .arg(source.height())
                               .arg(target.width())
                               .arg(target.height())
                               .arg(source.left())
                               .arg(target.left());
      // Not edge-on: the clouds cover a good part of the view in both directions.
      QVERIFY2(source.height() > image.height() / 5, qPrintable(what));
      QVERIFY2(source.width() > image.width() / 5, qPrintable(what));
      if (mode == pare::ui::ViewMode::SideBySide) {
        QVERIFY2(target.height() > image.height() / 5, qPrintable(what));
        QVERIFY2(!source.intersects(target), qPrintable(what));
      }
    }
  }
}

void TestMatchLayersRender::hypothesisLayerShowsInliersAndSeeds() {
  setMode(pare::ui::ViewMode::SideBySide);
  QVERIFY(!view_->isLayerShown(LayerId::HypothesisInliers));  // off by default
  QCOMPARE(countNear(render(), palette::kHypothesisInlier), 0);
  pare::ui::ViewConfig config = session_->viewConfig();
  config.layerVisible[pare::ui::layerIndex(LayerId::PointMatches)] = false;
  config.layerVisible[pare::ui::layerIndex(LayerId::HypothesisInliers)] = true;
  session_->setViewConfig(config);
  session_->setPreviewHypothesis(0);
  // The 40 exact matches are its inliers; 3 of them are its seeds, drawn once, in magenta.
  QCOMPARE(view_->layerSize(LayerId::HypothesisInliers), std::size_t{kInliers});
  const QImage image = render();
  QVERIFY2(countNear(image, palette::kHypothesisInlier) > 300, qPrintable(counts(image)));
  QVERIFY(countNear(image, palette::kHypothesisSeed) > 20);
}

void TestMatchLayersRender::emptyLayersStayHidden() {
  // No superpoints from this engine: the layer is wanted but not shown.
  QVERIFY(session_->viewConfig().visible(LayerId::Superpoints));
  QCOMPARE(view_->layerSize(LayerId::Superpoints), std::size_t{0});
  QVERIFY(!view_->isLayerShown(LayerId::Superpoints));
  QVERIFY(!view_->isLayerShown(LayerId::SuperpointMatches));
  // Undoing the result empties the match layers: they are hidden although still wanted.
  session_->undoStack().undo();
  QVERIFY(session_->viewConfig().visible(LayerId::PointMatches));
  QCOMPARE(view_->layerSize(LayerId::PointMatches), std::size_t{0});
  QVERIFY(!view_->isLayerShown(LayerId::PointMatches));
  QCOMPARE(countNear(render(), palette::kOutlier), 0);
}

void TestMatchLayersRender::superpointLayersDrawWithScoreColours() {
  // A learned-engine-like result: superpoints on both clouds, two scored superpoint matches.
  pare::RegistrationResult r;
  r.engine = "parenet";
  r.sourceSuperpoints = {{-0.4f, -0.3f, 0.0f}, {0.4f, 0.3f, 0.0f}};
  r.targetSuperpoints = {{-0.4f, 0.3f, 0.0f}, {0.4f, -0.3f, 0.0f}};
  r.superpointMatches = {{0, 1, 0.9f}, {1, 0, 0.1f}};
  session_->applyEngineResult(r);
  pare::ui::ViewConfig config = session_->viewConfig();
  config.mode = pare::ui::ViewMode::SideBySide;
  config.layerVisible[pare::ui::layerIndex(LayerId::SuperpointMatches)] = true;
  config.layerVisible[pare::ui::layerIndex(LayerId::SourcePoints)] = false;
  config.layerVisible[pare::ui::layerIndex(LayerId::TargetPoints)] = false;
  session_->setViewConfig(config);
  QCOMPARE(view_->layerSize(LayerId::Superpoints), std::size_t{4});
  QVERIFY(view_->isLayerShown(LayerId::Superpoints));
  QVERIFY(view_->isLayerShown(LayerId::SuperpointMatches));
  const QImage image = render();
  const int high = countNear(image, pare::ui::rampColor(1.0));  // score 0.9 = top of the ramp
  const int low = countNear(image, pare::ui::rampColor(0.0));
  QVERIFY2(high > 50 && low > 50, qPrintable(QStringLiteral("high %1 low %2").arg(high).arg(low)));
}

void TestMatchLayersRender::colourModesRecolourThePoints() {
  pare::ui::ViewConfig config = session_->viewConfig();
  config.layerVisible[pare::ui::layerIndex(LayerId::PointMatches)] = false;
  config.mode = pare::ui::ViewMode::SideBySide;
  session_->setViewConfig(config);
  QVERIFY(countNear(render(), palette::kSource) > 500);
  config.colorMode = pare::ui::ColorMode::Height;
  config.heightAxis = 1;  // the grid varies along y
  session_->setViewConfig(config);
  const QImage height = render();
  QCOMPARE(countNear(height, palette::kSource), 0);
  QCOMPARE(countNear(height, palette::kTarget), 0);
  QVERIFY(countNear(height, pare::ui::rampColor(0.0)) > 20);
  QVERIFY(countNear(height, pare::ui::rampColor(1.0)) > 20);
  // Intensity and own RGB fall back to the cloud colours when the clouds have neither.
  config.colorMode = pare::ui::ColorMode::Own;
  session_->setViewConfig(config);
  QVERIFY(countNear(render(), palette::kSource) > 500);
}

void TestMatchLayersRender::pointSizeChangesTheCoverage() {
  pare::ui::ViewConfig config = session_->viewConfig();
  config.layerVisible[pare::ui::layerIndex(LayerId::PointMatches)] = false;
  config.mode = pare::ui::ViewMode::SideBySide;
  session_->setViewConfig(config);
  const int small = countNear(render(), palette::kSource);
  config.pointSize = 4.0f;
  session_->setViewConfig(config);
  const int large = countNear(render(), palette::kSource);
  QVERIFY2(large > small * 2, qPrintable(QStringLiteral("%1 -> %2 px").arg(small).arg(large)));
}

void TestMatchLayersRender::colourBarKeepsTheFittedCloudsClear() {
  // A strip 3 m wide and 0.5 m high: fitted, it spans the width of the view, so without room
  // kept for the colour bar its right end lies under the bar.
  auto strip = std::make_shared<pare::PointCloud>();
  for (int i = 0; i <= 150; ++i) {
    for (int j = 0; j <= 25; ++j)
      strip->points.emplace_back(0.02f * static_cast<float>(i) - 1.5f,
                                 0.02f * static_cast<float>(j) - 0.25f, 0.0f);
  }
  session_->setSource(strip, QStringLiteral("src"));
  session_->setTarget(strip, QStringLiteral("tgt"));
  pare::ui::ViewConfig config = session_->viewConfig();
  config.layerVisible[pare::ui::layerIndex(LayerId::PointMatches)] = false;
  config.mode = pare::ui::ViewMode::Overlay;
  session_->setViewConfig(config);
  view_->resetView();
  // Cloud-coloured pixels in the right 14 % of the image, where the bar is drawn.
  const auto underBar = [](const QImage& image) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
    int count = 0;
    for (int y = 0; y < rgb.height(); ++y) {
      for (int x = rgb.width() * 86 / 100; x < rgb.width(); ++x) {
        count += near(rgb.pixel(x, y), palette::kSource) || near(rgb.pixel(x, y), palette::kTarget);
      }
    }
    return count;
  };
  const QImage bare = render();
  const int bareUnder = underBar(bare),
            bareAll = countNear(bare, palette::kSource) + countNear(bare, palette::kTarget);
  QVERIFY2(bareUnder > 100, qPrintable(QString::number(bareUnder)));  // the test can fail
  pare::ui::ColorBar bar;
  bar.title = QStringLiteral("test");
  bar.ramp = {pare::ui::rampColor(0.0), pare::ui::rampColor(1.0)};
  view_->setColorBar(bar);
  QVERIFY(view_->fitsAutomatically());
  const QImage withBar = render();
  const int barAll = countNear(withBar, palette::kSource) + countNear(withBar, palette::kTarget);
  QCOMPARE(underBar(withBar), 0);
  // Picking projects with the shifted window centre too: the strip's ends land on its pixels.
  const QImage rgb = withBar.convertToFormat(QImage::Format_RGB32);
  for (const double x : {-1.49, 1.49}) {
    const auto at = view_->projectToWidget(Eigen::Vector3d(x, 0.0, 0.0));
    QVERIFY(at.has_value());
    const double scale = static_cast<double>(rgb.width()) / view_->width();
    bool drawn = false;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int px = static_cast<int>(at->x() * scale) + dx,
                  py = static_cast<int>(at->y() * scale) + dy;
        if (px >= 0 && py >= 0 && px < rgb.width() && py < rgb.height())
          drawn |= near(rgb.pixel(px, py), palette::kSource) ||
                   near(rgb.pixel(px, py), palette::kTarget);
      }
    }
    QVERIFY2(drawn,
             qPrintable(QStringLiteral("nothing drawn at %1, %2").arg(at->x()).arg(at->y())));
  }
  // Still a fit, not a shrink to a corner: the clouds keep most of their pixels.
  QVERIFY2(barAll > bareAll * 6 / 10,
           qPrintable(QStringLiteral("%1 -> %2").arg(bareAll).arg(barAll)));
  // Without the bar the fit takes the whole width again.
  view_->setColorBar(std::nullopt);
  QCOMPARE(underBar(render()), bareUnder);
  // A camera the user moved stays where it is when the bar comes: the image left of the bar
  // is unchanged.
  view_->orbit(5.0, 0.0);
  const QImage moved = render();
  view_->setColorBar(bar);
  QVERIFY(!view_->fitsAutomatically());
  const QImage after = render();
  const QRect left(0, 0, moved.width() * 85 / 100, moved.height());
  QCOMPARE(countNear(after.copy(left), palette::kSource),
           countNear(moved.copy(left), palette::kSource));
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestMatchLayersRender test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_match_layers_render.moc"
