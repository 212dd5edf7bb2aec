#include <pare/widgets/engine_settings.hpp>

#include <pare/engines/engine_factory.hpp>

namespace pare::ui {

std::unique_ptr<Engine> makeEngine(const std::string& name, const EngineSettings& settings) {
  if (name == "fpfh") {
    return std::make_unique<FpfhRansacEngine>(settings.fpfh);
  }
  if (name == "icp") {
    return std::make_unique<IcpEngine>(settings.icp);
  }
  return makeClassicalEngine(name);
}

}  // namespace pare::ui
