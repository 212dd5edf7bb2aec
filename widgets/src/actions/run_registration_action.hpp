#pragma once
// Private: Registration > Run FPFH + RANSAC / Refine with ICP / Cancel.

#include <QObject>
#include <QString>

class QAction;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

/// Starts one classical engine on the window's pair; disabled while a job runs.
class RunRegistrationAction final : public QObject {
  Q_OBJECT

public:
  /// Attaches to @p action (which owns this object); @p engineName: a name of the engine catalogue.
  RunRegistrationAction(QAction& action, MainWindow& window, QString engineName);

private:
  MainWindow& window_;
  QString engineName_;
};

/// Cancels the running job; enabled only while one runs.
class CancelRegistrationAction final : public QObject {
  Q_OBJECT

public:
  CancelRegistrationAction(QAction& action, MainWindow& window);
};

}  // namespace pare::ui::detail
