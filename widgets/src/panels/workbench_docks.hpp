#pragma once
// Private: the docks of the main window (Layers, Hypotheses, Metrics, History).

class QDockWidget;

namespace pare::ui {
class MainWindow;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

class HypothesisPanel;
class LayerPanel;
class MetricsPanel;

struct WorkbenchDocks {
  LayerPanel* layers = nullptr;
  HypothesisPanel* hypotheses = nullptr;
  MetricsPanel* metrics = nullptr;
  QDockWidget* layersDock = nullptr;
  QDockWidget* hypothesesDock = nullptr;
  QDockWidget* metricsDock = nullptr;
  QDockWidget* historyDock = nullptr;
};

/// Adds the four docks to @p window: Layers on the left; Hypotheses, Metrics and History on the
/// right.
WorkbenchDocks buildWorkbenchDocks(MainWindow& window, Session& session);

}  // namespace pare::ui::detail
