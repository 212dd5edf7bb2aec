// The trainer's resumable state: start, resume, checkpoints.
#include "trainer_checkpoints.hpp"

#include <pare/error.hpp>

#include <torch/serialize.h>

#include <sstream>
#include <system_error>

#include "trainer_steps.hpp"  // copyParameters

namespace pare::trainer_detail {

namespace fs = std::filesystem;

namespace {

/// The model a run starts from with --init: the file's own model when it was trained with this
/// configuration, else a model of this configuration given the file's weights, which works between
/// configurations of one network that differ only in lengths (e.g. 3dmatch from 3dmatch-5cm).
/// Every parameter and buffer must then match by name and shape.
std::shared_ptr<ParenetModel> initialModel(const fs::path& file, const ParenetConfig& netConfig,
                                           const std::function<void(const std::string&)>& message) {
  std::shared_ptr<ParenetModel> loaded = loadParenetModel(file);
  const ParenetConfig& own = loaded->net->config;
  if (own.name == netConfig.name && own.outputDim == netConfig.outputDim &&
      own.initVoxelSize == netConfig.initVoxelSize) {
    return loaded;
  }
  std::shared_ptr<ParenetModel> model = makeParenetModel(netConfig, 0);
  const auto check = [&](const torch::OrderedDict<std::string, torch::Tensor>& to,
                         const torch::OrderedDict<std::string, torch::Tensor>& from,
                         const char* what) {
    const auto shape = [](const torch::Tensor& t) { return c10::str(t.sizes()); };
    if (to.size() != from.size()) {
      throw InvalidInput(file.string() + ": trained as '" + own.name + "', whose network has " +
                         std::to_string(from.size()) + " " + what + "s; '" + netConfig.name +
                         "' has " + std::to_string(to.size()));
    }
    for (const auto& item : from) {
      const torch::Tensor* t = to.find(item.key());
      if (t == nullptr || !t->sizes().equals(item.value().sizes())) {
        throw InvalidInput(
            file.string() + ": trained as '" + own.name + "', whose " + what + " " + item.key() +
            " " + shape(item.value()) + " does not fit the '" + netConfig.name + "' network" +
            (t == nullptr ? std::string(" (no such ") + what + ")" : " (" + shape(*t) + ")"));
      }
    }
  };
  check(model->net->named_parameters(true), loaded->net->named_parameters(true), "parameter");
  check(model->net->named_buffers(true), loaded->net->named_buffers(true), "buffer");
  copyParameters(*model, *loaded);
  message("starting the '" + netConfig.name + "' network (input voxel " +
          c10::str(netConfig.initVoxelSize) + " m) from the weights of " +
          file.filename().string() + ", trained as '" + own.name + "' (input voxel " +
          c10::str(own.initVoxelSize) + " m)");
  return model;
}

}  // namespace

TrainingState::TrainingState(const TrainerConfig& config, const ParenetConfig& netConfig,
                             const RunLog& log, const Say& say)
    : model(config.initWeights.empty() ? makeParenetModel(netConfig, config.seed)
                                       : initialModel(config.initWeights, netConfig, say)),
      optimizer(model->net->parameters(),
                torch::optim::AdamOptions(config.learningRate).weight_decay(config.weightDecay)),
      rng(config.seed),
      outDir_(config.outDir),
      say_(say) {
  state.config = config.configName;
  if (RunState saved; readState(config.outDir, saved)) {
    if (saved.config != config.configName) {
      throw InvalidInput((config.outDir / "checkpoint.state").string() +
                         ": run was trained with config '" + saved.config + "'");
    }
    const auto loaded = loadParenetModel(modelFile(config.outDir, saved.iteration));
    copyParameters(*model, *loaded);
    torch::serialize::InputArchive archive;
    try {
      archive.load_from(optimFile(config.outDir, saved.iteration).string());
      optimizer.load(archive);
    } catch (const c10::Error& e) {
      throw IoError(optimFile(config.outDir, saved.iteration), "corrupt optimizer state");
    }
    std::istringstream(saved.rng) >> rng;
    state = saved;
    log.truncate(state.iteration);
    say("resumed from iteration " + std::to_string(state.iteration) + " in " +
        config.outDir.string());
  }
  if (config.emaDecay > 0.0) {
    average = makeParenetModel(netConfig, config.seed);
    const fs::path saved = emaFile(config.outDir, state.iteration);
    if (state.iteration > 0 && fs::exists(saved)) {
      copyParameters(*average, *loadParenetModel(saved));
    } else {
      copyParameters(*average, *model);
      if (state.iteration > 0)
        say("weight average (ema) starts from the weights of iteration " +
            std::to_string(state.iteration));
    }
  }
}

void TrainingState::saveCheckpoint(long it) {
  const long previous = state.iteration;
  saveParenetModel(*model, modelFile(outDir_, it));
  torch::serialize::OutputArchive archive;
  optimizer.save(archive);
  const fs::path optim = optimFile(outDir_, it), tmp = optim.string() + ".tmp";
  archive.save_to(tmp.string());
  fs::rename(tmp, optim);
  if (average) saveParenetModel(*average, emaFile(outDir_, it));
  std::ostringstream r;
  r << rng;
  state.rng = r.str();
  state.iteration = it;
  writeState(outDir_, state);
  if (previous > 0 && previous != it) {
    std::error_code ec;
    fs::remove(modelFile(outDir_, previous), ec);
    fs::remove(optimFile(outDir_, previous), ec);
    fs::remove(emaFile(outDir_, previous), ec);
  }
  say_("checkpoint at iteration " + std::to_string(it));
}

void TrainingState::saveFinal() const {
  saveParenetModel(*model, outDir_ / "last.pt");
  if (average) saveParenetModel(*average, outDir_ / "ema.pt");
}

}  // namespace pare::trainer_detail
