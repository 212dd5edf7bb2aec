#include <pare/resources.hpp>

#include <cstdlib>
#include <system_error>

namespace pare {

std::filesystem::path findResourcesDir(const std::filesystem::path& sourceFallback) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("PARE_RESOURCES"); env && *env) return fs::path(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / ".." / "share" / "pare-workbench" / "resources";
    if (fs::is_directory(installed, ec)) return fs::weakly_canonical(installed, ec);
  }
  if (!sourceFallback.empty() && fs::is_directory(sourceFallback, ec)) return sourceFallback;
  return {};
}

std::filesystem::path defaultModelFile(const std::string& configName,
                                       const std::filesystem::path& sourceFallback) {
  const auto dir = findResourcesDir(sourceFallback);
  if (dir.empty()) return {};
  const auto file = dir / "models" / ("parenet-" + configName + ".pt");
  std::error_code ec;
  return std::filesystem::is_regular_file(file, ec) ? file : std::filesystem::path{};
}

std::filesystem::path defaultIndoorModelFile(const std::filesystem::path& sourceFallback) {
  for (const char* config : {"3dmatch", "3dmatch-5cm"}) {
    if (auto file = defaultModelFile(config, sourceFallback); !file.empty()) return file;
  }
  return {};
}

}  // namespace pare
