#pragma once
// --screenshot FILE: optionally run an engine, then save the window as PNG and exit.

#include <QObject>
#include <QString>

namespace pare::ui {
class MainWindow;
}

namespace pare::app {

/// Signal-driven: start() returns at once; the job ends the event loop with exit code 0 after
/// saving the PNG, or 2 after writing one line to stderr.
class ScreenshotJob final : public QObject {
  Q_OBJECT

public:
  /// @p engine: the engine to run first ("fpfh", "icp"), or empty to capture right away.
  ScreenshotJob(ui::MainWindow& window, QString file, QString engine);

  /// Call from the running event loop, after the window was shown.
  void start();

private:
  void onRegistrationEnded(bool succeeded, const QString& message);
  void captureWhenDrawn();
  void capture();
  void fail(const QString& message);

  ui::MainWindow& window_;
  QString file_;
  QString engine_;
  bool done_ = false;
};

}  // namespace pare::app
