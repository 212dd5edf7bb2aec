#include "camera_control.hpp"

#include <Eigen/Geometry>
#include <vtkCamera.h>
#include <vtkMath.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace pare::ui::detail {

namespace {

constexpr double kOrbitDegreesPerViewport = 200.0;  // a full-height drag turns 200 degrees
constexpr double kFitMargin = 0.92;  // the fitted box fills 92 % of the tighter dimension

/// World-space length of one pixel at the focal point.
double worldPerPixel(vtkCamera& camera, int heightPixels) {
  const double height = std::max(1, heightPixels);
  if (camera.GetParallelProjection() != 0) {
    return 2.0 * camera.GetParallelScale() / height;
  }
  const double halfAngle = vtkMath::RadiansFromDegrees(camera.GetViewAngle()) / 2.0;
  return 2.0 * camera.GetDistance() * std::tan(halfAngle) / height;
}

/// Camera distance from the box centre at which every corner of @p bounds is inside the view
/// frustum looking along @p forward with @p up on top (perspective, vertical view angle
/// @p angleDeg).
double fitDistance(const double bounds[6], const Eigen::Vector3d& forward,
                   const Eigen::Vector3d& up, double angleDeg, double aspect) {
  const double tanV = std::tan(vtkMath::RadiansFromDegrees(angleDeg) / 2.0) * kFitMargin;
  const double tanH = tanV * std::max(aspect, 1e-3);
  const Eigen::Vector3d centre((bounds[0] + bounds[1]) / 2.0, (bounds[2] + bounds[3]) / 2.0,
                               (bounds[4] + bounds[5]) / 2.0);
  const Eigen::Vector3d right = forward.cross(up);
  double distance = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d d =
        Eigen::Vector3d(bounds[(corner & 1) != 0 ? 1 : 0], bounds[(corner & 2) != 0 ? 3 : 2],
                        bounds[(corner & 4) != 0 ? 5 : 4]) -
        centre;
    const double depth = d.dot(forward);  // positive: further from the camera than the centre
    distance = std::max(
        {distance, std::abs(d.dot(right)) / tanH - depth, std::abs(d.dot(up)) / tanV - depth});
  }
  return distance;
}

}  // namespace

double orbitDegreesPerPixel(int heightPixels) noexcept {
  return kOrbitDegreesPerViewport / std::max(1, heightPixels);
}

void orbitCamera(vtkRenderer& renderer, double azimuthDeg, double elevationDeg) {
  vtkCamera* camera = renderer.GetActiveCamera();
  camera->Azimuth(azimuthDeg);
  camera->Elevation(elevationDeg);
  camera->OrthogonalizeViewUp();
  renderer.ResetCameraClippingRange();
}

void panCamera(vtkRenderer& renderer, double dxPixels, double dyPixels, int heightPixels) {
  vtkCamera* camera = renderer.GetActiveCamera();
  double up[3];
  double forward[3];
  double right[3];
  camera->GetViewUp(up);
  camera->GetDirectionOfProjection(forward);
  vtkMath::Cross(forward, up, right);
  vtkMath::Normalize(right);
  vtkMath::Normalize(up);
  const double scale = worldPerPixel(*camera, heightPixels);
  double focal[3];
  double position[3];
  camera->GetFocalPoint(focal);
  camera->GetPosition(position);
  for (int i = 0; i < 3; ++i) {
    // The scene follows the cursor, so the camera moves the other way.
    const double delta = (-dxPixels * right[i] + dyPixels * up[i]) * scale;
    focal[i] += delta;
    position[i] += delta;
  }
  camera->SetFocalPoint(focal);
  camera->SetPosition(position);
  renderer.ResetCameraClippingRange();
}

void zoomCamera(vtkRenderer& renderer, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) {
    return;
  }
  vtkCamera* camera = renderer.GetActiveCamera();
  if (camera->GetParallelProjection() != 0) {
    camera->SetParallelScale(camera->GetParallelScale() / factor);
  } else {
    camera->Dolly(factor);
  }
  renderer.ResetCameraClippingRange();
}

void resetCamera(vtkRenderer& renderer, double aspect, const Eigen::Vector3d& forward,
                 const Eigen::Vector3d& up, double rightMargin) {
  vtkCamera* camera = renderer.GetActiveCamera();
  // The frustum spans (centre -+ 1) half-widths, so a window centre of +m puts the focal point
  // at -m in normalised coordinates: the middle of the free part [-1, 1 - 2m].
  const double margin = std::clamp(rightMargin, 0.0, 0.5);
  camera->SetWindowCenter(margin, 0.0);
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(-forward.x(), -forward.y(), -forward.z());
  camera->SetViewUp(up.x(), up.y(), up.z());
  renderer.ResetCamera();  // keeps the direction, fits the bounding sphere of the visible props
  double bounds[6];
  renderer.ComputeVisiblePropBounds(bounds);
  if (vtkMath::AreBoundsInitialized(bounds) && camera->GetParallelProjection() == 0) {
    // The sphere leaves wide margins (and cuts wide scenes in narrow views): fit the box.
    const double distance =
        fitDistance(bounds, forward, up, camera->GetViewAngle(), aspect * (1.0 - margin));
    const Eigen::Vector3d centre((bounds[0] + bounds[1]) / 2.0, (bounds[2] + bounds[3]) / 2.0,
                                 (bounds[4] + bounds[5]) / 2.0);
    const Eigen::Vector3d position = centre - std::max(distance, 1e-6) * forward;
    camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
    camera->SetPosition(position.x(), position.y(), position.z());
  }
  renderer.ResetCameraClippingRange();
}

}  // namespace pare::ui::detail
