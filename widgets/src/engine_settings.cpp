#include <pare/widgets/engine_settings.hpp>

#include <pare/engines/engine_factory.hpp>
#include <pare/learned/auto_engine.hpp>
#include <pare/error.hpp>
#include <pare/resources.hpp>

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

std::shared_ptr<const ParenetModel> parenetModel(const ParenetSettings& s) {
  if (s.weights == "random") {
    return makeParenetModel(parenetConfigByName(s.config));
  }
  const std::filesystem::path file = parenetModelFile(s);
  if (file.empty()) {
    const std::filesystem::path resources = findResourcesDir(sourceResources());
    throw InvalidInput("no PARE-Net model for config " + s.config + ": " +
                       (resources.empty() ? std::string("no resources folder found")
                                          : (resources / "models").string() + " has no parenet-" +
                                                s.config + ".pt") +
                       "; choose a model file in Registration > Engine settings");
  }
  return loadCachedParenetModel(file);
}

}  // namespace

std::shared_ptr<const ParenetModel> loadCachedParenetModel(const std::filesystem::path& file) {
  return modelCache().load(file);
}

FpfhRansacConfig defaultWorkbenchFpfh() {
  FpfhRansacConfig c;
  c.adaptVoxel = true;
  return c;
}

IcpConfig defaultWorkbenchIcp() {
  IcpConfig c;
  c.adaptVoxel = true;
  return c;
}

const std::vector<std::string>& engineNames() {
  static const std::vector<std::string> names{"auto", "parenet", "fpfh", "icp"};
  return names;
}

std::filesystem::path parenetModelFile(const ParenetSettings& settings) {
  if (settings.weights == "random") {
    return {};
  }
  if (!settings.weights.empty()) {
    return settings.weights;
  }
  if (auto file = defaultModelFile(settings.config, sourceResources()); !file.empty()) return file;
  // The two indoor configurations stand in for each other: the model file brings its config.
  if (settings.config == "3dmatch" || settings.config == "3dmatch-5cm") return defaultIndoorModelFile(sourceResources());
  return {};
}

std::unique_ptr<Engine> makeEngine(const std::string& name, const EngineSettings& settings) {
  if (name == "auto") {
    AutoEngineConfig c;
    c.fpfh = settings.fpfh;
    c.fpfh.refineWithIcp = false;  // the joint verification refines every candidate
    c.parenet = settings.parenet.engine;
    c.parenet.verifyWithIcp = false;
    c.parenet.gridPlacements = 1;
    return std::make_unique<AutoEngine>(parenetModel(settings.parenet), c);
  }
  if (name == "parenet") {
    return std::make_unique<ParenetEngine>(parenetModel(settings.parenet), settings.parenet.engine);
  }
  if (name == "fpfh") {
    return std::make_unique<FpfhRansacEngine>(settings.fpfh);
  }
  if (name == "icp") {
    return std::make_unique<IcpEngine>(settings.icp);
  }
  return makeClassicalEngine(name);
}

}  // namespace pare::ui
