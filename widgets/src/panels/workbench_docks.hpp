#pragma once
// Private: the docks of the main window (Layers, Hypotheses, Metrics, History, Data).

class QDockWidget;

namespace pare::ui {
class MainWindow;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

class DataPanel;
class HypothesisPanel;
class LayerPanel;
class MetricsPanel;

struct WorkbenchDocks {
  LayerPanel* layers = nullptr;
  HypothesisPanel* hypotheses = nullptr;
  MetricsPanel* metrics = nullptr;
  DataPanel* data = nullptr;
  QDockWidget* layersDock = nullptr;
  QDockWidget* hypothesesDock = nullptr;
  QDockWidget* metricsDock = nullptr;
  QDockWidget* historyDock = nullptr;
  QDockWidget* dataDock = nullptr;
};

/// Adds the docks to @p window: Layers on the left; Hypotheses, then Metrics, History and Data
/// (tabbed) on the right.
WorkbenchDocks buildWorkbenchDocks(MainWindow& window, Session& session);

}  // namespace pare::ui::detail
