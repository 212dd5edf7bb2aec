#include <pare/widgets/main_window.hpp>

#include <pare/engines/engine_factory.hpp>
#include <pare/error.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/registration_controller.hpp>

#include "actions/workbench_menus.hpp"
#include "file_loading.hpp"
#include "status_panel.hpp"
#include "status_text.hpp"

#include <QCloseEvent>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMessageBox>
#include <QStatusBar>

#include <exception>
#include <utility>

namespace pare::ui {

struct MainWindow::State {
  std::shared_ptr<const PointCloud> source;
  std::shared_ptr<const PointCloud> target;
  QString sourceName;
  QString targetName;
  std::optional<Eigen::Isometry3d> T_gt;
  std::optional<RegistrationResult> lastResult;
  RegistrationController* controller = nullptr;
  detail::StatusPanel* status = nullptr;
  QElapsedTimer clock;
  bool errorDialogs = true;
};

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), state_(std::make_unique<State>()), view_(new CloudView(this)) {
  setWindowTitle(QStringLiteral("PARE Workbench"));
  setCentralWidget(view_);
  state_->controller = new RegistrationController(this);
  state_->status = new detail::StatusPanel(*statusBar());
  detail::buildWorkbenchMenus(*this);

  auto* controller = state_->controller;
  connect(controller, &RegistrationController::started, this, &MainWindow::onStarted);
  connect(controller, &RegistrationController::progressed, state_->status,
          &detail::StatusPanel::setProgress);
  connect(controller, &RegistrationController::finished, this, &MainWindow::onFinished);
  connect(controller, &RegistrationController::failed, this, &MainWindow::onFailed);
  connect(state_->status, &detail::StatusPanel::cancelClicked, this,
          &MainWindow::cancelRegistration);
  refreshCounts();
  resize(1280, 800);
}

MainWindow::~MainWindow() { state_->controller->shutdown(); }

void MainWindow::loadSource(const QString& path) {
  auto cloud = detail::loadCloudFile(path);  // throws before anything changes
  abandonJob();                              // a running job would be about the old pair
  state_->source = std::move(cloud);
  state_->sourceName = QFileInfo(path).fileName();
  state_->lastResult.reset();
  view_->setSourceCloud(*state_->source);
  view_->setSourcePose(Eigen::Isometry3d::Identity());
  view_->resetView();
  refreshCounts();
}

void MainWindow::loadTarget(const QString& path) {
  auto cloud = detail::loadCloudFile(path);
  abandonJob();
  state_->target = std::move(cloud);
  state_->targetName = QFileInfo(path).fileName();
  state_->lastResult.reset();
  view_->setTargetCloud(*state_->target);
  view_->setSourcePose(Eigen::Isometry3d::Identity());
  view_->resetView();
  refreshCounts();
}

void MainWindow::loadGroundTruth(const QString& path) {
  state_->T_gt = detail::loadTransformFile(path);
  refreshCounts();
}

bool MainWindow::openSource(const QString& path) {
  try {
    loadSource(path);
    return true;
  } catch (const std::exception& error) {
    return reportLoadError(path, error);
  }
}

bool MainWindow::openTarget(const QString& path) {
  try {
    loadTarget(path);
    return true;
  } catch (const std::exception& error) {
    return reportLoadError(path, error);
  }
}

bool MainWindow::openGroundTruth(const QString& path) {
  try {
    loadGroundTruth(path);
    return true;
  } catch (const std::exception& error) {
    return reportLoadError(path, error);
  }
}

bool MainWindow::reportLoadError(const QString& path, const std::exception& error) {
  const bool named = dynamic_cast<const IoError*>(&error) != nullptr;
  const QString text = named ? QString::fromUtf8(error.what())
                             : QStringLiteral("%1: %2").arg(path, QString::fromUtf8(error.what()));
  state_->status->setResult(text);
  if (state_->errorDialogs) {
    QMessageBox::critical(this, QStringLiteral("Cannot open file"), text);
  }
  return false;
}

bool MainWindow::runRegistration(const QString& engineName) {
  if (!state_->source || !state_->target) {
    state_->status->setResult(QStringLiteral("Load a source and a target cloud first."));
    return false;
  }
  if (isRegistrationRunning()) {
    state_->status->setResult(QStringLiteral("A registration is already running."));
    return false;
  }
  std::shared_ptr<const Engine> engine;
  try {
    engine = makeClassicalEngine(engineName.toStdString());
  } catch (const std::exception& error) {
    state_->status->setResult(QString::fromUtf8(error.what()));
    return false;
  }
  RegistrationInput input;
  input.source = state_->source;
  input.target = state_->target;
  input.T_initial = view_->sourcePose();  // refiners start from what is on screen
  state_->clock.start();
  return state_->controller->start(std::move(engine), std::move(input));
}

void MainWindow::cancelRegistration() { state_->controller->cancel(); }

bool MainWindow::isRegistrationRunning() const noexcept {
  return state_->controller->isRunning();
}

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
  const bool hasTransform = result.status == RegistrationStatus::Ok ||
                            result.status == RegistrationStatus::NotConverged;
  if (hasTransform) {
    view_->setSourcePose(result.T_target_source);
  }
  state_->status->setResult(detail::resultText(result, seconds, state_->T_gt));
  state_->lastResult = result;
  Q_EMIT busyChanged(false);
  Q_EMIT registrationEnded(true, QString::fromLatin1(toString(result.status)));
}

void MainWindow::onFailed(const QString& message) {
  state_->status->hideProgress();
  state_->status->setResult(QStringLiteral("registration failed: %1").arg(message));
  Q_EMIT busyChanged(false);
  Q_EMIT registrationEnded(false, message);
  if (state_->errorDialogs) {
    QMessageBox::warning(this, QStringLiteral("Registration failed"), message);
  }
}

void MainWindow::refreshCounts() {
  const std::size_t sourceCount = state_->source ? state_->source->size() : 0;
  const std::size_t targetCount = state_->target ? state_->target->size() : 0;
  state_->status->setCounts(detail::pointCountText(sourceCount, state_->sourceName, targetCount,
                                                   state_->targetName, state_->T_gt.has_value()));
}

void MainWindow::abandonJob() {
  if (!isRegistrationRunning()) {
    return;
  }
  state_->controller->shutdown();  // cancel and wait; the result is dropped
  state_->status->hideProgress();
  state_->status->setResult(QStringLiteral("registration abandoned"));
  Q_EMIT busyChanged(false);
}

void MainWindow::setErrorDialogsEnabled(bool enabled) { state_->errorDialogs = enabled; }

void MainWindow::closeEvent(QCloseEvent* event) {
  abandonJob();  // no job outlives the window
  QMainWindow::closeEvent(event);
}

}  // namespace pare::ui
