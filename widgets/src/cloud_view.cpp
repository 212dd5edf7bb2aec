#include <pare/widgets/cloud_view.hpp>

#include "cloud_actor.hpp"
#include "scene/line_layer.hpp"
#include "vtk_scene.hpp"

#include <vtkMapper.h>
#include <vtkProperty.h>

#include <algorithm>

namespace pare::ui {

namespace {

constexpr float kSuperpointScale = 3.0f;
constexpr double kSideBySideGap = 1.15;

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

  PointLayer(vtkRenderer& renderer, const Rgb& color, float size) {
    data = detail::makePointPolyData({});
    actor = detail::makePointActor(data, color, size);
    actor->VisibilityOff();
    renderer.AddActor(actor);
  }

  void setPoints(const std::vector<Eigen::Vector3f>& points) {
    data = detail::makePointPolyData(points);
    actor->GetMapper()->SetInputDataObject(data);
    actor->GetMapper()->ScalarVisibilityOff();
    count = points.size();
    extent = points.empty() ? Eigen::Vector3f::Zero() : computeBounds(points).extent();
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
        hypothesisInliers(renderer, 2.0f) {}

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
  detail::setPointColors(*layers_->source.actor, *layers_->source.data, colors);
  update();
}

void CloudView::setTargetColors(const std::vector<Rgb>& colors) {
  detail::setPointColors(*layers_->target.actor, *layers_->target.data, colors);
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
  axis_ = std::clamp(axis, 0, 2);
  applySourceTransform();
}

Eigen::Vector3d CloudView::sourceOffset() const {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (mode_ == ViewMode::SideBySide) {
    const float extent = std::max(layers_->source.extent[axis_], layers_->target.extent[axis_]);
    offset[axis_] = kSideBySideGap * static_cast<double>(extent);
  }
  return offset;
}

void CloudView::applySourceTransform() {
  Eigen::Isometry3d T_view_source = T_target_source_;
  T_view_source.pretranslate(sourceOffset());
  const auto matrix = detail::toVtkMatrix(T_view_source);
  layers_->source.actor->SetUserMatrix(matrix);
  layers_->sourceSuperpoints.actor->SetUserMatrix(matrix);
  for (const LayerId id :
       {LayerId::SuperpointMatches, LayerId::PointMatches, LayerId::HypothesisInliers}) {
    layers_->lines(id)->setSourceTransform(T_view_source);
  }
  sceneChanged();
}

std::size_t CloudView::sourcePointCount() const noexcept { return layers_->source.count; }

std::size_t CloudView::targetPointCount() const noexcept { return layers_->target.count; }

}  // namespace pare::ui
