#include "workbench_docks.hpp"

#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QDockWidget>
#include <QUndoView>

#include "../batch/batch_panel.hpp"
#include "data_panel.hpp"
#include "hypothesis_panel.hpp"
#include "layer_panel.hpp"
#include "metrics_panel.hpp"
#include "nudge_panel.hpp"
#include "point_pairs_panel.hpp"

namespace pare::ui::detail {

namespace {

QDockWidget* addDock(MainWindow& window, QWidget* panel, const QString& title, const char* name,
                     Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, &window);
  dock->setObjectName(QLatin1String(name));
  dock->setWidget(panel);
  window.addDockWidget(area, dock);
  return dock;
}

}  // namespace

WorkbenchDocks buildWorkbenchDocks(MainWindow& window, Session& session) {
  WorkbenchDocks docks;
  docks.layers = new LayerPanel(session);
  docks.hypotheses = new HypothesisPanel(session);
  docks.metrics = new MetricsPanel(session);
  docks.data = new DataPanel(session);
  docks.pairs = new PointPairsPanel(window);
  auto* history = new QUndoView(&session.undoStack());
  history->setObjectName(QStringLiteral("historyView"));
  history->setEmptyLabel(QStringLiteral("initial"));
  docks.layersDock =
      addDock(window, docks.layers, QStringLiteral("Layers"), "layersDock", Qt::LeftDockWidgetArea);
  docks.pairsDock = addDock(window, docks.pairs, QStringLiteral("Point pairs"), "pairsDock",
                            Qt::LeftDockWidgetArea);
  docks.nudgeDock = addDock(window, new NudgePanel(window), QStringLiteral("Nudge"), "nudgeDock",
                            Qt::LeftDockWidgetArea);
  window.tabifyDockWidget(docks.layersDock, docks.pairsDock);
  window.tabifyDockWidget(docks.pairsDock, docks.nudgeDock);
  docks.layersDock->raise();
  docks.hypothesesDock = addDock(window, docks.hypotheses, QStringLiteral("Hypotheses"),
                                 "hypothesesDock", Qt::RightDockWidgetArea);
  docks.metricsDock = addDock(window, docks.metrics, QStringLiteral("Metrics"), "metricsDock",
                              Qt::RightDockWidgetArea);
  docks.historyDock =
      addDock(window, history, QStringLiteral("History"), "historyDock", Qt::RightDockWidgetArea);
  docks.dataDock =
      addDock(window, docks.data, QStringLiteral("Data"), "dataDock", Qt::RightDockWidgetArea);
  window.tabifyDockWidget(docks.metricsDock, docks.historyDock);
  window.tabifyDockWidget(docks.historyDock, docks.dataDock);
  docks.metricsDock->raise();
  window.resizeDocks({docks.layersDock, docks.hypothesesDock}, {250, 430}, Qt::Horizontal);
  docks.batch = new BatchPanel(window);
  docks.batchDock =
      addDock(window, docks.batch, QStringLiteral("Batch"), "batchDock", Qt::BottomDockWidgetArea);
  docks.batchDock->hide();
  return docks;
}

}  // namespace pare::ui::detail
