#include "render_bench.hpp"

#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QElapsedTimer>
#include <QOpenGLContext>
#include <QOpenGLFunctions>

#include <cstdio>

namespace pare::app {

namespace {

struct Measured {
  double fps = 0.0;
  std::size_t drawn = 0;
};

Measured measure(ui::CloudView& view, bool interacting, int frames) {
  view.setInteracting(interacting);
  for (int i = 0; i < 3; ++i) {  // warm-up: buffers uploaded, shaders compiled
    view.orbit(1.0, 0.0);
    view.renderNow();
  }
  QElapsedTimer clock;
  clock.start();
  for (int i = 0; i < frames; ++i) {
    view.orbit(360.0 / frames, 0.0);
    view.renderNow();
  }
  const double seconds = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
  Measured m{frames / seconds, view.drawnPointCount()};
  view.setInteracting(false);
  return m;
}

}  // namespace

int runRenderBench(ui::MainWindow& window, int frames) {
  ui::CloudView& view = window.cloudView();
  const auto& session = window.session();
  view.resetView();
  const char* renderer = nullptr;
  if (QOpenGLContext* context = view.context()) {
    view.makeCurrent();
    renderer = reinterpret_cast<const char*>(context->functions()->glGetString(GL_RENDERER));
    view.doneCurrent();
  }
  std::printf("render bench: view %dx%d, %s; source %zu + target %zu points, %d frames per mode\n",
              view.width(), view.height(), renderer != nullptr ? renderer : "unknown renderer",
              session.source() ? session.source()->size() : 0,
              session.target() ? session.target()->size() : 0, frames);
  const Measured full = measure(view, false, frames);
  std::printf("  full detail:            %6.1f fps  (%zu points drawn)\n", full.fps, full.drawn);
  const Measured lod = measure(view, true, frames);
  std::printf("  interacting (LOD %zu):  %6.1f fps  (%zu points drawn)\n",
              view.levelOfDetailBudget(), lod.fps, lod.drawn);
  std::fflush(stdout);
  return 0;
}

}  // namespace pare::app
