#include "open_cloud_action.hpp"

#include <pare/io/pairs_file.hpp>
#include <pare/widgets/main_window.hpp>

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QStringList>

#include <exception>
#include <string>
#include <vector>

#include "../file_loading.hpp"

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
  connect(&window, &MainWindow::busyChanged, &action,
          [&action](bool busy) { action.setEnabled(!busy); });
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

OpenPairAction::OpenPairAction(QAction& action, MainWindow& window)
    : QObject(&action), window_(window) {
  connect(&action, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getOpenFileName(
        &window_, QStringLiteral("Open a pair from a pairs file or a 3DMatch gt.log"), lastFolder(),
        QStringLiteral("Pair lists (*.txt gt.log);;All files (*)"));
    if (path.isEmpty()) {
      return;
    }
    lastFolder() = QFileInfo(path).absolutePath();
    std::vector<io::PairEntry> pairs;
    try {
      pairs = MainWindow::readPairList(path);
    } catch (const std::exception& error) {
      window_.reportError(QStringLiteral("Cannot read the pair list"),
                          QString::fromUtf8(error.what()));
      return;
    }
    // Distinct names: the chosen text is mapped back to its pair by its place in the list.
    const std::vector<std::string> names = io::pairNames(pairs);
    QStringList items;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const io::PairEntry& p = pairs[i];
      QString item = QString::fromStdString(names[i]);
      if (!p.scene.empty()) item += QStringLiteral("  [%1]").arg(QString::fromStdString(p.scene));
      for (const std::string& label : p.labels)
        item += QStringLiteral("  %1").arg(QString::fromStdString(label));
      if (p.overlap >= 0.0) item += QStringLiteral("  overlap %1").arg(p.overlap, 0, 'f', 2);
      if (!p.hasGroundTruth) item += QStringLiteral("  (no ground truth)");
      items << item;
    }
    bool ok = false;
    const QString chosen = QInputDialog::getItem(
        &window_, QStringLiteral("Open pair"),
        QStringLiteral("%1 pairs in %2").arg(pairs.size()).arg(QFileInfo(path).fileName()), items,
        0, false, &ok);
    if (ok) {
      window_.openPair(pairs[static_cast<std::size_t>(items.indexOf(chosen))]);
    }
  });
  connect(&window, &MainWindow::busyChanged, &action,
          [&action](bool busy) { action.setEnabled(!busy); });
}

SaveWorkspaceAction::SaveWorkspaceAction(QAction& action, MainWindow& window)
    : QObject(&action), window_(window) {
  connect(&action, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getSaveFileName(&window_, QStringLiteral("Save workspace"),
                                                      lastFolder(), kWorkspaceFilter);
    if (!path.isEmpty()) {
      lastFolder() = QFileInfo(path).absolutePath();
      window_.saveWorkspace(path);
    }
  });
}

}  // namespace pare::ui::detail
