#pragma once
// Private: the docks of the main window (Layers, Point pairs, Nudge, Hypotheses, Metrics,
// History, Data).

class QDockWidget;

namespace pare::ui {
class MainWindow;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

class BatchPanel;
class DataPanel;
class HypothesisPanel;
class LayerPanel;
class MetricsPanel;
class PointPairsPanel;

struct WorkbenchDocks {
  LayerPanel* layers = nullptr;
  HypothesisPanel* hypotheses = nullptr;
  MetricsPanel* metrics = nullptr;
  DataPanel* data = nullptr;
  PointPairsPanel* pairs = nullptr;
  QDockWidget* layersDock = nullptr;
  QDockWidget* hypothesesDock = nullptr;
  QDockWidget* metricsDock = nullptr;
  QDockWidget* historyDock = nullptr;
  QDockWidget* dataDock = nullptr;
  QDockWidget* pairsDock = nullptr;
  QDockWidget* nudgeDock = nullptr;
  BatchPanel* batch = nullptr;
  QDockWidget* batchDock = nullptr;  ///< bottom, hidden until a set is opened
};

/// Adds the docks to @p window: Layers, Point pairs and Nudge (tabbed) on the left; Hypotheses,
/// then Metrics, History and Data (tabbed) on the right.
WorkbenchDocks buildWorkbenchDocks(MainWindow& window, Session& session);

}  // namespace pare::ui::detail
