#include "engine_options.hpp"

#include <pare/engines/fpfh_ransac.hpp>
#include <pare/engines/icp.hpp>
#include <pare/error.hpp>
#include <pare/registration/input_check.hpp>
#include <pare/resources.hpp>
#ifdef PARE_WITH_TORCH
#include <pare/learned/auto_engine.hpp>
#include <pare/learned/parenet.hpp>
#endif

#include <cstdio>

namespace pare::cli {

void addEngineOptions(ArgSpec& spec) {
  for (const char* o : {"--engine", "--voxel", "--seed", "--iterations", "--threads",
                        "--icp-method", "--max-distance", "--weights", "--config", "--verify-starts", "--grid-placements"}) {
    spec.valueOptions.insert(o);
  }
  spec.flags.insert("--no-mutual");
  spec.flags.insert("--no-icp");
  spec.flags.insert("--all-placements");
}

namespace {
/// Defaults of the PARE-Net engine for the help text ("-" in a build without LibTorch).
struct ParenetDefaults {
  std::string verifyStarts = "-";
  std::string gridPlacements = "-";
};

ParenetDefaults parenetDefaults() {
  ParenetDefaults d;
#ifdef PARE_WITH_TORCH
  const ParenetEngineConfig c;
  d.verifyStarts = std::to_string(c.verifyCandidates);
  d.gridPlacements = std::to_string(c.gridPlacements);
#endif
  return d;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

std::string engineOptionsHelp() {
  const FpfhRansacConfig f;
  const IcpConfig i;
  const ParenetDefaults p = parenetDefaults();
  return "engine options:\n"
         "  --engine NAME        auto (parenet and fpfh, their candidates judged by one ICP fit\n"
         "                       check), parenet (learned, global), fpfh (FPFH + RANSAC, global) or\n"
         "                       icp (local, from --init); default " +
         std::string(kBundledModelIsDefault ? "auto when a PARE-Net model is bundled or\n"
                                              "                       given with --weights or --config, else fpfh;\n"
                                              "                       auto runs fpfh alone for clouds outside the\n"
                                              "                       model's room scale (objects, LiDAR; a note\n"
                                              "                       says why)\n"
                                            : "fpfh, auto when --weights or\n"
                                              "                       --config is given\n") +
         "  --weights FILE       parenet: model file (default: the bundled resources/models/\n"
         "                       parenet-3dmatch.pt, else parenet-3dmatch-5cm.pt; with --config,\n"
         "                       parenet-<config>.pt); 'random' = untrained seeded weights (speed\n"
         "                       tests only)\n"
         "  --config NAME        parenet: 3dmatch, 3dmatch-5cm or kitti: the bundled model to use, the\n"
         "                       config a --weights file must have, or that of random weights\n"
         "  --voxel M            voxel size in metres (fpfh default " + number(f.voxelSize) +
         ", icp default " + number(i.voxelSize) + "; without --voxel\n"
         "                       the default adapts to clouds far from room scale, e.g. a 15 cm object\n"
         "                       or a 100 m LiDAR sweep: the chosen voxel is printed as a note)\n"
         "  --seed N             RANSAC seed (default " + std::to_string(f.seed) + ")\n"
         "  --iterations N       RANSAC iterations (default " + std::to_string(f.maxIterations) +
         ") / ICP iterations (default " + std::to_string(i.maxIterations) + ")\n"
         "  --threads N          worker threads (default: all cores)\n"
         "  --no-mutual          fpfh: keep all nearest feature matches, not only mutual ones\n"
         "  --no-icp             fpfh: skip the final ICP polish; parenet: skip the ICP verification\n"
         "                       (keep the network's LGR pose, as the paper evaluates it)\n"
         "  --verify-starts N    parenet: poses the ICP verification refines, the LGR pose and the\n"
         "                       best distinct hypotheses (default " + p.verifyStarts + ")\n"
         "  --grid-placements K  parenet: run the network on K placements of its voxel grids (1-8) and\n"
         "                       keep the pose the most pooled point matches support; 1 = the\n"
         "                       reference's grids only (default " + p.gridPlacements + "; costs up to K runs:\n"
         "                       it stops once two placements agree and lead every other pose 2:1)\n"
         "  --all-placements     parenet: run all K placements, no early stop\n"
         "  --icp-method M       point-to-point | point-to-plane | gicp (default " +
         toString(i.method) + ")\n"
         "  --max-distance M     icp: max correspondence distance (default " +
         number(i.maxCorrespondenceDistance) + ", scaled with an adapted voxel)\n";
}

namespace {

FpfhRansacConfig fpfhConfig(const Args& args) {
  FpfhRansacConfig c;
  if (auto v = args.number("--voxel")) c.voxelSize = *v;
  c.adaptVoxel = !args.value("--voxel");  // the default is a 3DMatch-scale preference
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
  c.adaptVoxel = !args.value("--voxel");
  c.distanceFixed = args.value("--max-distance").has_value();
  return c;
}

#ifdef PARE_WITH_TORCH
ParenetEngineConfig parenetEngineConfig(const Args& args) {
  ParenetEngineConfig c;
  if (auto v = args.integer("--threads")) c.numThreads = static_cast<int>(*v);
  if (args.flag("--no-icp")) c.verifyWithIcp = false;
  if (auto v = args.integer("--verify-starts")) {
    if (*v < 1 || *v > 10000) throw UsageError{"--verify-starts must be between 1 and 10000"};
    c.verifyCandidates = static_cast<int>(*v);
  }
  if (auto v = args.integer("--grid-placements")) {
    if (*v < 1 || *v > ParenetEngineConfig::kMaxGridPlacements) {
      throw UsageError{"--grid-placements must be between 1 and " + std::to_string(ParenetEngineConfig::kMaxGridPlacements)};
    }
    c.gridPlacements = static_cast<int>(*v);
  }
  if (args.flag("--all-placements")) c.earlyExitMargin = 0.0;
  return c;
}

/// The auto engine: FPFH's and PARE-Net's options as given, except the engines' own final
/// refinements (the joint verification refines) and one grid placement unless one is asked for.
AutoEngineConfig autoConfig(const Args& args) {
  AutoEngineConfig c;
  c.fpfh = fpfhConfig(args);
  c.fpfh.refineWithIcp = false;
  c.parenet = parenetEngineConfig(args);
  c.parenet.verifyWithIcp = false;
  if (!args.integer("--grid-placements")) c.parenet.gridPlacements = 1;
  return c;
}

/// The model file --weights and --config name: --weights; else the bundled model of --config;
/// else (neither given) the bundled indoor model. Empty when that is not bundled.
std::filesystem::path modelFile(const Args& args) {
  if (auto weights = args.value("--weights")) return *weights;
  if (auto config = args.value("--config")) return defaultModelFile(*config, PARE_SOURCE_RESOURCES_DIR);
  return defaultIndoorModelFile(PARE_SOURCE_RESOURCES_DIR);
}

std::shared_ptr<const ParenetModel> parenetModel(const Args& args) {
  const auto configOption = args.value("--config");
  const std::string configName = configOption.value_or("3dmatch");
  const ParenetConfig config = parenetConfigByName(configName);
  if (args.value("--weights") == std::optional<std::string>("random")) {
    std::fprintf(stderr, "pare: warning: PARE-Net with untrained random weights (speed tests only)\n");
    return makeParenetModel(config);
  }
  const std::filesystem::path file = modelFile(args);
  if (file.empty()) {
    throw UsageError{configOption ? "no PARE-Net weights for config " + configName + ": resources/models/parenet-" +
                                        configName + ".pt is absent; pass --weights FILE"
                                  : std::string("no PARE-Net model is bundled (resources/models/parenet-3dmatch.pt or "
                                                "parenet-3dmatch-5cm.pt); pass --weights FILE")};
  }
  auto model = loadParenetModel(file);
  if (configOption && modelConfig(*model).name != configName) {
    throw UsageError{file.string() + ": model is for config " + modelConfig(*model).name + ", not " + configName};
  }
  return model;  // its results name the model file in a note
}
#endif

/// Without --engine: auto when a PARE-Net option (--weights, --config) is given, or when a model
/// is bundled and kBundledModelIsDefault; else FPFH.
std::string defaultEngineName([[maybe_unused]] const Args& args) {
#ifdef PARE_WITH_TORCH
  if (args.value("--weights") || args.value("--config")) return "auto";
  if (kBundledModelIsDefault && !defaultIndoorModelFile(PARE_SOURCE_RESOURCES_DIR).empty()) return "auto";
#endif
  return "fpfh";
}

}  // namespace

std::string engineName(const Args& args) { return args.value("--engine").value_or(defaultEngineName(args)); }

std::string engineLabel(const Args& args) {
  std::string name = engineName(args);
#ifdef PARE_WITH_TORCH
  if (name == "parenet" || name == "auto") {
    const std::filesystem::path file = modelFile(args);
    name += file == "random" ? " (untrained random weights)" : " (model " + file.string() + ")";
  }
#endif
  return name;
}

std::unique_ptr<Engine> makeEngine(const Args& args) {
  const std::string name = engineName(args);
  if (const auto t = args.integer("--threads"); t && (*t < 1 || *t > 1024)) {
    throw UsageError{"--threads must be between 1 and 1024"};
  }
  try {
    // Every engine option is parsed, whichever engine runs: a malformed value is an error even
    // where the option does not apply (e.g. `--voxel abc` with the default PARE-Net).
    (void)fpfhConfig(args);
    (void)icpConfig(args);
#ifdef PARE_WITH_TORCH
    const ParenetEngineConfig parenet = parenetEngineConfig(args);
    if (name == "parenet") return std::make_unique<ParenetEngine>(parenetModel(args), parenet);
    if (name == "auto") return std::make_unique<AutoEngine>(parenetModel(args), autoConfig(args));
#endif
    if (name == "fpfh") return std::make_unique<FpfhRansacEngine>(fpfhConfig(args));
    if (name == "icp") return std::make_unique<IcpEngine>(icpConfig(args));
  } catch (const InvalidInput& e) {
    throw UsageError{e.what()};
  }
  throw UsageError{"unknown engine '" + name + "' (known: auto, parenet, fpfh, icp)"};
}

}  // namespace pare::cli
