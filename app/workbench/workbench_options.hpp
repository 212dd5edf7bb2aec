#pragma once
// pare-workbench command line: [SRC TGT] [--gt T.txt] [--engine parenet|fpfh|icp]
// [--weights FILE] [--run] [--view overlay|side-by-side] [--transform T.txt]
// [--colour distance|cloud|height|rgb|intensity] [--screenshot FILE] [--bench-render].

#include <QString>
#include <QStringList>

#include <optional>

namespace pare::app {

struct WorkbenchOptions {
  QString source;       ///< cloud file; the bundled sample when no positional arguments
  QString target;       ///< cloud file
  QString groundTruth;  ///< optional T_target_source file
  /// Engine of --run and of Registration > Run: parenet when a model is bundled (or given with
  /// --weights), else fpfh; --engine overrides.
  QString engine;
  /// With --batch, `--engine A,B`: B, run side by side with A (engine holds A).
  QString compare;
  QString weights;   ///< PARE-Net model file (or "random"); empty = the bundled one
  bool run = false;  ///< start the engine right after loading
  QString view = QStringLiteral("overlay");  ///< "overlay" or "side-by-side"
  QString transform;         ///< T_target_source file shown as the alignment after loading
  QString colour;            ///< colour mode name (ui::colorModeFromString); empty = the default
  QString screenshot;        ///< non-empty: render, save this PNG, exit
  QString batch;             ///< a pairs file or 3DMatch folder: the batch mode
  QString report;            ///< with --batch --run: write the report here and exit
  bool rerun = false;        ///< with --batch: run every pair again, not using stored results
  bool benchRender = false;  ///< print the view's frames per second and exit
  int benchFrames = 60;      ///< frames per mode of --bench-render
};

/// Parses @p arguments (argv as a list); handles --help / --version itself (prints, exits 0).
/// Returns the options, or an empty optional after writing a one-line error to stderr.
[[nodiscard]] std::optional<WorkbenchOptions> parseWorkbenchOptions(const QStringList& arguments);

/// The resources folder: <exe dir>/../share/pare-workbench/resources when installed, else the
/// source tree's resources/. Empty when neither exists.
[[nodiscard]] QString findResourcesDir();

}  // namespace pare::app
