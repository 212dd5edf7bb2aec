#pragma once
/// @file vtk_view.hpp
/// @brief A Qt 6 QOpenGLWidget hosting a VTK render window (Debian's VTK Qt module is Qt 5, so
///        QVTKOpenGLNativeWidget is not available; this is our own bridge).

#include <QOpenGLWidget>
#include <QPoint>

#include <Eigen/Core>

#include <memory>

class QKeyEvent;
class QTimer;
class QMouseEvent;
class QWheelEvent;

namespace pare::ui {

namespace detail {
struct VtkScene;  // VTK objects (render window, renderer); defined in widgets/src/vtk_scene.hpp
}

/// @brief Renders one VTK renderer into a QOpenGLWidget and drives its camera with the mouse:
///        left drag orbits, middle drag or shift + left drag pans, wheel and right drag zoom,
///        R resets the view.
/// @note GUI thread only, like every VTK object. The public interface names no VTK type;
///       subclasses inside pare_widgets reach the renderer through scene().
class VtkView : public QOpenGLWidget {
  Q_OBJECT

public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  VtkView(const VtkView&) = delete;
  VtkView& operator=(const VtkView&) = delete;

  /// @brief Sets the default QSurfaceFormat VTK needs (OpenGL 3.2 core, depth 24, stencil 8).
  ///        Call it once before constructing the QApplication.
  static void setDefaultSurfaceFormat();

  /// @brief The view resetView() opens: looking along @p forward with @p up on top (made unit
  ///        and orthogonal). Default: +z with -y up, the sensor view of RGB-D / 3DMatch data.
  void setHomeDirection(const Eigen::Vector3d& forward, const Eigen::Vector3d& up);
  [[nodiscard]] const Eigen::Vector3d& homeForward() const noexcept { return homeForward_; }
  [[nodiscard]] const Eigen::Vector3d& homeUp() const noexcept { return homeUp_; }
  /// @brief Looks along the home direction and fits every visible prop. Until the camera is
  ///        moved, a resize fits again.
  void resetView();
  /// @brief True while resetView() was the last camera change (no orbit, pan or zoom since):
  ///        then resizes fit again, and so may owners when the scene moves.
  [[nodiscard]] bool fitsAutomatically() const noexcept { return fitOnResize_; }
  /// @brief The share of the width (0 to 0.5) that resetView() keeps free on the right for an
  ///        overlay such as a colour bar. Applied at the next fit; fits now when the view fits
  ///        automatically.
  void setRightMargin(double share);
  [[nodiscard]] double rightMargin() const noexcept { return rightMargin_; }
  /// @brief Rotates the camera about the focal point [deg].
  void orbit(double azimuthDeg, double elevationDeg);
  /// @brief Moves camera and focal point in the view plane by a drag of (dx, dy) widget pixels.
  void pan(double dxPixels, double dyPixels);
  /// @brief Moves the camera towards the focal point; factor > 1 zooms in.
  void zoom(double factor);

  /// @brief True while the camera is being moved (a drag, or until 250 ms after the last wheel
  ///        step); subclasses draw less then (interactionChanged()).
  [[nodiscard]] bool isInteracting() const noexcept { return interacting_; }
  void setInteracting(bool interacting);
  /// @brief Renders one frame now and waits until OpenGL has finished it (benchmarks).
  void renderNow();

Q_SIGNALS:
  /// @brief The camera moved (orbit, pan, zoom, reset).
  void cameraChanged();
  /// @brief A left click without drag (press and release less than 4 px apart, no modifier).
  void clicked(QPoint position);

protected:
  void initializeGL() override;
  void resizeGL(int width, int height) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

  /// @brief The VTK side, for subclasses implemented inside pare_widgets.
  [[nodiscard]] detail::VtkScene& scene() noexcept { return *scene_; }
  /// @brief Call after changing props: updates clipping planes and schedules a repaint.
  void sceneChanged();
  /// @brief isInteracting() changed.
  virtual void interactionChanged(bool interacting) { (void)interacting; }

private:
  enum class Drag { None, Orbit, Pan, Zoom };

  void releaseGraphics();
  void cameraMoved();
  [[nodiscard]] double aspectRatio() const;  ///< widget width / height

  std::unique_ptr<detail::VtkScene> scene_;
  Drag drag_ = Drag::None;
  bool fitOnResize_ = true;   ///< resetView() was the last camera change
  double rightMargin_ = 0.0;  ///< setRightMargin()
  Eigen::Vector3d homeForward_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d homeUp_ = -Eigen::Vector3d::UnitY();
  QPoint lastMousePos_;
  QPoint pressPos_;
  bool clickCandidate_ = false;  ///< a plain left press not yet dragged away
  bool interacting_ = false;
  QTimer* wheelIdle_ = nullptr;  ///< ends the interaction after the last wheel step
};

}  // namespace pare::ui
