#pragma once
// Private: View > Overlay / Side by side / colour modes / Overlap only, and Registration > Engine
// settings...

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

/// A checkable action that sets ViewConfig::colorMode (as the user's choice) and follows it.
class ColorModeAction final : public QObject {
  Q_OBJECT

public:
  ColorModeAction(QAction& action, Session& session, ColorMode mode);
};

/// A checkable action that sets ViewConfig::overlapOnly (switching to distance colours, where
/// it applies) and follows it.
class OverlapOnlyAction final : public QObject {
  Q_OBJECT

public:
  OverlapOnlyAction(QAction& action, Session& session);
};

/// Opens the EngineSettingsDialog on the session's EngineSettings.
class EngineSettingsAction final : public QObject {
  Q_OBJECT

public:
  EngineSettingsAction(QAction& action, MainWindow& window);
};

}  // namespace pare::ui::detail
