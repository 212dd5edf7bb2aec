#pragma once
// Checks the engine-running verbs make before a run, and the run itself with errors that name
// the file they are about.

#include <pare/point_cloud.hpp>
#include <pare/registration/engine.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pare::cli {

/// Each given output must be writable (io::checkWritable) and no two may be the same file
/// (symbolic links followed). @throws UsageError / pare::IoError naming the option and file.
void checkOutputs(const std::vector<std::pair<std::string, std::optional<std::string>>>& outputs);

/// checkParenetMemory() where PARE-Net is built in; without it every engine passes.
void checkMemoryBudget(const Engine& engine, const PointCloud& source, const PointCloud& target);

/// engine.run(), with a rejection of one cloud ("source cloud has 2 points") reported as an
/// IoError naming that cloud's file.
[[nodiscard]] RegistrationResult runNamingFiles(const Engine& engine,
                                                const RegistrationInput& input,
                                                const std::filesystem::path& sourceFile,
                                                const std::filesystem::path& targetFile,
                                                const ProgressFn& progress);

/// The note a report gets when a cloud is stored against an origin (PointCloud::origin).
[[nodiscard]] std::string originNote(const Eigen::Vector3d& sourceOrigin,
                                     const Eigen::Vector3d& targetOrigin);

}  // namespace pare::cli
