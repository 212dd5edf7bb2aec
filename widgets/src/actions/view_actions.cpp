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
