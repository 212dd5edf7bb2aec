#include "view_actions.hpp"

#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QAction>

#include "../dialogs/engine_settings_dialog.hpp"

namespace pare::ui::detail {

ViewModeAction::ViewModeAction(QAction& action, Session& session, ViewMode mode)
    : QObject(&action) {
  action.setCheckable(true);
  action.setChecked(session.viewConfig().mode == mode);
  connect(&action, &QAction::triggered, &session, [&session, mode] {
    ViewConfig config = session.viewConfig();
    config.mode = mode;
    session.setViewConfig(config);
  });
  connect(&session, &Session::viewConfigChanged, &action,
          [&action, &session, mode] { action.setChecked(session.viewConfig().mode == mode); });
}

ColorModeAction::ColorModeAction(QAction& action, Session& session, ColorMode mode)
    : QObject(&action) {
  action.setCheckable(true);
  action.setChecked(session.viewConfig().colorMode == mode);
  connect(&action, &QAction::triggered, &session, [&session, mode] {
    ViewConfig config = session.viewConfig();
    config.colorMode = mode;
    config.colorModeByUser = true;
    session.setViewConfig(config);
  });
  connect(&session, &Session::viewConfigChanged, &action,
          [&action, &session, mode] { action.setChecked(session.viewConfig().colorMode == mode); });
}

OverlapOnlyAction::OverlapOnlyAction(QAction& action, Session& session) : QObject(&action) {
  action.setCheckable(true);
  action.setChecked(session.viewConfig().overlapOnly);
  connect(&action, &QAction::triggered, &session, [&session](bool on) {
    ViewConfig config = session.viewConfig();
    config.overlapOnly = on;
    if (on && config.colorMode != ColorMode::Distance) {
      config.colorMode = ColorMode::Distance;
      config.colorModeByUser = true;
    }
    session.setViewConfig(config);
  });
  connect(&session, &Session::viewConfigChanged, &action,
          [&action, &session] { action.setChecked(session.viewConfig().overlapOnly); });
}

EngineSettingsAction::EngineSettingsAction(QAction& action, MainWindow& window) : QObject(&action) {
  connect(&action, &QAction::triggered, &window, [&window] {
    EngineSettingsDialog dialog(&window);
    dialog.setConfig(window.session().engineSettings());
    if (dialog.exec() == QDialog::Accepted) {
      window.session().setEngineSettings(dialog.config());
    }
  });
}

}  // namespace pare::ui::detail
