#include <pare/widgets/vtk_view.hpp>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>
#include <QTimer>
#include <QWheelEvent>

#include <vtkCommand.h>
#include <vtkOpenGLState.h>

#include <algorithm>
#include <cmath>

#include "camera_control.hpp"
#include "vtk_scene.hpp"

namespace pare::ui {

namespace {

constexpr double kWheelZoomPerStep = 1.1;   // one wheel notch (120 units) dollies by 10 %
constexpr double kDragZoomPerPixel = 1.01;  // right drag: 1 % per pixel
constexpr int kClickSlopPixels = 4;         // a press and release closer than this is a click
constexpr double kBackground[3] = {30.0 / 255.0, 30.0 / 255.0, 36.0 / 255.0};

/// Answers VTK's "make current" and "is current" questions with the widget's context, so VTK
/// only issues OpenGL calls (including resource release) while that context is current.
class ContextObserver {
public:
  explicit ContextObserver(QOpenGLWidget& widget) : widget_(widget) {}

  void onEvent(vtkObject* /*caller*/, unsigned long eventId, void* callData) {
    QOpenGLContext* own = widget_.context();
    const bool current = own != nullptr && QOpenGLContext::currentContext() == own;
    if (eventId == vtkCommand::WindowMakeCurrentEvent) {
      if (own != nullptr && !current) {
        widget_.makeCurrent();
      }
    } else if (eventId == vtkCommand::WindowIsCurrentEvent && callData != nullptr) {
      *static_cast<bool*>(callData) = current;
    }
  }

private:
  QOpenGLWidget& widget_;
};

}  // namespace

struct detail::VtkSceneObservers {
  explicit VtkSceneObservers(QOpenGLWidget& widget) : observer(widget) {}
  ContextObserver observer;
};

detail::VtkScene::VtkScene() = default;
detail::VtkScene::~VtkScene() = default;

VtkView::VtkView(QWidget* parent)
    : QOpenGLWidget(parent), scene_(std::make_unique<detail::VtkScene>()) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
  wheelIdle_ = new QTimer(this);
  wheelIdle_->setSingleShot(true);
  wheelIdle_->setInterval(250);
  connect(wheelIdle_, &QTimer::timeout, this, [this] {
    if (drag_ == Drag::None) setInteracting(false);
  });
  auto& scene = *scene_;
  scene.observers = std::make_unique<detail::VtkSceneObservers>(*this);
  scene.window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  scene.window->SetOwnContext(false);
  scene.window->SetMultiSamples(0);  // points stay exactly their colour; no resolve pass
  scene.renderer = vtkSmartPointer<vtkRenderer>::New();
  scene.renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  scene.renderer->SetBackgroundAlpha(1.0);  // VTK clears to alpha 0 by default
  scene.window->AddRenderer(scene.renderer);
  auto* observer = &scene.observers->observer;
  scene.window->AddObserver(vtkCommand::WindowMakeCurrentEvent, observer,
                            &ContextObserver::onEvent);
  scene.window->AddObserver(vtkCommand::WindowIsCurrentEvent, observer, &ContextObserver::onEvent);
  detail::resetCamera(*scene.renderer, aspectRatio(), homeForward_, homeUp_, rightMargin_);
}

VtkView::~VtkView() {
  if (context() != nullptr) {
    disconnect(context(), nullptr, this, nullptr);
  }
  releaseGraphics();
}

void VtkView::setDefaultSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setAlphaBufferSize(8);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

void VtkView::initializeGL() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &VtkView::releaseGraphics,
          Qt::UniqueConnection);
  auto& window = *scene_->window;
  window.SetMapped(1);
  window.SetIsCurrent(true);
  const double ratio = devicePixelRatioF();
  window.SetSize(static_cast<int>(std::lround(width() * ratio)),
                 static_cast<int>(std::lround(height() * ratio)));
  window.OpenGLInit();
  window.SetFrameBlitModeToBlitToCurrent();
  scene_->glReady = true;
}

void VtkView::resizeGL(int width, int height) {
  const double ratio = devicePixelRatioF();
  scene_->window->SetSize(static_cast<int>(std::lround(width * ratio)),
                          static_cast<int>(std::lround(height * ratio)));
  if (fitOnResize_) {
    // The fit depends on the aspect ratio.
    detail::resetCamera(
        *scene_->renderer,
        static_cast<double>(std::max(width, 1)) / static_cast<double>(std::max(height, 1)),
        homeForward_, homeUp_, rightMargin_);
  }
}

void VtkView::paintGL() {
  if (!scene_->glReady) {
    return;
  }
  auto& window = *scene_->window;
  // Qt bound its own framebuffer and may have changed other state: resynchronise VTK's cache.
  vtkOpenGLState* state = window.GetState();
  state->Reset();
  state->Push();
  window.SetReadyForRendering(true);
  window.Render();
  window.SetReadyForRendering(false);
  state->Pop();
}

void VtkView::releaseGraphics() {
  if (!scene_->glReady) {
    return;
  }
  makeCurrent();
  scene_->window->Finalize();
  doneCurrent();
  scene_->glReady = false;
}

double VtkView::aspectRatio() const {
  return static_cast<double>(std::max(width(), 1)) / static_cast<double>(std::max(height(), 1));
}

void VtkView::setHomeDirection(const Eigen::Vector3d& forward, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = forward.normalized();
  const Eigen::Vector3d u = (up - up.dot(f) * f).normalized();
  if (!f.allFinite() || !u.allFinite()) {
    return;  // a zero or parallel pair names no view: keep the current one
  }
  homeForward_ = f;
  homeUp_ = u;
}

void VtkView::resetView() {
  detail::resetCamera(*scene_->renderer, aspectRatio(), homeForward_, homeUp_, rightMargin_);
  fitOnResize_ = true;
  cameraMoved();
}

void VtkView::setRightMargin(double share) {
  const double margin = std::clamp(share, 0.0, 0.5);
  if (margin == rightMargin_) return;
  rightMargin_ = margin;
  if (fitOnResize_) resetView();
}

void VtkView::orbit(double azimuthDeg, double elevationDeg) {
  detail::orbitCamera(*scene_->renderer, azimuthDeg, elevationDeg);
  fitOnResize_ = false;
  cameraMoved();
}

void VtkView::pan(double dxPixels, double dyPixels) {
  detail::panCamera(*scene_->renderer, dxPixels, dyPixels, height());
  fitOnResize_ = false;
  cameraMoved();
}

void VtkView::zoom(double factor) {
  detail::zoomCamera(*scene_->renderer, factor);
  fitOnResize_ = false;
  cameraMoved();
}

void VtkView::sceneChanged() {
  scene_->renderer->ResetCameraClippingRange();
  update();
}

void VtkView::cameraMoved() {
  update();
  Q_EMIT cameraChanged();
}

void VtkView::mousePressEvent(QMouseEvent* event) {
  const bool shift = (event->modifiers() & Qt::ShiftModifier) != 0;
  switch (event->button()) {
    case Qt::LeftButton:
      drag_ = shift ? Drag::Pan : Drag::Orbit;
      break;
    case Qt::MiddleButton:
      drag_ = Drag::Pan;
      break;
    case Qt::RightButton:
      drag_ = Drag::Zoom;
      break;
    default:
      QOpenGLWidget::mousePressEvent(event);
      return;
  }
  lastMousePos_ = event->position().toPoint();
  pressPos_ = lastMousePos_;
  clickCandidate_ = event->button() == Qt::LeftButton && event->modifiers() == Qt::NoModifier;
  event->accept();
}

void VtkView::mouseMoveEvent(QMouseEvent* event) {
  if (drag_ == Drag::None) {
    QOpenGLWidget::mouseMoveEvent(event);
    return;
  }
  const QPoint pos = event->position().toPoint();
  const QPoint delta = pos - lastMousePos_;
  lastMousePos_ = pos;
  if ((pos - pressPos_).manhattanLength() >= kClickSlopPixels) {
    clickCandidate_ = false;
    setInteracting(true);
  }
  if (drag_ == Drag::Orbit) {
    const double k = detail::orbitDegreesPerPixel(height());
    orbit(-k * delta.x(), k * delta.y());
  } else if (drag_ == Drag::Pan) {
    pan(delta.x(), delta.y());
  } else {
    zoom(std::pow(kDragZoomPerPixel, -delta.y()));
  }
  event->accept();
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  drag_ = Drag::None;
  setInteracting(false);
  const QPoint pos = event->position().toPoint();
  if (clickCandidate_ && event->button() == Qt::LeftButton &&
      (pos - pressPos_).manhattanLength() < kClickSlopPixels) {
    clickCandidate_ = false;
    Q_EMIT clicked(pos);
  }
  event->accept();
}

void VtkView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0.0) {
    setInteracting(true);
    wheelIdle_->start();
    zoom(std::pow(kWheelZoomPerStep, steps));
  }
  event->accept();
}

void VtkView::setInteracting(bool interacting) {
  if (interacting == interacting_) {
    return;
  }
  interacting_ = interacting;
  interactionChanged(interacting);
  update();
}

void VtkView::renderNow() {
  makeCurrent();
  paintGL();
  context()->functions()->glFinish();
  doneCurrent();
}

void VtkView::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_R && (event->modifiers() & ~Qt::KeypadModifier) == 0) {
    resetView();
    event->accept();
    return;
  }
  QOpenGLWidget::keyPressEvent(event);
}

}  // namespace pare::ui
