#include "run_checks.hpp"

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>

#include "args.hpp"
#ifdef PARE_WITH_TORCH
#include <pare/learned/memory_budget.hpp>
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
  checkParenetMemory(engine, source, target);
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
