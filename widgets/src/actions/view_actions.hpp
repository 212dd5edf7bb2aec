#pragma once
// Private: View > Overlay / Side by side, and Registration > Engine settings...

#include <pare/widgets/view_config.hpp>

#include <QObject>

class QAction;

namespace pare::ui {
class MainWindow;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

/// A checkable action that sets ViewConfig::mode and follows it.
class ViewModeAction final : public QObject {
  Q_OBJECT

public:
  ViewModeAction(QAction& action, Session& session, ViewMode mode);
};

/// Opens the EngineSettingsDialog on the session's EngineSettings.
class EngineSettingsAction final : public QObject {
  Q_OBJECT

public:
  EngineSettingsAction(QAction& action, MainWindow& window);
};

}  // namespace pare::ui::detail
