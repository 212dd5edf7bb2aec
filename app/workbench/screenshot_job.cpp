#include "screenshot_job.hpp"

#include <pare/io/transform_io.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>

#include <QCoreApplication>
#include <QImage>
#include <QPixmap>
#include <QTimer>

#include <cstdio>
#include <utility>

namespace pare::app {

namespace {

constexpr int kFirstFrameTimeoutMs = 5000;  // grab anyway if no frame was presented by then

}  // namespace

ScreenshotJob::ScreenshotJob(ui::MainWindow& window, QString file, QString engine)
    : QObject(&window), window_(window), file_(std::move(file)), engine_(std::move(engine)) {}

void ScreenshotJob::start() {
  if (engine_.isEmpty()) {
    captureWhenDrawn();
    return;
  }
  connect(&window_, &ui::MainWindow::registrationEnded, this, &ScreenshotJob::onRegistrationEnded);
  if (!window_.runRegistration(engine_)) {
    fail(QStringLiteral("cannot start the registration: %1").arg(window_.resultStatusText()));
  }
}

void ScreenshotJob::onRegistrationEnded(bool succeeded, const QString& message) {
  if (!succeeded) {
    fail(QStringLiteral("registration failed: %1").arg(message));
    return;
  }
  std::fprintf(stdout, "%s\n", window_.resultStatusText().toLocal8Bit().constData());
  if (window_.lastResult()) {
    std::fprintf(stdout, "T_target_source:\n%s",
                 io::formatTransform(window_.lastResult()->T_target_source).c_str());
  }
  std::fflush(stdout);
  captureWhenDrawn();
}

void ScreenshotJob::captureWhenDrawn() {
  // The 3D view presents its first frame asynchronously after show(); grab after it (or after
  // a timeout: grab() renders the view itself anyway).
  ui::CloudView& view = window_.cloudView();
  connect(&view, &ui::CloudView::frameSwapped, this, &ScreenshotJob::capture, Qt::QueuedConnection);
  QTimer::singleShot(kFirstFrameTimeoutMs, this, &ScreenshotJob::capture);
  view.update();
}

void ScreenshotJob::capture() {
  if (done_) {
    return;
  }
  done_ = true;
  const QImage image = window_.grab().toImage();
  if (image.isNull()) {
    fail(QStringLiteral("could not grab the window"));
    return;
  }
  if (!image.save(file_, "PNG")) {
    fail(QStringLiteral("%1: cannot write the PNG").arg(file_));
    return;
  }
  QCoreApplication::exit(0);
}

void ScreenshotJob::fail(const QString& message) {
  done_ = true;
  QString line = message;
  line.replace(QLatin1Char('\n'), QLatin1Char(' '));
  std::fprintf(stderr, "pare-workbench: %s\n", line.toLocal8Bit().constData());
  std::fflush(stderr);
  QCoreApplication::exit(2);
}

}  // namespace pare::app
