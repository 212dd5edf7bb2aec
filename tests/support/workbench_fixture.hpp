#pragma once
// Shared by the workbench's widget tests: the bundled sample pair and the window they run on.
// Header-only, for the tests that link pare_widgets.

#include <pare/widgets/main_window.hpp>

#include <QString>

#include "test_support.hpp"

namespace pare::test {

/// A file of the bundled sample pair (resources/sample): "src.npy", "ref.npy", "gt.npy".
inline QString samplePath(const char* name) {
  return QString::fromStdString((resourcesDir() / "sample" / name).string());
}

/// Loads the bundled pair into @p window, with its ground truth unless told otherwise.
inline void loadSample(ui::MainWindow& window, bool groundTruth = true) {
  window.loadSource(samplePath("src.npy"));
  window.loadTarget(samplePath("ref.npy"));
  if (groundTruth) window.loadGroundTruth(samplePath("gt.npy"));
}

}  // namespace pare::test
