#include "run_registration_action.hpp"

#include <pare/widgets/main_window.hpp>

#include <QAction>

#include <utility>

namespace pare::ui::detail {

RunRegistrationAction::RunRegistrationAction(QAction& action, MainWindow& window,
                                             QString engineName)
    : QObject(&action), window_(window), engineName_(std::move(engineName)) {
  connect(&action, &QAction::triggered, this, [this] { window_.runRegistration(engineName_); });
  connect(&window, &MainWindow::busyChanged, &action,
          [&action](bool busy) { action.setEnabled(!busy); });
}

CancelRegistrationAction::CancelRegistrationAction(QAction& action, MainWindow& window)
    : QObject(&action) {
  action.setEnabled(window.isRegistrationRunning());
  connect(&action, &QAction::triggered, &window, &MainWindow::cancelRegistration);
  connect(&window, &MainWindow::busyChanged, &action, &QAction::setEnabled);
}

}  // namespace pare::ui::detail
