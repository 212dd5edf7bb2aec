#pragma once
// --bench-render: frames per second of the 3D view on the loaded pair, at full detail and with
// the level of detail used while the camera moves. A benchmark (printed figures), not a test.

namespace pare::ui {
class MainWindow;
}

namespace pare::app {

/// Orbits the camera @p frames times in each mode, rendering each frame synchronously (with
/// glFinish), prints one line per mode to stdout and returns the exit code (0).
int runRenderBench(ui::MainWindow& window, int frames);

}  // namespace pare::app
