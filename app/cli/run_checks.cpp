#include "run_checks.hpp"

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/system_memory.hpp>

#include "args.hpp"
#ifdef PARE_WITH_TORCH
#include <pare/learned/auto_engine.hpp>
#include <pare/learned/parenet.hpp>
#endif

#include <algorithm>
#include <cstdio>
#include <map>

namespace pare::cli {

void checkOutputs(const std::vector<std::pair<std::string, std::optional<std::string>>>& outputs) {
  std::map<std::filesystem::path, std::string> seen;
  for (const auto& [option, file] : outputs) {
    if (!file) continue;
    io::checkWritable(*file);
    const auto [it, added] = seen.emplace(io::writeTarget(*file), option);
    if (!added) {
      throw UsageError{option + " " + *file + ": the same file as " + it->second +
                       "; one would overwrite the other: give each output its own file"};
    }
  }
}

void checkMemoryBudget([[maybe_unused]] const Engine& engine,
                       [[maybe_unused]] const PointCloud& source,
                       [[maybe_unused]] const PointCloud& target) {
#ifdef PARE_WITH_TORCH
  const ParenetConfig* config = nullptr;
  if (const auto* parenet = dynamic_cast<const ParenetEngine*>(&engine))
    config = &parenet->networkConfig();
  if (const auto* automatic = dynamic_cast<const AutoEngine*>(&engine)) {
    // Where the auto engine runs FPFH alone there is no network to fit in memory.
    const AutoEngineConfig& a = automatic->config();
    if (parenetScaleProblem(automatic->networkConfig(), source, target, a.fewestSuperpoints,
                            a.mostSuperpoints)
            .empty()) {
      config = &automatic->networkConfig();
    }
  }
  if (!config) return;
  const double need = estimateParenetRun(*config, source, target).peakMemoryBytes;
  const double have = availableMemoryBytes();
  if (have > 0.0 && need > 0.9 * have) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "PARE-Net would need about %.1f GiB for these clouds (predicted peak), more than "
                  "the %.1f GiB "
                  "this process can use: crop or subsample the scans, or use --engine fpfh",
                  need / 1073741824.0, have / 1073741824.0);
    throw InvalidInput(text);
  }
#endif
}

RegistrationResult runNamingFiles(const Engine& engine, const RegistrationInput& input,
                                  const std::filesystem::path& sourceFile,
                                  const std::filesystem::path& targetFile,
                                  const ProgressFn& progress) {
  try {
    return engine.run(input, progress);
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    const auto about = [&what](const char* which) { return what.rfind(which, 0) == 0; };
    if (about("source cloud") || about("the source cloud")) throw IoError(sourceFile, what);
    if (about("target cloud") || about("the target cloud")) throw IoError(targetFile, what);
    throw;
  }
}

std::string originNote(const Eigen::Vector3d& so, const Eigen::Vector3d& to) {
  char text[400];
  std::snprintf(
      text, sizeof text,
      "large coordinates: the clouds are processed relative to (%.0f, %.0f, %.0f) (source) and "
      "(%.0f, %.0f, %.0f) (target) m; T_target_source and the written files are in the files' "
      "coordinates, TE is measured at those origins",
      so.x(), so.y(), so.z(), to.x(), to.y(), to.z());
  return text;
}

}  // namespace pare::cli
