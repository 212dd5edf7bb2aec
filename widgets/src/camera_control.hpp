#pragma once
// Private: camera moves for VtkView, written against vtkCamera directly (no VTK interactor).

#include <Eigen/Core>

class vtkRenderer;

namespace pare::ui::detail {

/// Degrees of orbit per pixel of drag, for a viewport @p heightPixels high.
[[nodiscard]] double orbitDegreesPerPixel(int heightPixels) noexcept;

/// Rotates the active camera of @p renderer about its focal point.
void orbitCamera(vtkRenderer& renderer, double azimuthDeg, double elevationDeg);
/// Translates camera and focal point so the scene follows a drag of (dx, dy) pixels (Qt
/// convention: y grows downwards) in a viewport @p heightPixels high.
void panCamera(vtkRenderer& renderer, double dxPixels, double dyPixels, int heightPixels);
/// Dollies the camera (factor > 1 moves closer); parallel projection scales instead.
void zoomCamera(vtkRenderer& renderer, double factor);
/// Looks along @p forward with @p up on top (unit, orthogonal) at the bounds of every visible
/// prop, for a viewport of @p aspect = width / height (the widget's, which is current even
/// before VTK sees a resize). The props are fitted into the left 1 - @p rightMargin of the
/// width (the window centre moves left with them), leaving the right edge to an overlay.
void resetCamera(vtkRenderer& renderer, double aspect, const Eigen::Vector3d& forward,
                 const Eigen::Vector3d& up, double rightMargin = 0.0);

}  // namespace pare::ui::detail
