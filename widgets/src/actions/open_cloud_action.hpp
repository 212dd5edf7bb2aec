#pragma once
// Private: File > Open source... / Open target... / Open ground truth... / Open workspace...

#include <QObject>
#include <QString>

class QAction;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

/// Asks for a file and opens it as the source, target, ground truth or workspace.
class OpenCloudAction final : public QObject {
  Q_OBJECT

public:
  enum class Role { Source, Target, GroundTruth, Workspace };
  /// Attaches to @p action (which owns this object).
  OpenCloudAction(QAction& action, MainWindow& window, Role role);

private:
  void onTriggered();

  MainWindow& window_;
  Role role_;
};

/// File > Open pair from list...: a pairs file or a 3DMatch gt.log, then one of its pairs (with
/// its ground truth).
class OpenPairAction final : public QObject {
  Q_OBJECT

public:
  OpenPairAction(QAction& action, MainWindow& window);

private:
  MainWindow& window_;
};

/// File > Save workspace...: asks for a .json file and saves the session there.
class SaveWorkspaceAction final : public QObject {
  Q_OBJECT

public:
  SaveWorkspaceAction(QAction& action, MainWindow& window);

private:
  MainWindow& window_;
};

}  // namespace pare::ui::detail
