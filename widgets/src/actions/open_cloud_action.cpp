#include "open_cloud_action.hpp"

#include <pare/widgets/main_window.hpp>

#include "../file_loading.hpp"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>

namespace pare::ui::detail {

namespace {

/// The folder of the last opened file, shared by all actions for this session.
QString& lastFolder() {
  static QString folder;
  return folder;
}

const QString kWorkspaceFilter = QStringLiteral("Workspaces (*.json);;All files (*)");

QString titleOf(OpenCloudAction::Role role) {
  switch (role) {
    case OpenCloudAction::Role::Source:
      return QStringLiteral("Open source cloud");
    case OpenCloudAction::Role::Target:
      return QStringLiteral("Open target cloud");
    case OpenCloudAction::Role::GroundTruth:
      return QStringLiteral("Open ground truth T_target_source");
    case OpenCloudAction::Role::Workspace:
      break;
  }
  return QStringLiteral("Open workspace");
}

QString filterOf(OpenCloudAction::Role role) {
  switch (role) {
    case OpenCloudAction::Role::GroundTruth:
      return QStringLiteral("Transforms (*.txt *.json *.npy);;All files (*)");
    case OpenCloudAction::Role::Workspace:
      return kWorkspaceFilter;
    default:
      return cloudFileFilter();
  }
}

}  // namespace

OpenCloudAction::OpenCloudAction(QAction& action, MainWindow& window, Role role)
    : QObject(&action), window_(window), role_(role) {
  connect(&action, &QAction::triggered, this, &OpenCloudAction::onTriggered);
  connect(&window, &MainWindow::busyChanged, &action, [&action](bool busy) {
    action.setEnabled(!busy);
  });
}

void OpenCloudAction::onTriggered() {
  const QString path =
      QFileDialog::getOpenFileName(&window_, titleOf(role_), lastFolder(), filterOf(role_));
  if (path.isEmpty()) {
    return;
  }
  lastFolder() = QFileInfo(path).absolutePath();
  switch (role_) {
    case Role::Source:
      window_.openSource(path);
      break;
    case Role::Target:
      window_.openTarget(path);
      break;
    case Role::GroundTruth:
      window_.openGroundTruth(path);
      break;
    case Role::Workspace:
      window_.openWorkspace(path);
      break;
  }
}

SaveWorkspaceAction::SaveWorkspaceAction(QAction& action, MainWindow& window)
    : QObject(&action), window_(window) {
  connect(&action, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        &window_, QStringLiteral("Save workspace"), lastFolder(), kWorkspaceFilter);
    if (!path.isEmpty()) {
      lastFolder() = QFileInfo(path).absolutePath();
      window_.saveWorkspace(path);
    }
  });
}

}  // namespace pare::ui::detail
