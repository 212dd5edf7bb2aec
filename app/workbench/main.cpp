// pare-workbench [SRC TGT] [--gt T.txt] [--engine auto|parenet|fpfh|icp] [--weights FILE] [--run]
// [--view overlay|side-by-side] [--transform T.txt] [--colour MODE] [--screenshot FILE]
// [--batch SET --run --report DIR]: wiring only.

#include <pare/io/atomic_file.hpp>
#include <pare/resources.hpp>
#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QApplication>
#include <QTimer>

#include <cstdio>
#include <cstring>
#include <exception>

#include "batch_report.hpp"
#include "render_bench.hpp"
#include "screenshot_job.hpp"
#include "workbench_options.hpp"

namespace {

/// --view, --weights and --engine become the session's view mode, model and engine. Without
/// --engine the engine catalogue's default rule picks one (the same as pare's).
void applyOptions(pare::ui::MainWindow& window, pare::app::WorkbenchOptions& options) {
  pare::ui::Session& session = window.session();
  pare::ui::ViewConfig view = session.viewConfig();
  pare::ui::viewModeFromString(options.view.toLatin1().constData(), view.mode);
  if (!options.colour.isEmpty() &&
      pare::ui::colorModeFromString(options.colour.toLatin1().constData(), view.colorMode)) {
    view.colorModeByUser = true;  // a run keeps it
  }
  session.setViewConfig(view);
  pare::ui::EngineSettings engine = session.engineSettings();
  if (!options.weights.isEmpty()) {
    pare::ui::engineCatalogue().set(engine, "parenet", "weights", options.weights.toStdString());
  }
  engine.engine = options.engine.toStdString();
  options.engine = QString::fromStdString(pare::ui::engineName(engine.engine, engine));
  session.setEngineSettings(engine);
}

constexpr int kScreenshotWidth = 1280;
constexpr int kScreenshotHeight = 800;

int runInteractive(QApplication& app, pare::ui::MainWindow& window,
                   const pare::app::WorkbenchOptions& options) {
  window.show();
  // Each open* reports its own error in a message box and keeps what was loaded before.
  const bool sourceLoaded = window.openSource(options.source);
  const bool targetLoaded = window.openTarget(options.target);
  if (!options.groundTruth.isEmpty()) {
    window.openGroundTruth(options.groundTruth);
  }
  if (sourceLoaded && targetLoaded && !options.transform.isEmpty()) {
    try {
      window.loadAlignment(options.transform);
    } catch (const std::exception& error) {
      window.reportError(QStringLiteral("Cannot load transform"), QString::fromUtf8(error.what()));
    }
  }
  if (sourceLoaded && targetLoaded && options.run) {
    window.runRegistration(options.engine);
  }
  return app.exec();
}

/// Loads the pair for a batch mode (screenshot, bench); false after a one-line error.
bool loadForBatch(pare::ui::MainWindow& window, const pare::app::WorkbenchOptions& options) {
  window.setErrorDialogsEnabled(false);
  window.setFixedSize(kScreenshotWidth, kScreenshotHeight);
  try {
    window.loadSource(options.source);
    window.loadTarget(options.target);
    if (!options.groundTruth.isEmpty()) {
      window.loadGroundTruth(options.groundTruth);
    }
    if (!options.transform.isEmpty()) {
      window.loadAlignment(options.transform);
    }
  } catch (const std::exception& error) {
    QString line = QString::fromUtf8(error.what());
    line.replace(QLatin1Char('\n'), QLatin1Char(' '));
    std::fprintf(stderr, "pare-workbench: %s\n", line.toLocal8Bit().constData());
    return false;
  }
  return true;
}

int runScreenshot(QApplication& app, pare::ui::MainWindow& window,
                  const pare::app::WorkbenchOptions& options) {
  if (!loadForBatch(window, options)) {
    return 2;
  }
  window.show();
  auto* job = new pare::app::ScreenshotJob(window, options.screenshot,
                                           options.run ? options.engine : QString());
  QTimer::singleShot(0, job, &pare::app::ScreenshotJob::start);
  return app.exec();
}

int runBench(QApplication& app, pare::ui::MainWindow& window,
             const pare::app::WorkbenchOptions& options) {
  if (!loadForBatch(window, options)) {
    return 2;
  }
  window.show();
  int code = 0;
  QTimer::singleShot(300, &window, [&] {  // after the first frames: the GL context exists
    code = pare::app::runRenderBench(window, options.benchFrames);
    app.exit(code);
  });
  app.exec();
  return code;
}

/// --batch SET [--run] [--screenshot FILE]: the set in the Batch dock (run, then captured).
int runBatchView(QApplication& app, pare::ui::MainWindow& window,
                 const pare::app::WorkbenchOptions& options) {
  const bool capture = !options.screenshot.isEmpty();
  if (capture) {
    window.setErrorDialogsEnabled(false);
    window.setFixedSize(kScreenshotWidth, kScreenshotHeight);
  }
  window.show();
  window.batch().setSecondEngine(options.compare.toStdString());
  if (!window.openBatch(options.batch)) {
    if (capture) {
      std::fprintf(stderr, "pare-workbench: %s\n",
                   window.resultStatusText().toLocal8Bit().constData());
      return 2;
    }
    return app.exec();
  }
  auto* job =
      capture ? new pare::app::ScreenshotJob(window, options.screenshot, QString()) : nullptr;
  if (options.run) {
    if (job != nullptr) {
      QObject::connect(&window.batch(), &pare::ui::BatchSession::finished, job,
                       &pare::app::ScreenshotJob::start);
    }
    window.runBatch();
  } else if (job != nullptr) {
    QTimer::singleShot(0, job, &pare::app::ScreenshotJob::start);
  }
  return app.exec();
}

/// True when the arguments ask for the windowless batch report (--batch with --report: it needs
/// no display).
bool batchReportAsked(int argc, char** argv) {
  const auto given = [argc, argv](const char* option) {
    const std::size_t n = std::strlen(option);
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], option) == 0 ||
          (std::strncmp(argv[i], option, n) == 0 && argv[i][n] == '=')) {
        return true;
      }
    }
    return false;
  };
  return given("--batch") && given("--report");
}

}  // namespace

int main(int argc, char** argv) {
  if (batchReportAsked(argc, argv) && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");  // no window is opened: a server has no display
  }
  pare::ui::VtkView::setDefaultSurfaceFormat();  // before QApplication
  QApplication app(argc, argv);
  pare::io::removeTemporariesOnSignal();
  QApplication::setOrganizationName(QStringLiteral("pare-workbench"));
  QApplication::setApplicationName(QStringLiteral("pare-workbench"));
  QApplication::setApplicationVersion(QStringLiteral("0.1.0"));

  auto options = pare::app::parseWorkbenchOptions(QApplication::arguments());
  if (!options) {
    return 2;
  }
  if (!options->batch.isEmpty() && !options->report.isEmpty()) {
    pare::EngineSettings settings;
    if (!options->weights.isEmpty()) {
      pare::ui::engineCatalogue().set(settings, "parenet", "weights",
                                      options->weights.toStdString());
    }
    std::vector<std::string> engines{options->engine.toStdString()};
    if (!options->compare.isEmpty()) engines.push_back(options->compare.toStdString());
    return pare::app::runBatchReport(options->batch, engines, settings, options->report,
                                     options->rerun);
  }
  pare::ui::MainWindow window;
  applyOptions(window, *options);
  if (!options->batch.isEmpty()) {
    return runBatchView(app, window, *options);
  }
  if (options->benchRender) {
    return runBench(app, window, *options);
  }
  if (!options->screenshot.isEmpty()) {
    return runScreenshot(app, window, *options);
  }
  return runInteractive(app, window, *options);
}
