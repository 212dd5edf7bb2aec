#include "camera_control.hpp"

#include <vtkCamera.h>
#include <vtkMath.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace pare::ui::detail {

namespace {

constexpr double kOrbitDegreesPerViewport = 200.0;  // a full-height drag turns 200 degrees
constexpr double kResetDolly = 1.3;  // the bounding sphere leaves wide margins: come closer

/// World-space length of one pixel at the focal point.
double worldPerPixel(vtkCamera& camera, int heightPixels) {
  const double height = std::max(1, heightPixels);
  if (camera.GetParallelProjection() != 0) {
    return 2.0 * camera.GetParallelScale() / height;
  }
  const double halfAngle = vtkMath::RadiansFromDegrees(camera.GetViewAngle()) / 2.0;
  return 2.0 * camera.GetDistance() * std::tan(halfAngle) / height;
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

void resetCamera(vtkRenderer& renderer) {
  vtkCamera* camera = renderer.GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(0.0, 0.0, -1.0);
  camera->SetViewUp(0.0, -1.0, 0.0);
  renderer.ResetCamera();  // keeps the direction, fits the bounding sphere of the visible props
  camera->Dolly(kResetDolly);
  renderer.ResetCameraClippingRange();
}

}  // namespace pare::ui::detail
