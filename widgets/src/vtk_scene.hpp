#pragma once
// Private: the VTK objects behind a pare::ui::VtkView. Included only inside pare_widgets.

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <memory>

namespace pare::ui::detail {

struct VtkSceneObservers;  // defined in vtk_view.cpp

struct VtkScene {
  VtkScene();
  ~VtkScene();
  VtkScene(const VtkScene&) = delete;
  VtkScene& operator=(const VtkScene&) = delete;
  /// Declared first so it outlives the window, whose destructor may still ask for the context.
  std::unique_ptr<VtkSceneObservers> observers;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkSmartPointer<vtkRenderer> renderer;
  bool glReady = false;  ///< OpenGLInit() ran in the widget's current context
};

}  // namespace pare::ui::detail
