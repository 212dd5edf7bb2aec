#include "workbench_options.hpp"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

#include <cstdio>
#include <cstdlib>

namespace pare::app {

namespace {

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
  const QString installed =
      exeDir.filePath(QStringLiteral("../share/pare-workbench/resources"));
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

std::optional<WorkbenchOptions> parseWorkbenchOptions(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("PARE Workbench: register two 3D scans. Without SRC TGT it opens the "
                     "bundled 3DMatch sample pair."));
  // Both or neither: the usage line reads "[SRC TGT]".
  parser.addPositionalArgument(QStringLiteral("SRC"), QStringLiteral("source cloud file"),
                               QStringLiteral("[SRC"));
  parser.addPositionalArgument(QStringLiteral("TGT"), QStringLiteral("target cloud file"),
                               QStringLiteral("TGT]"));
  const QCommandLineOption gt(QStringLiteral("gt"),
                              QStringLiteral("ground-truth T_target_source file"),
                              QStringLiteral("T.txt"));
  const QCommandLineOption run(QStringLiteral("run"),
                               QStringLiteral("run FPFH + RANSAC after loading"));
  const QCommandLineOption screenshot(
      QStringLiteral("screenshot"), QStringLiteral("save the window as PNG FILE and exit"),
      QStringLiteral("FILE"));
  parser.addOptions({gt, run, screenshot});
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
  options.groundTruth = parser.value(gt);
  options.run = parser.isSet(run);
  options.screenshot = parser.value(screenshot);
  const QStringList positional = parser.positionalArguments();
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
