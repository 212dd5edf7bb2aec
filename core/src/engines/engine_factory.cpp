#include <pare/engines/engine_factory.hpp>
#include <pare/engines/fpfh_ransac.hpp>
#include <pare/engines/icp.hpp>
#include <pare/error.hpp>

namespace pare {

std::vector<std::string> classicalEngineNames() { return {"fpfh", "icp"}; }

std::unique_ptr<Engine> makeClassicalEngine(const std::string& name) {
  if (name == "fpfh") return std::make_unique<FpfhRansacEngine>();
  if (name == "icp") return std::make_unique<IcpEngine>();
  throw InvalidInput("unknown engine '" + name + "' (known: fpfh, icp)");
}

}  // namespace pare
