#include "engine_options.hpp"

#include <pare/engines/fpfh_ransac.hpp>
#include <pare/engines/icp.hpp>
#include <pare/error.hpp>

namespace pare::cli {

void addEngineOptions(ArgSpec& spec) {
  for (const char* o : {"--engine", "--voxel", "--seed", "--iterations", "--threads",
                        "--icp-method", "--max-distance"}) {
    spec.valueOptions.insert(o);
  }
  spec.flags.insert("--no-mutual");
  spec.flags.insert("--no-icp");
}

std::string engineOptionsHelp() {
  const FpfhRansacConfig f;
  const IcpConfig i;
  return "engine options:\n"
         "  --engine NAME        fpfh (FPFH + RANSAC, global) or icp (local, from --init)\n"
         "  --voxel M            voxel size in metres (fpfh default " + std::to_string(f.voxelSize) +
         ", icp default " + std::to_string(i.voxelSize) + ")\n"
         "  --seed N             RANSAC seed (default " + std::to_string(f.seed) + ")\n"
         "  --iterations N       RANSAC iterations (default " + std::to_string(f.maxIterations) +
         ") / ICP iterations (default " + std::to_string(i.maxIterations) + ")\n"
         "  --threads N          worker threads (default: all cores)\n"
         "  --no-mutual          fpfh: keep all nearest feature matches, not only mutual ones\n"
         "  --no-icp             fpfh: skip the final ICP polish\n"
         "  --icp-method M       point-to-point | point-to-plane | gicp (default " +
         toString(i.method) + ")\n"
         "  --max-distance M     icp: max correspondence distance (default " +
         std::to_string(i.maxCorrespondenceDistance) + ")\n";
}

namespace {

FpfhRansacConfig fpfhConfig(const Args& args) {
  FpfhRansacConfig c;
  if (auto v = args.number("--voxel")) c.voxelSize = *v;
  if (auto v = args.integer("--seed")) c.seed = static_cast<std::uint64_t>(*v);
  if (auto v = args.integer("--iterations")) c.maxIterations = static_cast<int>(*v);
  if (auto v = args.integer("--threads")) c.numThreads = static_cast<int>(*v);
  if (args.flag("--no-mutual")) c.mutualFilter = false;
  if (args.flag("--no-icp")) c.refineWithIcp = false;
  return c;
}

IcpConfig icpConfig(const Args& args) {
  IcpConfig c;
  if (auto v = args.number("--voxel")) c.voxelSize = *v;
  if (auto v = args.integer("--iterations")) c.maxIterations = static_cast<int>(*v);
  if (auto v = args.integer("--threads")) c.numThreads = static_cast<int>(*v);
  if (auto v = args.value("--icp-method")) c.method = icpMethodFromString(*v);
  if (auto v = args.number("--max-distance")) c.maxCorrespondenceDistance = *v;
  return c;
}

}  // namespace

std::unique_ptr<Engine> makeEngine(const Args& args) {
  const std::string name = args.value("--engine", "fpfh");
  try {
    if (name == "fpfh") return std::make_unique<FpfhRansacEngine>(fpfhConfig(args));
    if (name == "icp") return std::make_unique<IcpEngine>(icpConfig(args));
  } catch (const InvalidInput& e) {
    throw UsageError{e.what()};
  }
  throw UsageError{"unknown engine '" + name + "' (known: fpfh, icp)"};
}

}  // namespace pare::cli
