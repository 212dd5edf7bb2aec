#include <pare/widgets/engine_settings.hpp>

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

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

std::string batchSetupFingerprint(const std::string& name, const EngineSettings& settings) {
  const Catalogue& catalogue = engineCatalogue();
  const std::string engine = engineName(name, settings);
  std::string text = "setup 2|" + engine;
  const EngineSpec* spec = catalogue.find(engine);
  if (spec == nullptr) return text;
  std::vector<std::string> engines{engine};
  engines.insert(engines.end(), spec->uses.begin(), spec->uses.end());
  bool model = false;
  for (const std::string& e : engines) {
    const EngineSpec* s = catalogue.find(e);
    if (s == nullptr) continue;
    model = model || e == "parenet";
    for (const OptionSpec& o : s->options)
      text += "|" + e + "." + o.key + "=" + pare::toString(catalogue.value(settings, e, o.key));
  }
  if (model) {
    const std::filesystem::path file = parenetModelFile(settings);
    std::error_code sizeError;
    std::error_code timeError;
    const std::uintmax_t size = file.empty() ? 0 : std::filesystem::file_size(file, sizeError);
    const auto time = file.empty() ? std::filesystem::file_time_type{}
                                   : std::filesystem::last_write_time(file, timeError);
    text += "|model=" + file.string() + ":" + std::to_string(sizeError ? 0 : size) + ":" +
            std::to_string(timeError ? 0 : time.time_since_epoch().count());
  }
  return text;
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
