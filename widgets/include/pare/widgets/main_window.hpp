#pragma once
/// @file main_window.hpp
/// @brief The workbench main window: a cloud view, menus, status bar and one registration job.

#include <pare/point_cloud.hpp>
#include <pare/registration/result.hpp>

#include <QMainWindow>
#include <QString>

#include <Eigen/Geometry>

#include <memory>
#include <optional>

namespace pare::ui {

class CloudView;

/// @brief Wires the cloud view, the menus (File, Registration, View), the status bar and a
///        RegistrationController. Actions live in widgets/src/actions/.
class MainWindow final : public QMainWindow {
  Q_OBJECT

public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// @brief Reads a cloud and shows it as the source (the alignment resets to identity).
  /// @throws pare::IoError naming the file and the problem; nothing changes then.
  void loadSource(const QString& path);
  /// @brief Same for the target.
  void loadTarget(const QString& path);
  /// @brief Reads T_target_source ground truth (text, JSON or NPY) for RE/TE in the status bar.
  /// @throws pare::IoError naming the file and the problem; nothing changes then.
  void loadGroundTruth(const QString& path);

  /// @brief Like the load functions, but report an error in a message box; false on error.
  bool openSource(const QString& path);
  bool openTarget(const QString& path);
  bool openGroundTruth(const QString& path);

  /// @brief Starts @p engineName ("fpfh", "icp") on the loaded pair in the background. Returns
  ///        false, with the reason in the status bar, without both clouds or while busy.
  bool runRegistration(const QString& engineName);
  /// @brief Asks the running job to stop; registrationEnded() follows with status Cancelled.
  void cancelRegistration();
  [[nodiscard]] bool isRegistrationRunning() const noexcept;

  /// @brief With false, errors go to the status bar only (batch / screenshot mode, tests).
  void setErrorDialogsEnabled(bool enabled);

  [[nodiscard]] CloudView& cloudView() noexcept { return *view_; }
  /// @brief The last result delivered (empty before the first run and after loading a cloud).
  [[nodiscard]] const std::optional<RegistrationResult>& lastResult() const noexcept;
  /// @brief The text the status bar shows for the last run (or why a run could not start).
  [[nodiscard]] QString resultStatusText() const;

Q_SIGNALS:
  /// @brief A job started (true) or ended (false); actions enable and disable themselves.
  void busyChanged(bool busy);
  /// @brief A job ended: @p succeeded is false when the engine threw (then @p message says why)
  ///        and true otherwise, whatever the status (see lastResult()).
  void registrationEnded(bool succeeded, QString message);

protected:
  void closeEvent(QCloseEvent* event) override;

private:
  struct State;

  void onStarted(const QString& engineName);
  void onFinished(const pare::RegistrationResult& result);
  void onFailed(const QString& message);
  bool reportLoadError(const QString& path, const std::exception& error);
  void refreshCounts();
  void abandonJob();

  std::unique_ptr<State> state_;
  CloudView* view_;
};

}  // namespace pare::ui
