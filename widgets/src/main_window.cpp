#include <pare/error.hpp>
#include <pare/eval/pair_list.hpp>
#include <pare/widgets/batch_report.hpp>
#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/registration_controller.hpp>
#include <pare/widgets/scene_binder.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/workspace.hpp>

#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QStatusBar>
#include <QToolTip>
#include <QUndoStack>
#include <QUrl>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <utility>

#include "actions/workbench_menus.hpp"
#include "batch/batch_panel.hpp"
#include "file_loading.hpp"
#include "panels/data_panel.hpp"
#include "panels/point_pairs_panel.hpp"
#include "panels/workbench_docks.hpp"
#include "status_panel.hpp"
#include "status_text.hpp"

namespace pare::ui {

struct MainWindow::State {
  std::optional<RegistrationResult> lastResult;
  RegistrationController* controller = nullptr;
  detail::StatusPanel* status = nullptr;
  detail::DataPanel* data = nullptr;
  QElapsedTimer clock;
  bool errorDialogs = true;
  QDockWidget* leftDock = nullptr;
  QDockWidget* batchDock = nullptr;
  int batchPair = -1;  ///< the pair of the set on display (openBatchPair), else -1
  Eigen::Isometry3d batchPose = Eigen::Isometry3d::Identity();  ///< its stored pose
  detail::BatchPanel* batchPanel = nullptr;
  QDockWidget* rightDock = nullptr;
};

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      state_(std::make_unique<State>()),
      session_(new Session(this)),
      batch_(new BatchSession(this)),
      view_(new CloudView(this)) {
  setWindowTitle(QStringLiteral("PARE Workbench"));
  setCentralWidget(view_);
  auto* binder = new SceneBinder(*session_, *view_);
  state_->controller = new RegistrationController(this);
  state_->status = new detail::StatusPanel(*statusBar());
  const detail::WorkbenchDocks docks = detail::buildWorkbenchDocks(*this, *session_);
  detail::buildWorkbenchMenus(*this, docks);
  state_->data = docks.data;
  state_->leftDock = docks.layersDock;
  state_->batchDock = docks.batchDock;
  state_->batchPanel = docks.batch;
  // The Batch dock shows the stored results of the engine setup in use.
  connect(session_, &Session::engineSettingsChanged, this, [this] {
    const EngineSettings& s = session_->engineSettings();
    batch_->setEngine(pare::ui::engineName(s.engine, s), s);
  });
  state_->rightDock = docks.hypothesesDock;
  // A click on a match line says what it is (and stays in the status bar), unless clicks pick.
  detail::PointPairsPanel* pairs = docks.pairs;
  connect(binder, &SceneBinder::matchLineClicked, this,
          [this, pairs](std::size_t, const QString& text, const QPoint& position) {
            if (pairs != nullptr && pairs->isPicking()) return;
            state_->status->setResult(text);
            QToolTip::showText(view_->mapToGlobal(position), text, view_);
          });
  // Data warnings (units, voxel fit, memory) go to the status bar and bring the Data tab up.
  QDockWidget* dataDock = docks.dataDock;
  connect(docks.data, &detail::DataPanel::checked, this, [this, dataDock](const QStringList& w) {
    if (!w.isEmpty()) {
      state_->status->setResult(
          QStringLiteral("\u26a0 %1%2")
              .arg(w.first(), w.size() > 1 ? QStringLiteral(" (+%1 more in Data)").arg(w.size() - 1)
                                           : QString()));
      dataDock->raise();
    }
  });

  auto* controller = state_->controller;
  connect(controller, &RegistrationController::started, this, &MainWindow::onStarted);
  connect(controller, &RegistrationController::progressed, state_->status,
          &detail::StatusPanel::setProgress);
  connect(controller, &RegistrationController::partialResult, this,
          [this](const pare::RegistrationResult& partial) {
            // Stage by stage: what the engine has so far, over the current alignment.
            session_->showPartialResult(std::make_shared<const RegistrationResult>(partial));
          });
  connect(controller, &RegistrationController::finished, this, &MainWindow::onFinished);
  connect(controller, &RegistrationController::failed, this, &MainWindow::onFailed);
  connect(state_->status, &detail::StatusPanel::cancelClicked, this,
          &MainWindow::cancelRegistration);
  // The status bar's result line describes what is shown: after an undo, a jump in History or an
  // accepted hypothesis it names that state rather than keep an older run's line (a finished run
  // writes its own line right after).
  connect(session_, &Session::alignmentChanged, this, [this] {
    state_->status->setResult(QStringLiteral("showing: %1").arg(session_->state().label));
    recordBatchCorrection();
  });
  connect(session_, &Session::cloudsChanged, this, &MainWindow::refreshCounts);
  connect(session_, &Session::groundTruthChanged, this, &MainWindow::refreshCounts);
  refreshCounts();
  setAcceptDrops(true);
  resize(1280, 800);
}

MainWindow::~MainWindow() { state_->controller->shutdown(); }

void MainWindow::replaceClouds(std::shared_ptr<const PointCloud> source, const QString& sourcePath,
                               std::shared_ptr<const PointCloud> target,
                               const QString& targetPath) {
  abandonJob();  // a running job would be about the old pair
  state_->lastResult.reset();
  state_->batchPair = -1;
  if (source) {
    session_->setSource(std::move(source), sourcePath);
    RecentFiles::add(FileRole::Source, sourcePath);
  }
  if (target) {
    session_->setTarget(std::move(target), targetPath);
    RecentFiles::add(FileRole::Target, targetPath);
  }
}

void MainWindow::loadSource(const QString& path) {
  replaceClouds(detail::loadCloudFile(path), path, nullptr, {});  // reads before anything changes
}

void MainWindow::loadTarget(const QString& path) {
  replaceClouds(nullptr, {}, detail::loadCloudFile(path), path);
}

void MainWindow::loadGroundTruth(const QString& path) {
  session_->setGroundTruth(detail::loadTransformFile(path), path);
  RecentFiles::add(FileRole::GroundTruth, path);
}

void MainWindow::loadAlignment(const QString& path) {
  session_->setManualAlignment(detail::loadTransformFile(path),
                               QStringLiteral("load %1").arg(QFileInfo(path).fileName()));
}

void MainWindow::loadWorkspace(const QString& path) {
  const Workspace workspace = loadWorkspaceFile(path);
  abandonJob();
  applyWorkspace(*session_, workspace);  // reads every file before changing the session
  session_->undoStack().setClean();
  state_->lastResult.reset();
  state_->status->setResult(
      QStringLiteral("workspace %1 restored").arg(QFileInfo(path).fileName()));
  RecentFiles::add(FileRole::Workspace, path);
}

template <typename Load>
bool MainWindow::reportingErrors(const QString& path, Load&& load) {
  if (!mayStopTheRun(path)) {
    return false;
  }
  try {
    std::forward<Load>(load)();
    return true;
  } catch (const std::exception& error) {
    const bool named = dynamic_cast<const IoError*>(&error) != nullptr;
    reportError(QStringLiteral("Cannot open file"),
                named ? QString::fromUtf8(error.what())
                      : QStringLiteral("%1: %2").arg(path, QString::fromUtf8(error.what())));
    return false;
  }
}

bool MainWindow::openSource(const QString& path) {
  return reportingErrors(path, [&] { loadSource(path); });
}

bool MainWindow::openTarget(const QString& path) {
  return reportingErrors(path, [&] { loadTarget(path); });
}

bool MainWindow::openGroundTruth(const QString& path) {
  return reportingErrors(path, [&] { loadGroundTruth(path); });
}

bool MainWindow::openWorkspace(const QString& path) {
  return reportingErrors(path, [&] { loadWorkspace(path); });
}

std::vector<io::PairEntry> MainWindow::readPairList(const QString& path) {
  return eval::readPairList(std::filesystem::path(path.toStdString())).pairs;
}

bool MainWindow::openPair(const io::PairEntry& pair) {
  const QString source = QString::fromStdString(pair.source.string());
  const QString target = QString::fromStdString(pair.target.string());
  return reportingErrors(source, [&] {
    // Read both clouds first: a failure leaves the session as it was.
    auto src = detail::loadCloudFile(source);
    auto tgt = detail::loadCloudFile(target);
    replaceClouds(std::move(src), source, std::move(tgt), target);
    session_->setGroundTruth(
        pair.hasGroundTruth ? std::optional(pair.T_target_source) : std::nullopt,
        pair.hasGroundTruth
            ? QStringLiteral("%1 (pair %2)").arg(source, QString::fromStdString(pair.name()))
            : QString());
  });
}

bool MainWindow::openBatch(const QString& path) {
  try {
    const EngineSettings& s = session_->engineSettings();
    batch_->open(path, pare::ui::engineName(s.engine, s), s);
  } catch (const std::exception& error) {
    reportError(QStringLiteral("Cannot open the set"), QString::fromUtf8(error.what()));
    return false;
  }
  state_->batchDock->show();
  state_->batchDock->raise();
  state_->status->setResult(
      QStringLiteral("set %1: %2 pairs").arg(QFileInfo(path).fileName()).arg(batch_->size()));
  return true;
}

bool MainWindow::runBatch() {
  if (!batch_->isOpen()) {
    state_->status->setResult(QStringLiteral("Open a set first (File \u2192 Open benchmark)."));
    return false;
  }
  const EngineSettings& s = session_->engineSettings();
  batch_->setEngine(pare::ui::engineName(s.engine, s), s);
  if (!batch_->run()) {
    state_->status->setResult(QStringLiteral("The set is already running."));
    return false;
  }
  return true;
}

bool MainWindow::writeBatchReport(const QString& dir) {
  if (!batch_->isOpen()) {
    state_->status->setResult(QStringLiteral("Open a set first (File \u2192 Open benchmark)."));
    return false;
  }
  try {
    const auto files = pare::ui::writeBatchReport(
        batch_->results(), dir.toStdString(), QFileInfo(batch_->path()).fileName().toStdString());
    state_->status->setResult(QStringLiteral("report written: %1 (%2 files)")
                                  .arg(QString::fromStdString(files[1].string()))
                                  .arg(files.size()));
    return true;
  } catch (const std::exception& error) {
    reportError(QStringLiteral("Report not written"), QString::fromUtf8(error.what()));
    return false;
  }
}

void MainWindow::recordBatchCorrection() {
  // A pose fixed in the pair view is the set's pose for that pair; back at the stored pose, the
  // correction goes.
  if (state_->batchPair < 0) return;
  const auto index = static_cast<std::size_t>(state_->batchPair);
  try {
    if (session_->alignment().isApprox(state_->batchPose, 1e-12)) {
      batch_->clearCorrected(index);
    } else {
      batch_->setCorrected(index, session_->alignment());
    }
  } catch (const std::exception& error) {
    reportError(QStringLiteral("Cannot store the corrected pose"), QString::fromUtf8(error.what()));
  }
}

bool MainWindow::openBatchPair(int index, int engine) {
  if (!batch_->isOpen() || index < 0 || static_cast<std::size_t>(index) >= batch_->size() ||
      engine < 0 || (engine > 0 && static_cast<std::size_t>(engine) >= batch_->engines().size())) {
    return false;
  }
  if (!openPair(batch_->set().pairs[static_cast<std::size_t>(index)])) {
    return false;
  }
  std::optional<RegistrationResult> result;
  try {
    result =
        batch_->storedResult(static_cast<std::size_t>(index), static_cast<std::size_t>(engine));
  } catch (const std::exception& error) {
    reportError(QStringLiteral("Cannot read the stored result"), QString::fromUtf8(error.what()));
  }
  if (result) {
    session_->applyEngineResult(*result);  // shown as it was, without running again
  }
  state_->batchPair = index;
  state_->batchPose = session_->alignment();
  state_->status->setResult(
      QStringLiteral("pair %1 of the set (%2)%3")
          .arg(index + 1)
          .arg(QString::fromStdString(batch_->set().names[static_cast<std::size_t>(index)]),
               result ? QStringLiteral(", its stored %1 result")
                            .arg(QString::fromStdString(result->engine))
                      : QStringLiteral(", not run yet")));
  return true;
}

bool MainWindow::openFile(const QString& path, FileRole role) {
  switch (role) {
    case FileRole::Source:
      return openSource(path);
    case FileRole::Target:
      return openTarget(path);
    case FileRole::GroundTruth:
      return openGroundTruth(path);
    case FileRole::Workspace:
      break;
  }
  return openWorkspace(path);
}

bool MainWindow::openDroppedFiles(const QStringList& paths) {
  if (paths.isEmpty() || paths.size() > 3) {
    state_->status->setResult(
        QStringLiteral("Drop one to three files (source, target, ground truth)."));
    return false;
  }
  if (paths.size() == 1 && paths.first().endsWith(QStringLiteral(".json"), Qt::CaseInsensitive)) {
    return openWorkspace(paths.first());
  }
  if (paths.size() == 1) {
    if (!session_->source()) {
      return openSource(paths.first());
    }
    if (!session_->target()) {
      return openTarget(paths.first());
    }
    state_->status->setResult(
        QStringLiteral("Both clouds are loaded: open %1 as source or target?").arg(paths.first()));
    return false;
  }
  const FileRole roles[] = {FileRole::Source, FileRole::Target, FileRole::GroundTruth};
  for (qsizetype i = 0; i < paths.size(); ++i) {
    if (!openFile(paths[i], roles[i])) {
      return false;
    }
  }
  return true;
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  const QList<QUrl> urls = event->mimeData()->urls();
  const bool local = !urls.isEmpty() && std::all_of(urls.begin(), urls.end(),
                                                    [](const QUrl& u) { return u.isLocalFile(); });
  if (local) {
    event->acceptProposedAction();
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls()) {
    paths << url.toLocalFile();
  }
  event->acceptProposedAction();
  if (paths.size() == 1 && session_->source() && session_->target() &&
      !paths.first().endsWith(QStringLiteral(".json"), Qt::CaseInsensitive)) {
    // Both slots taken: ask where the cloud goes.
    QMenu menu(this);
    for (const auto& [label, role] : {std::pair{"Open as source", FileRole::Source},
                                      std::pair{"Open as target", FileRole::Target},
                                      std::pair{"Open as ground truth", FileRole::GroundTruth}}) {
      menu.addAction(QString::fromLatin1(label))->setData(static_cast<int>(role));
    }
    if (const QAction* chosen = menu.exec(mapToGlobal(event->position().toPoint()))) {
      openFile(paths.first(), static_cast<FileRole>(chosen->data().toInt()));
    }
    return;
  }
  openDroppedFiles(paths);
}

bool MainWindow::saveWorkspace(const QString& path) {
  try {
    saveWorkspaceFile(path, captureWorkspace(*session_));
    session_->undoStack().setClean();
    state_->status->setResult(QStringLiteral("workspace saved to %1").arg(path));
    return true;
  } catch (const std::exception& error) {
    reportError(QStringLiteral("Cannot save workspace"), QString::fromUtf8(error.what()));
    return false;
  }
}

void MainWindow::reportError(const QString& title, const QString& text) {
  state_->status->setResult(text);
  if (state_->errorDialogs) {
    QMessageBox::critical(this, title, text);
  }
}

bool MainWindow::runRegistration(const QString& engineName) {
  if (!session_->hasPair()) {
    state_->status->setResult(QStringLiteral("Load a source and a target cloud first."));
    return false;
  }
  if (isRegistrationRunning()) {
    state_->status->setResult(QStringLiteral("A registration is already running."));
    return false;
  }
  const std::string name =
      pare::ui::engineName(engineName.toStdString(), session_->engineSettings());
  if (name == "parenet" && state_->data->check().parenetWouldExhaustMemory()) {
    reportError(QStringLiteral("PARE-Net"),
                QStringLiteral("PARE-Net not started: predicted peak memory %1 GiB exceeds this "
                               "machine's %2 GiB; crop or subsample the scans")
                    .arg(*state_->data->check().parenetPeakMemoryBytes / 1073741824.0, 0, 'f', 1)
                    .arg(state_->data->check().physicalMemoryBytes / 1073741824.0, 0, 'f', 1));
    return false;
  }
  std::shared_ptr<const Engine> engine;
  try {
    engine = makeEngine(name, session_->engineSettings());
  } catch (const std::exception& error) {
    state_->status->setResult(QString::fromUtf8(error.what()));
    return false;
  }
  RegistrationInput input;
  input.source = session_->source();
  input.target = session_->target();
  input.T_initial = session_->displayedPose();  // refiners start from what is on screen
  state_->clock.start();
  return state_->controller->start(std::move(engine), std::move(input));
}

void MainWindow::cancelRegistration() {
  if (!isRegistrationRunning()) return;
  state_->controller->cancel();
  state_->status->showCancelling();
}

bool MainWindow::isRegistrationRunning() const noexcept { return state_->controller->isRunning(); }

const std::optional<RegistrationResult>& MainWindow::lastResult() const noexcept {
  return state_->lastResult;
}

QString MainWindow::resultStatusText() const { return state_->status->resultText(); }

void MainWindow::onStarted(const QString& engineName) {
  state_->status->setResult(QStringLiteral("running %1...").arg(engineName));
  state_->status->showProgress(engineName);
  Q_EMIT busyChanged(true);
}

void MainWindow::onFinished(const pare::RegistrationResult& result) {
  const double seconds = static_cast<double>(state_->clock.elapsed()) / 1000.0;
  state_->status->hideProgress();
  state_->lastResult = result;
  if (result.status != RegistrationStatus::Cancelled) {
    session_->applyEngineResult(result);  // one undoable step; the view follows the session
  } else {
    session_->clearPartialResult();
  }
  state_->status->setResult(detail::resultText(result, seconds, session_->groundTruth()) +
                            QStringLiteral("  \u00b7  confidence %1")
                                .arg(QString::fromStdString(session_->confidence().summary)));
  Q_EMIT busyChanged(false);
  Q_EMIT registrationEnded(true, QString::fromLatin1(toString(result.status)));
}

void MainWindow::onFailed(const QString& message) {
  session_->clearPartialResult();
  state_->status->hideProgress();
  state_->status->setResult(QStringLiteral("registration failed: %1").arg(message));
  Q_EMIT busyChanged(false);
  Q_EMIT registrationEnded(false, message);
  if (!state_->errorDialogs) {
    return;
  }
  QMessageBox box(QMessageBox::Warning, QStringLiteral("Registration failed"), message,
                  QMessageBox::Close, this);
  box.setObjectName(QStringLiteral("registrationFailedBox"));
  // A cloud outside the learned model's scale: offer the engine that adapts to it.
  QPushButton* fpfh = nullptr;
  if (message.contains(QStringLiteral("use the FPFH engine"))) {
    fpfh = box.addButton(QStringLiteral("Run FPFH + RANSAC"), QMessageBox::AcceptRole);
    fpfh->setObjectName(QStringLiteral("runFpfhInstead"));
    box.setDefaultButton(fpfh);
  }
  box.exec();
  if (fpfh != nullptr && box.clickedButton() == fpfh) {
    runRegistration(QStringLiteral("fpfh"));
  }
}

void MainWindow::refreshCounts() {
  const auto& source = session_->source();
  const auto& target = session_->target();
  state_->status->setCounts(detail::pointCountText(
      source ? source->size() : 0, QFileInfo(session_->sourcePath()).fileName(),
      target ? target->size() : 0, QFileInfo(session_->targetPath()).fileName(),
      session_->groundTruth().has_value()));
}

void MainWindow::abandonJob() {
  if (!isRegistrationRunning()) {
    return;
  }
  state_->controller->shutdown();  // cancel and wait; the result is dropped
  session_->clearPartialResult();
  state_->status->hideProgress();
  state_->status->setResult(QStringLiteral("registration abandoned"));
  Q_EMIT busyChanged(false);
}

void MainWindow::setErrorDialogsEnabled(bool enabled) { state_->errorDialogs = enabled; }

bool MainWindow::mayStopTheRun(const QString& opening) {
  if (!isRegistrationRunning()) {
    return true;
  }
  const QString name = QFileInfo(opening).fileName();
  if (state_->errorDialogs &&
      QMessageBox::question(
          this, QStringLiteral("Registration running"),
          QStringLiteral("A registration is running on the pair loaded. Stop it and open %1?")
              .arg(name),
          QMessageBox::Yes | QMessageBox::No, QMessageBox::No) == QMessageBox::Yes) {
    abandonJob();
    return true;
  }
  state_->status->setResult(
      QStringLiteral("Not opened: a registration is running (cancel it with Esc, then open %1).")
          .arg(name));
  return false;
}

bool MainWindow::hasUnsavedChanges() const { return !session_->undoStack().isClean(); }

void MainWindow::resizeEvent(QResizeEvent* event) {
  QMainWindow::resizeEvent(event);
  // On a small screen the docks give way, so the 3D view keeps at least about half the width.
  const int w = width();
  if (view_->width() < w * 45 / 100) {
    resizeDocks({state_->leftDock, state_->rightDock}, {w * 22 / 100, w * 28 / 100},
                Qt::Horizontal);
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (state_->errorDialogs && (hasUnsavedChanges() || isRegistrationRunning())) {
    const auto answer = QMessageBox::question(
        this, QStringLiteral("Quit PARE Workbench"),
        isRegistrationRunning()
            ? QStringLiteral("A registration is running and the alignment history is not saved. "
                             "Save a workspace before quitting?")
            : QStringLiteral("The alignment history has changes that are not saved. Save a "
                             "workspace before quitting?"),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Cancel) {
      event->ignore();
      return;
    }
    if (answer == QMessageBox::Save) {
      const QString path = QFileDialog::getSaveFileName(this, QStringLiteral("Save workspace"),
                                                        QStringLiteral("workspace.json"),
                                                        QStringLiteral("Workspaces (*.json)"));
      if (path.isEmpty() || !saveWorkspace(path)) {
        event->ignore();
        return;
      }
    }
  }
  abandonJob();  // no job outlives the window
  QMainWindow::closeEvent(event);
}

}  // namespace pare::ui
