#pragma once
// Shared by the workbench's widget tests: the bundled sample pair and the window they run on.
// Header-only, for the tests that link pare_widgets.

#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QString>

#include <memory>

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

/// Replaces the session's clouds with copies scaled by @p factor (0.01: a room scan becomes a
/// few-centimetre object), under the names "small-src" / "small-tgt".
inline void scaleClouds(ui::Session& session, float factor) {
  auto source = std::make_shared<PointCloud>(*session.source());
  for (auto& p : source->points) p *= factor;
  auto target = std::make_shared<PointCloud>(*session.target());
  for (auto& p : target->points) p *= factor;
  session.setSource(source, QStringLiteral("small-src"));
  session.setTarget(target, QStringLiteral("small-tgt"));
}

}  // namespace pare::test
