#include <pare/widgets/cloud_view.hpp>

#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkLookupTable.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkProperty.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "cloud_actor.hpp"
#include "scene/line_layer.hpp"
#include "vtk_scene.hpp"

namespace pare::ui {

namespace {

constexpr float kSuperpointScale = 3.0f;
constexpr float kPickMarkerSize = 11.0f;
/// The strip at the right edge the colour bar takes (a share of the width); fits leave it free.
constexpr double kColorBarShare = 0.15;
constexpr double kSideBySideGap = 0.15;  // of the larger extent along the axis

Rgb lighter(const Rgb& c) {
  const auto up = [](std::uint8_t v) { return static_cast<std::uint8_t>(v + (255 - v) / 2); };
  return {up(c[0]), up(c[1]), up(c[2])};
}

/// One set of points on screen: its actor, data and the number of points it draws.
struct PointLayer {
  vtkSmartPointer<vtkActor> actor;
  vtkSmartPointer<vtkPolyData> data;
  std::size_t count = 0;
  bool wanted = true;
  Eigen::Vector3f extent = Eigen::Vector3f::Zero();
  Bounds box;                           ///< of the points, in their own frame
  std::vector<Eigen::Vector3f> points;  ///< what the layer draws (for picking)
  std::vector<Rgb> colors;              ///< per-point colours, or empty
  std::vector<bool> mask;               ///< points drawn (and pickable), or empty for all
  vtkSmartPointer<vtkPolyData> lod;     ///< every k-th point, built on first use
  bool showingLod = false;

  void setColors(const std::vector<Rgb>& newColors) {
    colors = newColors;
    detail::setPointColors(*actor, *data, colors);
    rebuildLod();
  }

  void setMask(const std::vector<bool>& newMask) {
    mask = newMask.size() == count ? newMask : std::vector<bool>{};
    detail::setDrawnPoints(*data, mask);
    rebuildLod();
  }

  [[nodiscard]] bool drawn(std::size_t i) const { return mask.empty() || mask[i]; }

  [[nodiscard]] std::size_t drawnCount() const {
    return mask.empty() ? count
                        : static_cast<std::size_t>(std::count(mask.begin(), mask.end(), true));
  }

  void rebuildLod() {
    lod = nullptr;
    if (showingLod) {
      showingLod = false;
      useLod(true, lodBudget);
    }
  }

  /// Draws at most @p budget points (a regular subsample) while @p on, else every point.
  void useLod(bool on, std::size_t budget) {
    lodBudget = budget;
    const bool want = on && count > budget && budget > 0;
    if (want == showingLod) {
      return;
    }
    showingLod = want;
    if (!want) {
      actor->GetMapper()->SetInputDataObject(data);
      return;
    }
    if (!lod) {
      const std::size_t stride = (count + budget - 1) / budget;
      std::vector<Eigen::Vector3f> subset;
      std::vector<Rgb> subsetColors;
      for (std::size_t i = 0; i < count; i += stride) {
        if (!drawn(i)) continue;
        subset.push_back(points[i]);
        if (colors.size() == count) subsetColors.push_back(colors[i]);
      }
      lod = detail::makePointPolyData(subset);
      detail::setPointColors(*actor, *lod, subsetColors);
    }
    actor->GetMapper()->SetInputDataObject(lod);
  }
  std::size_t lodBudget = 0;

  PointLayer(vtkRenderer& renderer, const Rgb& color, float size) {
    data = detail::makePointPolyData({});
    actor = detail::makePointActor(data, color, size);
    actor->VisibilityOff();
    renderer.AddActor(actor);
  }

  void setPoints(const std::vector<Eigen::Vector3f>& newPoints) {
    points = newPoints;
    colors.clear();
    mask.clear();
    lod = nullptr;
    showingLod = false;
    data = detail::makePointPolyData(points);
    actor->GetMapper()->SetInputDataObject(data);
    actor->GetMapper()->ScalarVisibilityOff();
    count = points.size();
    box = points.empty() ? Bounds{} : computeBounds(points);
    extent = points.empty() ? Eigen::Vector3f::Zero() : box.extent();
    setVisible(wanted);
  }

  void setVisible(bool visible) {
    wanted = visible;
    actor->SetVisibility(wanted && count > 0 ? 1 : 0);
  }
};

}  // namespace

struct CloudView::Layers {
  explicit Layers(vtkRenderer& renderer)
      : source(renderer, kSourceColor, kDefaultPointSize),
        target(renderer, kTargetColor, kDefaultPointSize),
        sourceSuperpoints(renderer, lighter(kSourceColor), kDefaultPointSize * kSuperpointScale),
        targetSuperpoints(renderer, lighter(kTargetColor), kDefaultPointSize * kSuperpointScale),
        superpointMatches(renderer, 2.0f),
        pointMatches(renderer, 1.0f),
        hypothesisInliers(renderer, 2.0f),
        pickedSource(renderer, palette::kPicked, kPickMarkerSize),
        pickedTarget(renderer, palette::kPicked, kPickMarkerSize),
        pickedPairs(renderer, 2.0f),
        colorBar(vtkSmartPointer<vtkScalarBarActor>::New()) {
    pickedPairs.setVisible(true);
    // Round dots, so superpoints read as something other than (square) points.
    sourceSuperpoints.actor->GetProperty()->RenderPointsAsSpheresOn();
    targetSuperpoints.actor->GetProperty()->RenderPointsAsSpheresOn();
    colorBar->SetOrientationToVertical();
    colorBar->SetPosition(1.0 - kColorBarShare + 0.01, 0.12);
    colorBar->SetWidth(kColorBarShare - 0.02);
    colorBar->SetHeight(0.76);
    colorBar->SetNumberOfLabels(3);
    colorBar->SetLabelFormat("%-#.3g");
    colorBar->SetBarRatio(0.35);
    colorBar->UnconstrainedFontSizeOn();
    for (vtkTextProperty* text :
         {colorBar->GetTitleTextProperty(), colorBar->GetLabelTextProperty(),
          colorBar->GetAnnotationTextProperty()}) {
      text->SetColor(0.92, 0.92, 0.92);
      text->SetFontSize(13);
      text->ShadowOff();
      text->BoldOff();
      text->ItalicOff();
    }
    colorBar->VisibilityOff();
    renderer.AddViewProp(colorBar);
  }

  detail::LineLayer* lines(LayerId id) {
    switch (id) {
      case LayerId::SuperpointMatches:
        return &superpointMatches;
      case LayerId::PointMatches:
        return &pointMatches;
      case LayerId::HypothesisInliers:
        return &hypothesisInliers;
      default:
        return nullptr;
    }
  }

  PointLayer source;
  PointLayer target;
  PointLayer sourceSuperpoints;
  PointLayer targetSuperpoints;
  detail::LineLayer superpointMatches;
  detail::LineLayer pointMatches;
  detail::LineLayer hypothesisInliers;
  PointLayer pickedSource;  ///< source frame, follows the source transform
  PointLayer pickedTarget;
  detail::LineLayer pickedPairs;
  vtkSmartPointer<vtkScalarBarActor> colorBar;
  std::optional<ColorBar> colorBarShown;
  /// The number beside each pick marker; source ones follow the source transform.
  struct PickLabel {
    vtkSmartPointer<vtkBillboardTextActor3D> actor;
    Eigen::Vector3f position;
    bool source = false;
  };
  std::vector<PickLabel> pickLabels;
};

CloudView::CloudView(QWidget* parent)
    : VtkView(parent), layers_(std::make_unique<Layers>(*scene().renderer)) {
  scene().renderer->SetBackground(kBackgroundColor[0] / 255.0, kBackgroundColor[1] / 255.0,
                                  kBackgroundColor[2] / 255.0);
}

CloudView::~CloudView() = default;

void CloudView::setSourceCloud(const PointCloud& cloud) {
  layers_->source.setPoints(cloud.points);
  applySourceTransform();  // the side-by-side offset depends on the extent
}

void CloudView::setTargetCloud(const PointCloud& cloud) {
  layers_->target.setPoints(cloud.points);
  applySourceTransform();
}

void CloudView::setSourceColors(const std::vector<Rgb>& colors) {
  layers_->source.setColors(colors);
  update();
}

void CloudView::setTargetColors(const std::vector<Rgb>& colors) {
  layers_->target.setColors(colors);
  update();
}

void CloudView::setSourceMask(const std::vector<bool>& drawn) {
  layers_->source.setMask(drawn);
  update();
}

void CloudView::setTargetMask(const std::vector<bool>& drawn) {
  layers_->target.setMask(drawn);
  update();
}

void CloudView::setColorBar(const std::optional<ColorBar>& bar) {
  layers_->colorBarShown = bar;
  vtkScalarBarActor& actor = *layers_->colorBar;
  if (!bar || bar->ramp.empty()) {
    layers_->colorBarShown.reset();
    actor.VisibilityOff();
    setRightMargin(0.0);
    update();
    return;
  }
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  table->SetNumberOfTableValues(static_cast<vtkIdType>(bar->ramp.size()));
  for (std::size_t i = 0; i < bar->ramp.size(); ++i) {
    const Rgb& c = bar->ramp[i];
    table->SetTableValue(static_cast<vtkIdType>(i), c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
  }
  table->SetTableRange(bar->min, bar->max > bar->min ? bar->max : bar->min + 1.0);
  if (bar->beyond) {
    const Rgb& c = *bar->beyond;
    table->SetAboveRangeColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
    table->UseAboveRangeColorOn();
  }
  table->Build();
  actor.SetLookupTable(table);
  actor.SetDrawAboveRangeSwatch(bar->beyond ? 1 : 0);
  actor.SetAboveRangeAnnotation(bar->beyondLabel.toUtf8().constData());
  actor.SetTitle(bar->title.toUtf8().constData());
  actor.VisibilityOn();
  setRightMargin(kColorBarShare);  // a fitted view keeps the clouds clear of the bar
  update();
}

const std::optional<ColorBar>& CloudView::colorBar() const noexcept {
  return layers_->colorBarShown;
}

void CloudView::setLevelOfDetailBudget(std::size_t pointsPerCloud) {
  lodBudget_ = pointsPerCloud;
  interactionChanged(isInteracting());
}

std::size_t CloudView::drawnPointCount() const {
  const auto drawn = [](const PointLayer& l) {
    if (l.actor->GetVisibility() == 0) return std::size_t{0};
    return l.showingLod ? static_cast<std::size_t>(l.lod->GetNumberOfPoints()) : l.drawnCount();
  };
  return drawn(layers_->source) + drawn(layers_->target);
}

void CloudView::interactionChanged(bool interacting) {
  layers_->source.useLod(interacting, lodBudget_);
  layers_->target.useLod(interacting, lodBudget_);
  update();
}

void CloudView::setSourcePose(const Eigen::Isometry3d& T_target_source) {
  T_target_source_ = T_target_source;
  applySourceTransform();
}

void CloudView::setPointSize(float pixels) {
  layers_->source.actor->GetProperty()->SetPointSize(pixels);
  layers_->target.actor->GetProperty()->SetPointSize(pixels);
  layers_->sourceSuperpoints.actor->GetProperty()->SetPointSize(pixels * kSuperpointScale);
  layers_->targetSuperpoints.actor->GetProperty()->SetPointSize(pixels * kSuperpointScale);
  update();
}

void CloudView::setSuperpoints(const std::vector<Eigen::Vector3f>& source,
                               const std::vector<Eigen::Vector3f>& target) {
  layers_->sourceSuperpoints.setPoints(source);
  layers_->targetSuperpoints.setPoints(target);
  sceneChanged();
}

void CloudView::setMatchLines(LayerId layer, const std::vector<MatchLine>& lines) {
  detail::LineLayer* target = layers_->lines(layer);
  if (target == nullptr) {
    return;
  }
  std::vector<detail::ColoredSegment> segments;
  segments.reserve(lines.size());
  for (const MatchLine& line : lines) {
    segments.push_back({line.source, line.target, line.color});
  }
  target->setSegments(std::move(segments));
  applySourceTransform();
}

void CloudView::setMinimumLineLength(LayerId layer, double metres) {
  if (detail::LineLayer* lines = layers_->lines(layer)) {
    lines->setMinimumLength(metres);
    sceneChanged();
  }
}

void CloudView::setLayerVisible(LayerId layer, bool visible) {
  switch (layer) {
    case LayerId::SourcePoints:
      layers_->source.setVisible(visible);
      break;
    case LayerId::TargetPoints:
      layers_->target.setVisible(visible);
      break;
    case LayerId::Superpoints:
      layers_->sourceSuperpoints.setVisible(visible);
      layers_->targetSuperpoints.setVisible(visible);
      break;
    default:
      layers_->lines(layer)->setVisible(visible);
      break;
  }
  sceneChanged();
}

bool CloudView::isLayerShown(LayerId layer) const {
  switch (layer) {
    case LayerId::SourcePoints:
      return layers_->source.actor->GetVisibility() != 0;
    case LayerId::TargetPoints:
      return layers_->target.actor->GetVisibility() != 0;
    case LayerId::Superpoints:
      return layers_->sourceSuperpoints.actor->GetVisibility() != 0 ||
             layers_->targetSuperpoints.actor->GetVisibility() != 0;
    default:
      return layers_->lines(layer)->isVisible();
  }
}

std::size_t CloudView::layerSize(LayerId layer) const {
  switch (layer) {
    case LayerId::SourcePoints:
      return layers_->source.count;
    case LayerId::TargetPoints:
      return layers_->target.count;
    case LayerId::Superpoints:
      return layers_->sourceSuperpoints.count + layers_->targetSuperpoints.count;
    default:
      return layers_->lines(layer)->size();
  }
}

void CloudView::setViewMode(ViewMode mode, int axis) {
  mode_ = mode;
  axis_ = std::clamp(axis, -1, 2);
  applySourceTransform();
}

Eigen::Vector3d CloudView::sourceOffset() const {
  const PointLayer& source = layers_->source;
  const PointLayer& target = layers_->target;
  if (mode_ != ViewMode::SideBySide || source.count == 0 || target.count == 0) {
    return Eigen::Vector3d::Zero();
  }
  const Eigen::Vector3d along =
      axis_ < 0 ? homeForward().cross(homeUp()).normalized() : Eigen::Vector3d::Unit(axis_);
  // Both boxes' eight corners (the source's under the pose) projected on the direction; the
  // source moves until its box starts past the target's with a gap, so the two never overlap
  // whatever the pose.
  const auto range = [&along](const PointLayer& layer, const Eigen::Isometry3d& T) {
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p((corner & 1) ? layer.box.max.x() : layer.box.min.x(),
                              (corner & 2) ? layer.box.max.y() : layer.box.min.y(),
                              (corner & 4) ? layer.box.max.z() : layer.box.min.z());
      const double v = along.dot(T * p);
      low = std::min(low, v);
      high = std::max(high, v);
    }
    return std::pair{low, high};
  };
  const auto [sourceLow, sourceHigh] = range(source, T_target_source_);
  const auto [targetLow, targetHigh] = range(target, Eigen::Isometry3d::Identity());
  const double largest = std::max(sourceHigh - sourceLow, targetHigh - targetLow);
  return along * (targetHigh - sourceLow + kSideBySideGap * largest);
}

Eigen::Isometry3d CloudView::viewFromSource() const {
  Eigen::Isometry3d T_view_source = T_target_source_;
  T_view_source.pretranslate(sourceOffset());
  return T_view_source;
}

Eigen::Matrix4d CloudView::viewToClip() {
  const double aspect = height() > 0 ? static_cast<double>(width()) / height() : 1.0;
  vtkMatrix4x4* m =
      scene().renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m->GetElement(r, c);
  return M;
}

std::optional<QPointF> CloudView::projectToWidget(const Eigen::Vector3d& viewPoint) {
  const Eigen::Vector4d h = viewToClip() * viewPoint.homogeneous();
  if (h.w() <= 0.0) {
    return std::nullopt;
  }
  const Eigen::Vector3d ndc = h.head<3>() / h.w();
  if (std::abs(ndc.z()) > 1.0) {
    return std::nullopt;
  }
  return QPointF((ndc.x() + 1.0) * 0.5 * width(), (1.0 - ndc.y()) * 0.5 * height());
}

std::optional<PickedPoint> CloudView::pick(const QPoint& position, double radiusPixels) {
  const Eigen::Matrix4d M = viewToClip();
  // What the user sees under the cursor: of the points whose drawn square covers it, the one
  // nearest the camera; when none covers it, the point drawn nearest to it within the radius.
  const double pointSize = layers_->source.actor->GetProperty()->GetPointSize();
  const double cover = 0.5 * pointSize + 1.0;
  std::optional<PickedPoint> front;
  double frontDepth = 2.0;
  std::optional<PickedPoint> nearest;
  double nearestD2 = radiusPixels * radiusPixels;
  const auto scan = [&](const PointLayer& layer, const Eigen::Matrix4d& P, PickedCloud cloud) {
    if (layer.actor->GetVisibility() == 0) {
      return;
    }
    const Eigen::Matrix4f Pf = P.cast<float>();
    for (std::size_t i = 0; i < layer.points.size(); ++i) {
      if (!layer.drawn(i)) continue;
      const Eigen::Vector4f h = Pf * layer.points[i].homogeneous();
      if (h.w() <= 0.0f) continue;
      const float invW = 1.0f / h.w();
      const double z = h.z() * invW;
      if (z < -1.0 || z > 1.0) continue;
      const double dx = (h.x() * invW + 1.0) * 0.5 * width() - position.x();
      const double dy = (1.0 - h.y() * invW) * 0.5 * height() - position.y();
      if (std::abs(dx) <= cover && std::abs(dy) <= cover && z < frontDepth) {
        frontDepth = z;
        front = PickedPoint{cloud, static_cast<int>(i), layer.points[i]};
      }
      const double d2 = dx * dx + dy * dy;
      if (d2 < nearestD2) {
        nearestD2 = d2;
        nearest = PickedPoint{cloud, static_cast<int>(i), layer.points[i]};
      }
    }
  };
  scan(layers_->target, M, PickedCloud::Target);
  scan(layers_->source, M * viewFromSource().matrix(), PickedCloud::Source);
  return front ? front : nearest;
}

void CloudView::setPickMarkers(const std::vector<PointPair>& pairs,
                               const std::optional<PickedPoint>& pending) {
  std::vector<Eigen::Vector3f> source;
  std::vector<Eigen::Vector3f> target;
  std::vector<detail::ColoredSegment> segments;
  for (Layers::PickLabel& label : layers_->pickLabels) {
    scene().renderer->RemoveViewProp(label.actor);
  }
  layers_->pickLabels.clear();
  const auto addLabel = [this](int number, const Eigen::Vector3f& position, bool inSource) {
    auto actor = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    actor->SetInput(std::to_string(number).c_str());
    vtkTextProperty* text = actor->GetTextProperty();
    text->SetFontSize(16);
    text->BoldOn();
    text->SetColor(1.0, 1.0, 1.0);
    text->SetBackgroundColor(0.1, 0.1, 0.1);
    text->SetBackgroundOpacity(0.7);
    text->SetJustificationToLeft();
    text->SetVerticalJustificationToBottom();
    actor->SetDisplayOffset(8, 6);  // beside the marker, not on it
    scene().renderer->AddViewProp(actor);
    layers_->pickLabels.push_back({actor, position, inSource});
  };
  int number = 0;
  for (const PointPair& p : pairs) {
    ++number;
    source.push_back(p.source.position);
    target.push_back(p.target.position);
    segments.push_back({p.source.position, p.target.position, palette::kPicked});
    addLabel(number, p.source.position, true);
    addLabel(number, p.target.position, false);
  }
  if (pending) {
    const bool inSource = pending->cloud == PickedCloud::Source;
    (inSource ? source : target).push_back(pending->position);
    addLabel(number + 1, pending->position, inSource);
  }
  layers_->pickedSource.setPoints(source);
  layers_->pickedTarget.setPoints(target);
  layers_->pickedPairs.setSegments(std::move(segments));
  applySourceTransform();
}

std::vector<QString> CloudView::pickLabels() const {
  std::vector<QString> labels;
  for (const Layers::PickLabel& label : layers_->pickLabels) {
    labels.push_back(QString::fromUtf8(label.actor->GetInput()));
  }
  return labels;
}

std::size_t CloudView::pickMarkerCount() const {
  return layers_->pickedSource.count + layers_->pickedTarget.count;
}

void CloudView::applySourceTransform() {
  const Eigen::Isometry3d T_view_source = viewFromSource();
  const auto matrix = detail::toVtkMatrix(T_view_source);
  layers_->source.actor->SetUserMatrix(matrix);
  layers_->sourceSuperpoints.actor->SetUserMatrix(matrix);
  layers_->pickedSource.actor->SetUserMatrix(matrix);
  layers_->pickedPairs.setSourceTransform(T_view_source);
  for (Layers::PickLabel& label : layers_->pickLabels) {
    const Eigen::Vector3d p = label.source ? T_view_source * label.position.cast<double>()
                                           : label.position.cast<double>();
    label.actor->SetPosition(p.x(), p.y(), p.z());
  }
  for (const LayerId id :
       {LayerId::SuperpointMatches, LayerId::PointMatches, LayerId::HypothesisInliers}) {
    layers_->lines(id)->setSourceTransform(T_view_source);
  }
  sceneChanged();
}

std::size_t CloudView::sourcePointCount() const noexcept { return layers_->source.count; }

std::size_t CloudView::targetPointCount() const noexcept { return layers_->target.count; }

}  // namespace pare::ui
