#include <pare/engines/option_table.hpp>
#include <pare/error.hpp>
#include <pare/learned/auto_engine.hpp>
#include <pare/learned/engine_catalogue.hpp>
#include <pare/resources.hpp>

namespace pare {

namespace {

using T = OptionType;
using O = OptionSpec;

const OptionTable<ParenetEngineConfig>& parenetTable() {
  using C = ParenetEngineConfig;
  static const OptionTable<C> table = [] {
    OptionTable<C> t;
    const auto none = [](C&, const OptionValue&) {
    };  // read by parenetModel(), not the engine config
    t.custom(
        O::make(
            "weights", "--weights", "Model file", T::File,
            "a model file saved by pare train; empty = the bundled model of the config; 'random' = "
            "untrained seeded weights (speed tests only)")
            .byDefault(std::string()),
        none);
    t.custom(O::make("config", "--config", "Config", T::Choice,
                     "the bundled model to use (unset: either indoor model), the config a weights "
                     "file must have, or that of "
                     "random weights")
                 .oneOf(parenetConfigNames())
                 .byDefault(ParenetConfig{}.name),
             none);
    t.field(O::make("num_threads", "--threads", "Threads", T::Int, "worker threads; 0 = all cores")
                .range(0, 1024),
            &C::numThreads);
    t.field(O::make("voxelize_input", "--no-voxelize", "Voxelise input at the model's voxel",
                    T::Bool, "voxelise each cloud at the model's input voxel unless it already is"),
            &C::voxelizeInput);
    t.field(O::make("reference_knn_order", "--reference-knn", "Exact reference k-NN order (slower)",
                    T::Bool,
                    "build the neighbour tables as the reference does, ties included (O(n^2): "
                    "parity checks)"),
            &C::referenceKnnOrder);
    t.field(O::make("verify_with_icp", "--no-icp", "Verify hypotheses with ICP", T::Bool,
                    "refine the network's pose and its best distinct hypotheses with ICP and keep "
                    "the best fit (off: "
                    "the network's LGR pose, as the paper evaluates it)"),
            &C::verifyWithIcp);
    t.field(
        O::make("verify_starts", "--verify-starts", "Poses verified", T::Int,
                "poses the ICP verification refines: the LGR pose and the best distinct hypotheses")
            .range(1, 10000)
            .needs("verify_with_icp"),
        &C::verifyCandidates);
    t.field(O::make("grid_placements", "--grid-placements", "Grid placements", T::Int,
                    "run the network on this many placements of its voxel grids and keep the pose "
                    "the most pooled "
                    "point matches support; 1 = the reference's grids only; stops once two agree "
                    "and lead every "
                    "other pose by the early-exit margin")
                .range(1, ParenetEngineConfig::kMaxGridPlacements),
            &C::gridPlacements);
    t.field(
        O::make("first_grid_placement", "--first-grid-placement", "First grid placement", T::Int,
                "the placements run start at this one (with 1 placement: that placement alone, to "
                "inspect it)")
            .range(0, ParenetEngineConfig::kMaxGridPlacements - 1),
        &C::firstGridPlacement);
    t.field(O::make("consensus_radius", "--consensus-radius", "Consensus radius", T::Double,
                    "a pooled point match supports a pose when it lands within this distance")
                .in("m")
                .range(1e-4, 10.0),
            &C::consensusRadius);
    t.field(O::make("early_exit_margin", "--early-exit-margin", "Early-exit margin", T::Double,
                    "the consensus stops once two placements agree and their pose has this many "
                    "times the support "
                    "of any clearly different one; 0 runs every placement")
                .range(0.0, 1000.0),
            &C::earlyExitMargin);
    t.custom(O::make("all_placements", "--all-placements", "Run every placement", T::Bool,
                     "no early exit: run all grid placements")
                 .byDefault(false),
             [](C& c, const OptionValue& v) {
               if (optionBool(v)) c.earlyExitMargin = 0.0;
             });
    return t;
  }();
  return table;
}

const OptionTable<AutoEngineConfig>& autoTable() {
  using C = AutoEngineConfig;
  static const OptionTable<C> table = [] {
    OptionTable<C> t;
    t.custom(O::make("grid_placements", "--grid-placements", "Grid placements", T::Int,
                     "PARE-Net's grid placements within auto (its candidates are verified with "
                     "FPFH's anyway)")
                 .range(1, ParenetEngineConfig::kMaxGridPlacements)
                 .byDefault(std::int64_t{C{}.parenet.gridPlacements}),
             [](C& c, const OptionValue& v) {
               c.parenet.gridPlacements = static_cast<int>(optionInt(v));
             });
    t.field(O::make("starts_per_engine", "--auto-starts", "Candidates per engine", T::Int,
                    "distinct candidate poses each engine brings to the joint verification")
                .range(1, 100),
            &C::startsPerEngine);
    t.field(O::make("own_pose_margin", "--auto-own-pose-margin", "Own-pose margin", T::Double,
                    "an engine's own pose keeps the pick against another candidate of that engine "
                    "unless it has more than this many times the support")
                .range(1.0, 10.0),
            &C::ownPoseMargin);
    t.field(O::make("fewest_superpoints", "--auto-fewest-superpoints", "Fewest superpoints", T::Int,
                    "below this many superpoints per cloud (objects) FPFH runs alone")
                .range(1, 100000),
            &C::fewestSuperpoints);
    t.field(O::make("most_superpoints", "--auto-most-superpoints", "Most superpoints", T::Int,
                    "above this many superpoints per cloud (LiDAR sweeps) FPFH runs alone")
                .range(1, 1000000),
            &C::mostSuperpoints);
    return t;
  }();
  return table;
}

std::string text(const OptionValues& values, const std::string& key, const std::string& fallback) {
  const auto it = values.find(key);
  return it != values.end() ? optionText(it->second) : fallback;
}

std::string configName(const OptionValues& values) {
  return text(values, "config", ParenetConfig{}.name);
}

std::filesystem::path resourcesDir(const ModelSource& models) {
  return findResourcesDir(models.sourceResources);
}

AutoEngineConfig autoConfig(const EngineSettings& s) {
  AutoEngineConfig c = autoTable().build(s.of("auto"));
  const int placements = c.parenet.gridPlacements;
  c.fpfh = fpfhConfig(s.of("fpfh"));
  c.fpfh.refineWithIcp = false;  // the joint verification refines every candidate
  c.parenet = parenetEngineConfig(s.of("parenet"));
  c.parenet.verifyWithIcp = false;
  c.parenet.gridPlacements = placements;
  return c;
}

}  // namespace

ParenetEngineConfig parenetEngineConfig(const OptionValues& values) {
  return parenetTable().build(values);
}

std::filesystem::path parenetModelFile(const OptionValues& values,
                                       const std::filesystem::path& sourceResources) {
  const std::string weights = text(values, "weights", "");
  if (weights == "random") return {};
  if (!weights.empty()) return weights;
  const std::string config = configName(values);
  if (auto file = defaultModelFile(config, sourceResources); !file.empty()) return file;
  // Without a config asked for, either indoor model will do: the model file brings its config.
  if (values.count("config") == 0) return defaultIndoorModelFile(sourceResources);
  return {};
}

std::shared_ptr<const ParenetModel> parenetModel(const OptionValues& values,
                                                 const ModelSource& models) {
  const std::string config = configName(values);
  if (text(values, "weights", "") == "random") return makeParenetModel(parenetConfigByName(config));
  const std::filesystem::path file = parenetModelFile(values, models.sourceResources);
  if (file.empty()) {
    const std::filesystem::path resources = resourcesDir(models);
    throw InvalidInput(
        "no PARE-Net model for config " + config + ": " +
        (resources.empty()
             ? std::string("no resources folder found")
             : (resources / "models" / ("parenet-" + config + ".pt")).string() + " is absent") +
        "; give a model file (pare: --weights FILE; workbench: Registration > Engine settings)");
  }
  auto model = models.load(file);
  if (values.count("config") != 0 && modelConfig(*model).name != config) {
    throw InvalidInput(file.string() + ": model is for config " + modelConfig(*model).name +
                       ", not " + config);
  }
  return model;
}

Catalogue engineCatalogue(const ModelSource& models) {
  Catalogue c;
  EngineSpec automatic;
  automatic.name = "auto";
  automatic.title = "Auto (PARE-Net and FPFH)";
  automatic.summary =
      "runs PARE-Net and FPFH + RANSAC and judges all their candidates by one ICP fit check; FPFH "
      "alone for "
      "clouds outside the model's room scale (objects, LiDAR), with a note";
  automatic.uses = {"parenet", "fpfh"};
  automatic.options = autoTable().specs();
  automatic.make = [models](const Catalogue&, const EngineSettings& s) {
    return std::make_unique<AutoEngine>(parenetModel(s.of("parenet"), models), autoConfig(s));
  };
  c.add(std::move(automatic));

  EngineSpec parenet;
  parenet.name = "parenet";
  parenet.title = "PARE-Net";
  parenet.summary =
      "learned global registration (rotation-equivariant network), then an ICP check of its "
      "hypotheses";
  parenet.options = parenetTable().specs();
  parenet.make = [models](const Catalogue&, const EngineSettings& s) {
    return std::make_unique<ParenetEngine>(parenetModel(s.of("parenet"), models),
                                           parenetEngineConfig(s.of("parenet")));
  };
  parenet.problems = [](const OptionValues& v) {
    std::vector<std::string> p;
    const ParenetEngineConfig e = parenetEngineConfig(v);
    if (e.firstGridPlacement + e.gridPlacements > ParenetEngineConfig::kMaxGridPlacements) {
      p.push_back("grid placements " + std::to_string(e.firstGridPlacement) + " to " +
                  std::to_string(e.firstGridPlacement + e.gridPlacements - 1) +
                  " do not exist (0 to " +
                  std::to_string(ParenetEngineConfig::kMaxGridPlacements - 1) + ")");
    }
    return p;
  };
  c.add(std::move(parenet));
  c.add(fpfhEngineSpec());
  c.add(icpEngineSpec());

  const std::filesystem::path resources = models.sourceResources;
  c.setDefaultRule(
      [resources](const EngineSettings& s) {
        const OptionValues& p = s.of("parenet");
        if (p.count("weights") != 0 || p.count("config") != 0) return std::string("auto");
        if (kBundledModelIsDefault && !parenetModelFile(p, resources).empty())
          return std::string("auto");
        return std::string("fpfh");
      },
      kBundledModelIsDefault
          ? "auto when a PARE-Net model is bundled or its weights or config are given, else fpfh"
          : "fpfh; auto when PARE-Net's weights or config are given");
  return c;
}

}  // namespace pare
