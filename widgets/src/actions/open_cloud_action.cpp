#include "open_cloud_action.hpp"

#include <pare/widgets/main_window.hpp>

#include "../file_loading.hpp"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>

namespace pare::ui::detail {

namespace {

/// The folder of the last opened cloud, shared by both actions for this session.
QString& lastFolder() {
  static QString folder;
  return folder;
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
  const bool source = role_ == Role::Source;
  const QString title = source ? QStringLiteral("Open source cloud")
                               : QStringLiteral("Open target cloud");
  const QString path =
      QFileDialog::getOpenFileName(&window_, title, lastFolder(), cloudFileFilter());
  if (path.isEmpty()) {
    return;
  }
  lastFolder() = QFileInfo(path).absolutePath();
  if (source) {
    window_.openSource(path);
  } else {
    window_.openTarget(path);
  }
}

}  // namespace pare::ui::detail
