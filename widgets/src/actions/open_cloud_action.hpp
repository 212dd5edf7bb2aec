#pragma once
// Private: File > Open source... / Open target...

#include <QObject>
#include <QString>

class QAction;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

/// Asks for a cloud file and opens it as the source or the target of the window.
class OpenCloudAction final : public QObject {
  Q_OBJECT

public:
  enum class Role { Source, Target };
  /// Attaches to @p action (which owns this object).
  OpenCloudAction(QAction& action, MainWindow& window, Role role);

private:
  void onTriggered();

  MainWindow& window_;
  Role role_;
};

}  // namespace pare::ui::detail
