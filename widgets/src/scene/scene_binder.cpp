#include <pare/geometry/kdtree.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/model/match_analysis.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/scene_binder.hpp>
#include <pare/widgets/session.hpp>

#include <QHelpEvent>
#include <QToolTip>

#include <algorithm>

#include "../home_view.hpp"
#include "../length_text.hpp"

namespace pare::ui {

namespace {

constexpr std::array<LayerId, kLayerCount> kAllLayers{
    LayerId::SourcePoints,      LayerId::TargetPoints, LayerId::Superpoints,
    LayerId::SuperpointMatches, LayerId::PointMatches, LayerId::HypothesisInliers};

std::vector<MatchLine> superpointLines(const RegistrationResult& r) {
  std::vector<MatchLine> lines;
  if (r.superpointMatches.empty()) {
    return lines;
  }
  const auto [lo, hi] = std::minmax_element(
      r.superpointMatches.begin(), r.superpointMatches.end(),
      [](const SuperpointMatch& a, const SuperpointMatch& b) { return a.score < b.score; });
  Range scores;
  scores.include(lo->score);
  scores.include(hi->score);
  for (const SuperpointMatch& m : r.superpointMatches) {
    const bool valid = m.sourceIndex >= 0 && m.targetIndex >= 0 &&
                       static_cast<std::size_t>(m.sourceIndex) < r.sourceSuperpoints.size() &&
                       static_cast<std::size_t>(m.targetIndex) < r.targetSuperpoints.size();
    if (valid) {
      lines.push_back({r.sourceSuperpoints[static_cast<std::size_t>(m.sourceIndex)],
                       r.targetSuperpoints[static_cast<std::size_t>(m.targetIndex)],
                       rampColor(scores.normalized(m.score))});
    }
  }
  return lines;
}

std::vector<MatchLine> hypothesisLines(const RegistrationResult& r, int focus, double radius) {
  std::vector<MatchLine> lines;
  if (focus < 0 || static_cast<std::size_t>(focus) >= r.hypotheses.size()) {
    return lines;
  }
  const Hypothesis& h = r.hypotheses[static_cast<std::size_t>(focus)];
  std::vector<bool> inlier = classifyMatches(r.pointMatches, h.T_target_source, radius);
  std::vector<bool> seed(r.pointMatches.size(), false);
  for (const int m : h.fromMatches) {
    if (m >= 0 && static_cast<std::size_t>(m) < seed.size()) {
      seed[static_cast<std::size_t>(m)] = true;
    }
  }
  for (std::size_t i = 0; i < inlier.size(); ++i) {
    if (inlier[i] || seed[i]) {  // a seed is drawn once, in its own colour
      lines.push_back({r.pointMatches[i].source, r.pointMatches[i].target,
                       seed[i] ? palette::kHypothesisSeed : palette::kHypothesisInlier});
    }
  }
  return lines;
}

constexpr int kColorBarSteps = 64;

template <typename Ramp>
std::vector<Rgb> sampleRamp(Ramp ramp) {
  std::vector<Rgb> colors;
  for (int i = 0; i < kColorBarSteps; ++i) {
    colors.push_back(ramp(static_cast<double>(i) / (kColorBarSteps - 1)));
  }
  return colors;
}

ColorBar distanceBar(double radius) {
  const detail::LengthUnit unit = detail::lengthUnit(radius);
  ColorBar bar;
  bar.title = QStringLiteral("distance\n[%1]").arg(QLatin1String(unit.name));
  bar.max = radius / unit.metres;
  bar.ramp = sampleRamp(distanceRampColor);
  bar.beyond = palette::kBeyondRadius;
  bar.beyondLabel = QStringLiteral("beyond");
  return bar;
}

/// "+z", "-y", or "up" for a direction off the axes.
QString directionName(const Eigen::Vector3d& up) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(up[a]) > 0.999) {
      QString name(up[a] > 0 ? QLatin1Char('+') : QLatin1Char('-'));
      return name + QLatin1Char(static_cast<char>('x' + a));
    }
  }
  return QStringLiteral("up");
}

ColorBar heightBar(const Range& heights, const Eigen::Vector3d& up) {
  ColorBar bar;
  bar.title = QStringLiteral("height\n%1 [m]").arg(directionName(up));
  bar.min = heights.empty() ? 0.0 : heights.min;
  bar.max = heights.empty() ? 1.0 : heights.max;
  bar.ramp = sampleRamp(rampColor);
  return bar;
}

}  // namespace

SceneBinder::SceneBinder(Session& session, CloudView& view)
    : QObject(&view), session_(session), view_(view) {
  connect(&session, &Session::cloudsChanged, this, &SceneBinder::onCloudsChanged);
  connect(&session, &Session::resultChanged, this, &SceneBinder::onResultChanged);
  connect(&session, &Session::alignmentChanged, this, [this] { onPoseChanged(true); });
  // Stepping through previews holds the camera, so two poses compare in the same view.
  connect(&session, &Session::previewChanged, this, [this] { onPoseChanged(false); });
  connect(&session, &Session::groundTruthChanged, this, &SceneBinder::refreshMatchLines);
  connect(&session, &Session::viewConfigChanged, this, &SceneBinder::onViewConfigChanged);
  onViewConfigChanged();
  onCloudsChanged();
  view.installEventFilter(this);  // tooltips on match lines
  connect(&view, &CloudView::clicked, this, [this](const QPoint& position) {
    if (const auto match = matchLineAt(position)) {
      Q_EMIT matchLineClicked(*match, matchLineText(*match), position);
    }
  });
}

bool SceneBinder::eventFilter(QObject* watched, QEvent* event) {
  if (watched != &view_ || event->type() != QEvent::ToolTip) {
    return QObject::eventFilter(watched, event);
  }
  const auto* help = static_cast<QHelpEvent*>(event);
  if (const auto match = matchLineAt(help->pos())) {
    QToolTip::showText(help->globalPos(), matchLineText(*match), &view_);
  } else {
    QToolTip::hideText();
  }
  return true;
}

std::optional<std::size_t> SceneBinder::matchLineAt(const QPoint& position, double pixels) const {
  const RegistrationResult* r = session_.result();
  if (r == nullptr || !view_.isLayerShown(LayerId::PointMatches)) {
    return std::nullopt;
  }
  const Eigen::Isometry3d T_view_source = view_.viewFromSource();
  const Eigen::Vector2d at(position.x(), position.y());
  std::optional<std::size_t> best;
  double bestDistance = pixels;
  for (const std::size_t i : shownMatches_) {
    const PointMatch& m = r->pointMatches[i];
    const auto a = view_.projectToWidget(T_view_source * m.source.cast<double>());
    const auto b = view_.projectToWidget(m.target.cast<double>());
    if (!a || !b) continue;
    const Eigen::Vector2d p(a->x(), a->y());
    const Eigen::Vector2d q(b->x(), b->y());
    const Eigen::Vector2d d = q - p;
    const double t =
        d.squaredNorm() > 0.0 ? std::clamp((at - p).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    const double distance = (p + t * d - at).norm();
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = i;
    }
  }
  return best;
}

QString SceneBinder::matchLineText(std::size_t match) const {
  const RegistrationResult* r = session_.result();
  if (r == nullptr || match >= r->pointMatches.size()) {
    return {};
  }
  const PointMatch& m = r->pointMatches[match];
  const bool truth = session_.groundTruth().has_value();
  const Eigen::Isometry3d T = session_.groundTruth().value_or(session_.displayedPose());
  const double residual = (T * m.source.cast<double>() - m.target.cast<double>()).norm();
  const double radius = session_.viewConfig().inlierRadius;
  return QStringLiteral("match #%1: score %2, %3 off under %4 (%5, r = %6)")
      .arg(match)
      .arg(static_cast<double>(m.score), 0, 'g', 3)
      .arg(detail::lengthText(residual),
           truth ? QStringLiteral("the ground truth") : QStringLiteral("the pose shown"),
           residual < radius ? QStringLiteral("inlier") : QStringLiteral("outlier"),
           detail::lengthText(radius));
}

void SceneBinder::onCloudsChanged() {
  sourceTree_ = {};
  targetTree_ = {};
  // The target's frame is the frame drawn; without a target the source's is.
  const PointCloud* frame = session_.target() ? session_.target().get() : session_.source().get();
  const detail::HomeDirection home =
      frame ? detail::homeDirection(*frame) : detail::HomeDirection{};
  view_.setHomeDirection(home.forward, home.up);
  vertical_ = home.vertical;
  view_.setSourceCloud(session_.source() ? *session_.source() : PointCloud{});
  view_.setTargetCloud(session_.target() ? *session_.target() : PointCloud{});
  onResultChanged();
  view_.resetView();
}

void SceneBinder::onResultChanged() {
  const RegistrationResult* r = session_.result();
  view_.setSuperpoints(r ? r->sourceSuperpoints : std::vector<Eigen::Vector3f>{},
                       r ? r->targetSuperpoints : std::vector<Eigen::Vector3f>{});
  view_.setMatchLines(LayerId::SuperpointMatches,
                      r ? superpointLines(*r) : std::vector<MatchLine>{});
  onPoseChanged(true);
}

void SceneBinder::onPoseChanged(bool refit) {
  view_.setSourcePose(session_.displayedPose());
  refreshMatchLines();
  const ColorMode colors = session_.viewConfig().colorMode;
  if (colors == ColorMode::Height || colors == ColorMode::Distance) {
    refreshColors();  // heights and distances follow the source's pose
  }
  if (refit && view_.fitsAutomatically()) {
    view_.resetView();  // the camera was not moved by hand: keep both clouds in view
  }
}

void SceneBinder::onViewConfigChanged() {
  const ViewConfig& config = session_.viewConfig();
  view_.setPointSize(config.pointSize);
  const bool layoutChanged =
      static_cast<int>(config.mode) != lastMode_ || config.sideBySideAxis != lastAxis_;
  lastMode_ = static_cast<int>(config.mode);
  lastAxis_ = config.sideBySideAxis;
  view_.setViewMode(config.mode, config.sideBySideAxis);
  refreshColors();
  refreshMatchLines();
  refreshVisibility();
  if (layoutChanged) {
    view_.resetView();
  }
}

void SceneBinder::refreshColors() {
  const ViewConfig& config = session_.viewConfig();
  sourceDistances_.clear();
  targetDistances_.clear();
  view_.setSourceMask({});
  view_.setTargetMask({});
  if (config.colorMode == ColorMode::Distance) {
    refreshDistanceColors();
    return;
  }
  if (config.colorMode == ColorMode::Cloud) {
    view_.setSourceColors({});
    view_.setTargetColors({});
    view_.setColorBar(std::nullopt);
    return;
  }
  const PointCloud empty;
  const PointCloud& source = session_.source() ? *session_.source() : empty;
  const PointCloud& target = session_.target() ? *session_.target() : empty;
  const Eigen::Isometry3d T = session_.displayedPose();
  const Eigen::Vector3d up = config.heightAxis < 0
                                 ? vertical_
                                 : Eigen::Vector3d::Unit(std::clamp(config.heightAxis, 0, 2));
  Range heights = heightRange(target.points, Eigen::Isometry3d::Identity(), up);
  const Range sourceHeights = heightRange(source.points, T, up);
  if (!sourceHeights.empty()) {
    heights.include(sourceHeights.min);
    heights.include(sourceHeights.max);
  }
  view_.setSourceColors(pointColors(source, {config.colorMode, palette::kSource, T, up, heights}));
  view_.setTargetColors(pointColors(
      target, {config.colorMode, palette::kTarget, Eigen::Isometry3d::Identity(), up, heights}));
  view_.setColorBar(config.colorMode == ColorMode::Height
                        ? std::optional<ColorBar>(heightBar(heights, up))
                        : std::nullopt);
}

const KdTree& SceneBinder::treeOf(const std::shared_ptr<const PointCloud>& cloud, bool source) {
  CachedTree& cached = source ? sourceTree_ : targetTree_;
  if (!cached.tree || cached.cloud != cloud) {
    cached.cloud = cloud;
    cached.tree =
        std::make_shared<const KdTree>(cloud ? cloud->points : std::vector<Eigen::Vector3f>{});
  }
  return *cached.tree;
}

void SceneBinder::refreshDistanceColors() {
  const ViewConfig& config = session_.viewConfig();
  const auto& source = session_.source();
  const auto& target = session_.target();
  const double radius = config.inlierRadius;
  const Eigen::Isometry3d T = session_.displayedPose();
  if (source && target) {
    sourceDistances_ = nearestDistances(source->points, T, treeOf(target, false));
    targetDistances_ = nearestDistances(target->points, T.inverse(), treeOf(source, true));
  }
  view_.setSourceColors(distanceColors(sourceDistances_, radius));
  view_.setTargetColors(distanceColors(targetDistances_, radius));
  view_.setSourceMask(config.overlapOnly ? withinRadius(sourceDistances_, radius)
                                         : std::vector<bool>{});
  view_.setTargetMask(config.overlapOnly ? withinRadius(targetDistances_, radius)
                                         : std::vector<bool>{});
  view_.setColorBar(distanceBar(radius));
}

std::vector<MatchLine> SceneBinder::pointMatchLines() const {
  std::vector<MatchLine> lines;
  const RegistrationResult* r = session_.result();
  shownMatches_.clear();
  if (r == nullptr) {
    return lines;
  }
  const ViewConfig& config = session_.viewConfig();
  const Eigen::Isometry3d T = session_.groundTruth().value_or(session_.displayedPose());
  const std::vector<bool> inlier = classifyMatches(r->pointMatches, T, config.inlierRadius);
  const std::vector<std::size_t> shown = shownMatches(r->pointMatches, inlier, config);
  shownMatches_ = shown;
  lines.reserve(shown.size());
  for (const std::size_t i : shown) {
    lines.push_back({r->pointMatches[i].source, r->pointMatches[i].target,
                     inlier[i] ? palette::kInlier : palette::kOutlier});
  }
  return lines;
}

void SceneBinder::refreshMatchLines() {
  // In overlay a right match has no length: inliers show as ticks half the radius long.
  const ViewConfig& config = session_.viewConfig();
  const double tick = config.mode == ViewMode::Overlay ? 0.5 * config.inlierRadius : 0.0;
  view_.setMinimumLineLength(LayerId::PointMatches, tick);
  view_.setMinimumLineLength(LayerId::HypothesisInliers, tick);
  view_.setMatchLines(LayerId::PointMatches, pointMatchLines());
  const RegistrationResult* r = session_.result();
  view_.setMatchLines(
      LayerId::HypothesisInliers,
      r ? hypothesisLines(*r, session_.focusHypothesis(), session_.viewConfig().inlierRadius)
        : std::vector<MatchLine>{});
}

void SceneBinder::refreshVisibility() {
  const ViewConfig& config = session_.viewConfig();
  for (const LayerId id : kAllLayers) {
    view_.setLayerVisible(id, config.visible(id));
  }
}

}  // namespace pare::ui
