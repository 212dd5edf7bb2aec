#include "workbench_menus.hpp"

#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>

#include "open_cloud_action.hpp"
#include "run_registration_action.hpp"

#include <QAction>
#include <QKeySequence>
#include <QMenu>
#include <QMenuBar>

namespace pare::ui::detail {

namespace {

QAction* addAction(QMenu& menu, const QString& text, const QString& objectName,
                   const QKeySequence& shortcut = {}) {
  QAction* action = menu.addAction(text);
  action->setObjectName(objectName);
  action->setShortcut(shortcut);
  return action;
}

void buildFileMenu(MainWindow& window) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&File"));
  new OpenCloudAction(*addAction(menu, QStringLiteral("Open &source..."),
                                 QStringLiteral("actionOpenSource"), QKeySequence::Open),
                      window, OpenCloudAction::Role::Source);
  new OpenCloudAction(*addAction(menu, QStringLiteral("Open &target..."),
                                 QStringLiteral("actionOpenTarget"),
                                 QKeySequence(QStringLiteral("Ctrl+Shift+O"))),
                      window, OpenCloudAction::Role::Target);
  menu.addSeparator();
  QAction* quit = addAction(menu, QStringLiteral("&Quit"), QStringLiteral("actionQuit"),
                            QKeySequence::Quit);
  QObject::connect(quit, &QAction::triggered, &window, &MainWindow::close);
}

void buildRegistrationMenu(MainWindow& window) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&Registration"));
  new RunRegistrationAction(*addAction(menu, QStringLiteral("Run &FPFH + RANSAC"),
                                       QStringLiteral("actionRunFpfh"),
                                       QKeySequence(QStringLiteral("Ctrl+R"))),
                            window, QStringLiteral("fpfh"));
  new RunRegistrationAction(*addAction(menu, QStringLiteral("Refine with &ICP"),
                                       QStringLiteral("actionRunIcp"),
                                       QKeySequence(QStringLiteral("Ctrl+I"))),
                            window, QStringLiteral("icp"));
  menu.addSeparator();
  new CancelRegistrationAction(*addAction(menu, QStringLiteral("&Cancel"),
                                          QStringLiteral("actionCancel"),
                                          QKeySequence(Qt::Key_Escape)),
                               window);
}

void buildViewMenu(MainWindow& window) {
  QMenu& menu = *window.menuBar()->addMenu(QStringLiteral("&View"));
  QAction* reset = addAction(menu, QStringLiteral("&Reset view"),
                             QStringLiteral("actionResetView"));
  CloudView* view = &window.cloudView();
  QObject::connect(reset, &QAction::triggered, view, &CloudView::resetView);
}

}  // namespace

void buildWorkbenchMenus(MainWindow& window) {
  buildFileMenu(window);
  buildRegistrationMenu(window);
  buildViewMenu(window);
}

}  // namespace pare::ui::detail
