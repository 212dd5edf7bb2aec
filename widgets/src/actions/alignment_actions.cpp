#include "alignment_actions.hpp"

#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QMenu>
#include <QUndoStack>

#include <exception>

#include "../dialogs/transform_dialog.hpp"
#include "../file_loading.hpp"
#include "../panels/hypothesis_panel.hpp"

namespace pare::ui::detail {

AcceptHypothesisAction::AcceptHypothesisAction(QAction& action, MainWindow& window,
                                               HypothesisPanel& panel)
    : QObject(&action) {
  Session& session = window.session();
  action.setEnabled(false);
  connect(&action, &QAction::triggered, &panel, &HypothesisPanel::acceptSelected);
  connect(&session, &Session::previewChanged, &action,
          [&action, &session] { action.setEnabled(session.previewHypothesis() >= 0); });
}

ShowRunnerUpAction::ShowRunnerUpAction(QAction& action, MainWindow& window, HypothesisPanel& panel)
    : QObject(&action) {
  Session& session = window.session();
  action.setEnabled(false);
  connect(&action, &QAction::triggered, &panel, &HypothesisPanel::showRunnerUp);
  connect(&session, &Session::resultChanged, &action,
          [&action, &session] { action.setEnabled(session.runnerUpHypothesis() >= 0); });
}

ManualAlignmentAction::ManualAlignmentAction(QAction& action, MainWindow& window, Kind kind)
    : QObject(&action), window_(window), kind_(kind) {
  connect(&action, &QAction::triggered, this, &ManualAlignmentAction::onTriggered);
}

void ManualAlignmentAction::onTriggered() {
  Session& session = window_.session();
  if (kind_ == Kind::Reset) {
    session.setManualAlignment(Eigen::Isometry3d::Identity(), QStringLiteral("reset to identity"));
    return;
  }
  if (kind_ == Kind::Edit) {
    TransformDialog dialog(&window_);
    dialog.setConfig(session.alignment());
    if (dialog.exec() == QDialog::Accepted) {
      session.setManualAlignment(dialog.config(), QStringLiteral("manual transform"));
    }
    return;
  }
  const QString path = QFileDialog::getOpenFileName(
      &window_, QStringLiteral("Load alignment T_target_source"), QString(),
      QStringLiteral("Transforms (*.txt *.json *.npy);;All files (*)"));
  if (path.isEmpty()) {
    return;
  }
  try {
    window_.loadAlignment(path);
  } catch (const std::exception& error) {
    window_.reportError(QStringLiteral("Cannot load transform"), QString::fromUtf8(error.what()));
  }
}

void addHistoryActions(QMenu& menu, MainWindow& window) {
  QUndoStack& stack = window.session().undoStack();
  QAction* undo = stack.createUndoAction(&menu, QStringLiteral("&Undo"));
  undo->setObjectName(QStringLiteral("actionUndo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = stack.createRedoAction(&menu, QStringLiteral("&Redo"));
  redo->setObjectName(QStringLiteral("actionRedo"));
  redo->setShortcut(QKeySequence::Redo);
  menu.addAction(undo);
  menu.addAction(redo);
}

}  // namespace pare::ui::detail
