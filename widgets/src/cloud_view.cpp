#include <pare/widgets/cloud_view.hpp>

#include "cloud_actor.hpp"
#include "vtk_scene.hpp"

#include <vtkMapper.h>
#include <vtkProperty.h>

namespace pare::ui {

namespace {

/// One cloud on screen: its actor and the number of points it draws.
struct CloudLayer {
  vtkSmartPointer<vtkActor> actor;
  std::size_t count = 0;

  CloudLayer(vtkRenderer& renderer, const Rgb& color) {
    actor = detail::makePointActor(detail::makePointPolyData({}), color,
                                   CloudView::kDefaultPointSize);
    actor->VisibilityOff();
    renderer.AddActor(actor);
  }

  void setPoints(const PointCloud& cloud) {
    actor->GetMapper()->SetInputDataObject(detail::makePointPolyData(cloud.points));
    count = cloud.size();
    actor->SetVisibility(count > 0 ? 1 : 0);
  }
};

}  // namespace

struct CloudView::Layers {
  explicit Layers(vtkRenderer& renderer)
      : source(renderer, kSourceColor), target(renderer, kTargetColor) {}
  CloudLayer source;
  CloudLayer target;
};

CloudView::CloudView(QWidget* parent)
    : VtkView(parent), layers_(std::make_unique<Layers>(*scene().renderer)) {
  scene().renderer->SetBackground(kBackgroundColor[0] / 255.0, kBackgroundColor[1] / 255.0,
                                  kBackgroundColor[2] / 255.0);
}

CloudView::~CloudView() = default;

void CloudView::setSourceCloud(const PointCloud& cloud) {
  layers_->source.setPoints(cloud);
  sceneChanged();
}

void CloudView::setTargetCloud(const PointCloud& cloud) {
  layers_->target.setPoints(cloud);
  sceneChanged();
}

void CloudView::setSourcePose(const Eigen::Isometry3d& T_target_source) {
  T_target_source_ = T_target_source;
  layers_->source.actor->SetUserMatrix(detail::toVtkMatrix(T_target_source));
  sceneChanged();
}

void CloudView::setPointSize(float pixels) {
  layers_->source.actor->GetProperty()->SetPointSize(pixels);
  layers_->target.actor->GetProperty()->SetPointSize(pixels);
  update();
}

std::size_t CloudView::sourcePointCount() const noexcept { return layers_->source.count; }

std::size_t CloudView::targetPointCount() const noexcept { return layers_->target.count; }

}  // namespace pare::ui
