#include "workbench_options.hpp"

#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/view_config.hpp>

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

#include <cstdio>
#include <cstdlib>

namespace pare::app {

namespace {

/// "auto|parenet|fpfh|icp" (with @p separator), from the engine catalogue.
QString engineNames(const char* separator) {
  QStringList names;
  for (const std::string& name : pare::ui::engineCatalogue().names())
    names << QString::fromStdString(name);
  return names.join(QLatin1String(separator));
}

void printError(const QString& message) {
  std::fprintf(stderr, "pare-workbench: %s\n", message.toLocal8Bit().constData());
}

/// Fills source / target / ground truth from the bundled sample.
bool useBundledSample(WorkbenchOptions& options) {
  const QString resources = findResourcesDir();
  if (resources.isEmpty()) {
    printError(QStringLiteral("bundled sample not found (no resources folder); pass SRC TGT"));
    return false;
  }
  const QDir sample(QDir(resources).filePath(QStringLiteral("sample")));
  options.source = sample.filePath(QStringLiteral("src.npy"));
  options.target = sample.filePath(QStringLiteral("ref.npy"));
  if (options.groundTruth.isEmpty()) {
    options.groundTruth = sample.filePath(QStringLiteral("gt.npy"));
  }
  return true;
}

}  // namespace

QString findResourcesDir() {
  const QDir exeDir(QCoreApplication::applicationDirPath());
  const QString installed = exeDir.filePath(QStringLiteral("../share/pare-workbench/resources"));
  if (QFileInfo(installed).isDir()) {
    return QDir::cleanPath(installed);
  }
#ifdef PARE_SOURCE_RESOURCES_DIR
  const QString source = QStringLiteral(PARE_SOURCE_RESOURCES_DIR);
  if (QFileInfo(source).isDir()) {
    return QDir::cleanPath(source);
  }
#endif
  return {};
}

namespace {

/// The options of the parser, declared once.
struct OptionSet {
  QCommandLineOption gt{QStringLiteral("gt"), QStringLiteral("ground-truth T_target_source file"),
                        QStringLiteral("T.txt")};
  QCommandLineOption engine{
      QStringLiteral("engine"),
      QStringLiteral("engine of --run: %1 (default: %2); with --batch two as A,B run side by "
                     "side (e.g. auto,fpfh)")
          .arg(engineNames(", "),
               QString::fromStdString(pare::ui::engineCatalogue().defaultRuleDescription())),
      engineNames("|")};
  QCommandLineOption weights{
      QStringLiteral("weights"),
      QStringLiteral("PARE-Net model file (default: the bundled resources/models/"
                     "parenet-3dmatch.pt, else parenet-3dmatch-5cm.pt); 'random' = untrained "
                     "weights, for speed tests"),
      QStringLiteral("FILE")};
  QCommandLineOption run{QStringLiteral("run"),
                         QStringLiteral("run the engine (--engine) after loading")};
  QCommandLineOption view{QStringLiteral("view"),
                          QStringLiteral("3D view mode: overlay (default) or side-by-side"),
                          QStringLiteral("overlay|side-by-side"), QStringLiteral("overlay")};
  QCommandLineOption transform{
      QStringLiteral("transform"),
      QStringLiteral("show the source under this T_target_source (text, JSON or NPY) after "
                     "loading, as Alignment > Load transform file does"),
      QStringLiteral("T.txt")};
  QCommandLineOption colour{
      QStringLiteral("colour"),
      QStringLiteral("colour the points by distance (to the other cloud, under the pose shown), "
                     "cloud (source orange, target blue), height, rgb (their own colours) or "
                     "intensity; default: cloud, and distance once a run has a pose"),
      QStringLiteral("distance|cloud|height|rgb|intensity")};
  QCommandLineOption batch{
      QStringLiteral("batch"),
      QStringLiteral("a set of pairs (a pairs file or a 3DMatch folder, as pare eval reads); "
                     "opened in the Batch dock with the results stored beside it; --run runs the "
                     "pairs without one; with --run --report DIR: without a window, and write "
                     "DIR/report.csv and DIR/report.html"),
      QStringLiteral("PAIRS_FILE|3DMATCH_DIR")};
  QCommandLineOption report{QStringLiteral("report"),
                            QStringLiteral("folder of the --batch report"), QStringLiteral("DIR")};
  QCommandLineOption rerun{QStringLiteral("rerun"),
                           QStringLiteral("with --batch: run every pair again instead of using "
                                          "the results stored beside the set")};
  QCommandLineOption screenshot{QStringLiteral("screenshot"),
                                QStringLiteral("save the window as PNG FILE and exit"),
                                QStringLiteral("FILE")};
  QCommandLineOption benchRender{
      QStringLiteral("bench-render"),
      QStringLiteral("print the 3D view's frames per second (full detail, and the level of "
                     "detail used while the camera moves) on the pair, then exit")};
  QCommandLineOption benchFrames{QStringLiteral("bench-frames"),
                                 QStringLiteral("frames per mode of --bench-render (default 60)"),
                                 QStringLiteral("N"), QStringLiteral("60")};
};

void describe(QCommandLineParser& parser, const OptionSet& set) {
  parser.setApplicationDescription(
      QStringLiteral("PARE Workbench: register two 3D scans. Without SRC TGT it opens the "
                     "bundled 3DMatch sample pair."));
  // Both or neither: the usage line reads "[SRC TGT]".
  parser.addPositionalArgument(QStringLiteral("SRC"), QStringLiteral("source cloud file"),
                               QStringLiteral("[SRC"));
  parser.addPositionalArgument(QStringLiteral("TGT"), QStringLiteral("target cloud file"),
                               QStringLiteral("TGT]"));
  parser.addOptions({set.gt, set.engine, set.weights, set.run, set.view, set.transform, set.colour,
                     set.batch, set.report, set.rerun, set.screenshot, set.benchRender,
                     set.benchFrames});
}

/// The option values; false after printing an error for an invalid one.
bool readValues(const QCommandLineParser& parser, const OptionSet& set, WorkbenchOptions& options) {
  options.groundTruth = parser.value(set.gt);
  options.run = parser.isSet(set.run);
  options.engine = parser.value(set.engine);
  if (const QStringList two = options.engine.split(QLatin1Char(',')); two.size() == 2) {
    options.engine = two[0];
    options.compare = two[1];
    if (parser.value(set.batch).isEmpty()) {
      printError(QStringLiteral("--engine %1,%2: two engines side by side need --batch")
                     .arg(two[0], two[1]));
      return false;
    }
  }
  options.weights = parser.value(set.weights);
  options.view = parser.value(set.view);
  options.screenshot = parser.value(set.screenshot);
  options.transform = parser.value(set.transform);
  options.batch = parser.value(set.batch);
  options.report = parser.value(set.report);
  options.rerun = parser.isSet(set.rerun);
  if (!options.report.isEmpty() && !options.run) {
    printError(QStringLiteral("--report needs --run (the report is of a run)"));
    return false;
  }
  if (options.batch.isEmpty() && !options.report.isEmpty()) {
    printError(QStringLiteral("--report needs --batch"));
    return false;
  }
  options.colour = parser.value(set.colour);
  pare::ui::ColorMode mode{};
  if (!options.colour.isEmpty() &&
      !pare::ui::colorModeFromString(options.colour.toLatin1().constData(), mode)) {
    printError(
        QStringLiteral("--colour: expected distance, cloud, height, rgb or intensity, got %1")
            .arg(options.colour));
    return false;
  }
  options.benchRender = parser.isSet(set.benchRender);
  bool framesOk = false;
  options.benchFrames = parser.value(set.benchFrames).toInt(&framesOk);
  if (!framesOk || options.benchFrames < 1) {
    printError(QStringLiteral("--bench-frames: expected a positive integer, got %1")
                   .arg(parser.value(set.benchFrames)));
    return false;
  }
  for (const QString& name : {options.engine, options.compare}) {
    if (!name.isEmpty() && pare::ui::engineCatalogue().find(name.toStdString()) == nullptr) {
      printError(QStringLiteral("--engine: expected one of %1 (or, with --batch, two of them "
                                "as A,B), got %2")
                     .arg(engineNames(", "), parser.value(set.engine)));
      return false;
    }
  }
  if (options.view != QLatin1String("overlay") && options.view != QLatin1String("side-by-side")) {
    printError(
        QStringLiteral("--view: expected overlay or side-by-side, got %1").arg(options.view));
    return false;
  }
  return true;
}

}  // namespace

std::optional<WorkbenchOptions> parseWorkbenchOptions(const QStringList& arguments) {
  QCommandLineParser parser;
  const OptionSet set;
  describe(parser, set);
  const QCommandLineOption help = parser.addHelpOption();
  const QCommandLineOption version = parser.addVersionOption();
  if (!parser.parse(arguments)) {
    printError(parser.errorText());
    return std::nullopt;
  }
  if (parser.isSet(help)) {
    parser.showHelp(0);  // exits
  }
  if (parser.isSet(version)) {
    parser.showVersion();  // exits
  }
  WorkbenchOptions options;
  if (!readValues(parser, set, options)) {
    return std::nullopt;
  }
  const QStringList positional = parser.positionalArguments();
  if (!options.batch.isEmpty()) {
    if (!positional.isEmpty()) {
      printError(QStringLiteral("--batch takes its pairs from the set, not SRC TGT"));
      return std::nullopt;
    }
    return options;
  }
  if (positional.size() == 2) {
    options.source = positional.at(0);
    options.target = positional.at(1);
    return options;
  }
  if (!positional.isEmpty()) {
    printError(QStringLiteral("expected SRC and TGT, or no cloud arguments for the sample"));
    return std::nullopt;
  }
  if (!useBundledSample(options)) {
    return std::nullopt;
  }
  return options;
}

}  // namespace pare::app
