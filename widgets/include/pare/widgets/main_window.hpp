#pragma once
/// @file main_window.hpp
/// @brief The workbench main window: the 3D view, the Layers / Hypotheses / Metrics / History
///        docks, menus, status bar and one registration job at a time.

#include <pare/io/pairs_file.hpp>
#include <pare/point_cloud.hpp>
#include <pare/registration/result.hpp>
#include <pare/widgets/recent_files.hpp>

#include <QMainWindow>
#include <QString>

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <vector>

namespace pare::ui {

class BatchSession;
class CloudView;
class Session;

/// @brief Wires a Session, the cloud view (through a SceneBinder), the docks, the menus and a
///        RegistrationController. Actions live in widgets/src/actions/, panels in
///        widgets/src/panels/.
class MainWindow final : public QMainWindow {
  Q_OBJECT

public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// @brief Reads a cloud and shows it as the source (the alignment resets to identity and the
  ///        history is cleared).
  /// @throws pare::IoError naming the file and the problem; nothing changes then.
  void loadSource(const QString& path);
  /// @brief Same for the target.
  void loadTarget(const QString& path);
  /// @brief Reads T_target_source ground truth (text, JSON or NPY) for the metrics.
  /// @throws pare::IoError naming the file and the problem; nothing changes then.
  void loadGroundTruth(const QString& path);
  /// @brief Reads a T_target_source file (text, JSON or NPY) and makes it the alignment (one
  ///        history entry, "load NAME").
  /// @throws pare::IoError naming the file and the problem; nothing changes then.
  void loadAlignment(const QString& path);
  /// @brief Restores a workspace file (clouds, ground truth, settings, history).
  /// @throws pare::IoError naming the file and the problem; nothing changes then.
  void loadWorkspace(const QString& path);

  /// @brief Like the load functions, but report an error in a message box; false on error.
  ///        During a run they ask before stopping it (without dialogs: refuse, with the reason
  ///        in the status bar).
  bool openSource(const QString& path);
  bool openTarget(const QString& path);
  bool openGroundTruth(const QString& path);
  bool openWorkspace(const QString& path);
  /// @brief The pairs of a pairs file (`SRC TGT [LABEL ...] T00 ... T33`) or of a 3DMatch
  ///        benchmark folder (gt.log, fragments beside it).
  /// @throws pare::IoError naming the file and the problem.
  [[nodiscard]] static std::vector<io::PairEntry> readPairList(const QString& path);
  /// @brief Loads source, target and (when the entry has one) ground truth of one pair; on any
  ///        error nothing changes and the error is reported. False on error.
  bool openPair(const io::PairEntry& pair);

  /// @brief Opens a set of pairs (pairs file, 3DMatch folder or its gt.log) in the Batch dock,
  ///        with the results stored beside it for the current engine setup. False (reported)
  ///        when it cannot be read.
  bool openBatch(const QString& path);
  /// @brief Runs the engine of the settings over the set's pairs without a result, in the
  ///        background. False, with the reason in the status bar, without a set or while busy.
  bool runBatch();
  /// @brief Loads pair @p index of the set (clouds, ground truth) with the stored result of engine
  ///        @p engine (0 the first; 1 the second of a side-by-side set), without running: the
  ///        engine result is one history step. False when it cannot be loaded.
  bool openBatchPair(int index, int engine = 0);
  /// @brief Writes the set's report into folder @p dir (writeBatchReport(): CSV, HTML, the plots
  ///        as PNG) with the results shown. False, with the reason reported, when it cannot.
  bool writeBatchReport(const QString& dir);
  [[nodiscard]] BatchSession& batch() noexcept { return *batch_; }

  /// @brief Opens @p path in @p role (one of the open* functions).
  bool openFile(const QString& path, FileRole role);
  /// @brief What dropping @p paths on the window does: one workspace (.json) is restored; two
  ///        files become source and target, three source, target and ground truth; one cloud
  ///        fills the empty slot (source first). False, with the reason in the status bar, when
  ///        that is ambiguous (one cloud, both loaded: the drop asks) or a file fails.
  bool openDroppedFiles(const QStringList& paths);
  /// @brief Saves the workspace; reports an error and returns false when it cannot.
  bool saveWorkspace(const QString& path);

  /// @brief Starts @p engineName ("fpfh", "icp"; empty: the engine of the settings) on the
  ///        loaded pair in the background. Returns false, with the reason in the status bar,
  ///        without both clouds or while busy.
  bool runRegistration(const QString& engineName);
  /// @brief Asks the running job to stop; registrationEnded() follows with status Cancelled.
  void cancelRegistration();
  [[nodiscard]] bool isRegistrationRunning() const noexcept;

  /// @brief The alignment history changed since the pair was loaded or the workspace saved or
  ///        opened; quitting then asks (with dialogs enabled).
  [[nodiscard]] bool hasUnsavedChanges() const;
  /// @brief With false, errors go to the status bar only (batch / screenshot mode, tests).
  void setErrorDialogsEnabled(bool enabled);
  /// @brief Shows @p text in the status bar and, when dialogs are enabled, in a message box.
  void reportError(const QString& title, const QString& text);

  [[nodiscard]] CloudView& cloudView() noexcept { return *view_; }
  [[nodiscard]] Session& session() noexcept { return *session_; }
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
  void resizeEvent(QResizeEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

private:
  struct State;

  template <typename Load>
  bool reportingErrors(const QString& path, Load&& load);
  void onStarted(const QString& engineName);
  void onFinished(const pare::RegistrationResult& result);
  void onFailed(const QString& message);
  void refreshCounts();
  void abandonJob();
  /// True when nothing runs, or the user agreed to stop the run to open @p opening.
  bool mayStopTheRun(const QString& opening);
  void recordBatchCorrection();
  /// Abandons any job, forgets the last result and installs the given clouds (null = keep that
  /// slot), recording them as recent files. Callers read the files first.
  void replaceClouds(std::shared_ptr<const PointCloud> source, const QString& sourcePath,
                     std::shared_ptr<const PointCloud> target, const QString& targetPath);

  std::unique_ptr<State> state_;
  Session* session_;
  BatchSession* batch_;
  CloudView* view_;
};

}  // namespace pare::ui
