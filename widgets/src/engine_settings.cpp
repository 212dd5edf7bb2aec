#include <pare/widgets/engine_settings.hpp>

#include <mutex>
#include <system_error>

namespace pare::ui {

namespace {

std::filesystem::path sourceResources() {
#ifdef PARE_SOURCE_RESOURCES_DIR
  return PARE_SOURCE_RESOURCES_DIR;
#else
  return {};
#endif
}

/// The last model loaded, kept while its file is unchanged: a second run does not re-read it.
class ModelCache {
public:
  std::shared_ptr<const ParenetModel> load(const std::filesystem::path& file) {
    std::error_code ec;
    const auto stamp = std::filesystem::last_write_time(file, ec);
    const auto size = std::filesystem::file_size(file, ec);
    const std::lock_guard lock(mutex_);
    if (model_ && !ec && file == file_ && stamp == stamp_ && size == size_) {
      return model_;
    }
    model_ = loadParenetModel(file);  // throws ModelLoadError naming the file
    file_ = file;
    stamp_ = stamp;
    size_ = size;
    return model_;
  }

private:
  std::mutex mutex_;
  std::shared_ptr<const ParenetModel> model_;
  std::filesystem::path file_;
  std::filesystem::file_time_type stamp_{};
  std::uintmax_t size_ = 0;
};

ModelCache& modelCache() {
  static ModelCache cache;
  return cache;
}

}  // namespace

std::shared_ptr<const ParenetModel> loadCachedParenetModel(const std::filesystem::path& file) {
  return modelCache().load(file);
}

const Catalogue& engineCatalogue() {
  static const Catalogue catalogue =
      pare::engineCatalogue({sourceResources(), loadCachedParenetModel});
  return catalogue;
}

std::string engineName(const std::string& name, const EngineSettings& settings) {
  return name.empty() ? engineCatalogue().engineName(settings) : name;
}

std::unique_ptr<Engine> makeEngine(const std::string& name, const EngineSettings& settings) {
  EngineSettings s = settings;
  s.engine = engineName(name, settings);
  return engineCatalogue().make(s);
}

std::filesystem::path parenetModelFile(const EngineSettings& settings) {
  return pare::parenetModelFile(settings.of("parenet"), sourceResources());
}

FpfhRansacConfig fpfhConfig(const EngineSettings& settings) {
  return pare::fpfhConfig(settings.of("fpfh"));
}
IcpConfig icpConfig(const EngineSettings& settings) { return pare::icpConfig(settings.of("icp")); }

}  // namespace pare::ui
