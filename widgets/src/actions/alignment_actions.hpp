#pragma once
// Private: the Alignment menu (accept / runner-up / set / load / reset) and Edit > Undo / Redo.

#include <QObject>

class QAction;
class QMenu;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

class HypothesisPanel;

/// Alignment > Accept selected hypothesis: enabled while a hypothesis is previewed.
class AcceptHypothesisAction final : public QObject {
  Q_OBJECT

public:
  AcceptHypothesisAction(QAction& action, MainWindow& window, HypothesisPanel& panel);
};

/// Alignment > Show runner-up pose: enabled when the result has a second candidate pose.
class ShowRunnerUpAction final : public QObject {
  Q_OBJECT

public:
  ShowRunnerUpAction(QAction& action, MainWindow& window, HypothesisPanel& panel);
};

/// Alignment > Set transform... (dialog), Load transform file..., Reset to identity: each
/// pushes a manual alignment.
class ManualAlignmentAction final : public QObject {
  Q_OBJECT

public:
  enum class Kind { Edit, LoadFile, Reset };
  ManualAlignmentAction(QAction& action, MainWindow& window, Kind kind);

private:
  void onTriggered();

  MainWindow& window_;
  Kind kind_;
};

/// Adds Undo and Redo of the session's undo stack to @p menu (the stack owns their state).
void addHistoryActions(QMenu& menu, MainWindow& window);

}  // namespace pare::ui::detail
