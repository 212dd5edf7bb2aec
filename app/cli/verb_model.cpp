// pare model-info / pare convert-weights: inspect and convert PARE-Net weights.
#ifdef PARE_WITH_TORCH
#include <pare/learned/parenet.hpp>

#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "verbs.hpp"

namespace pare::cli {
namespace {

const char* kInfoHelp =
    "usage: pare model-info [--config 3dmatch|3dmatch-5cm|3dmatch-5cm-dense|kitti] [--weights "
    "FILE]\n"
    "Prints the PARE-Net parameter count per module and the total (3,839,984 for 3dmatch,\n"
    "2,078,128 for kitti), and the config stored in FILE when given.\n";

const char* kConvertHelp =
    "usage: pare convert-weights SOURCE --out FILE [--config "
    "3dmatch|3dmatch-5cm|3dmatch-5cm-dense|kitti]\n"
    "Converts weights in the reference implementation's state-dict naming into our model format.\n"
    "SOURCE: a PyTorch checkpoint of the official code (.pth / .pth.tar: a state dict, or a dict\n"
    "holding it under 'model'), or a folder of <key>.npy files (optionally with "
    "weights/index.json,\n"
    "the parity fixtures' layout). Every key and shape is checked against the config.\n"
    "SOURCE may also be one of our model files of an older format version: it is re-saved in the\n"
    "current one (with a checksum), its weights and configuration unchanged (--config is "
    "ignored).\n";

}  // namespace

int runModelInfo(const std::vector<std::string>& argv) {
  const Args args(argv, {{"--config", "--weights"}, {"--help"}});
  if (args.flag("--help")) {
    std::cout << kInfoHelp;
    return 0;
  }
  const auto model = args.value("--weights")
                         ? loadParenetModel(*args.value("--weights"))
                         : makeParenetModel(parenetConfigByName(args.value("--config", "3dmatch")));
  const ParenetConfig& c = modelConfig(*model);
  std::printf(
      "PARE-Net config %s: input voxel %.4g m, ratio %.3g, output dim %d, transformer %d/%d\n",
      c.name.c_str(), c.initVoxelSize, c.voxelRatio, c.outputDim, c.transformerHiddenDim,
      c.transformerOutputDim);
  for (const auto& m : parameterCounts(*model))
    std::printf("  %-48s %10lld\n", m.module.c_str(), static_cast<long long>(m.count));
  const auto total = totalParameterCount(*model);
  std::printf("total parameters: %lld (%.2f M, %.1f MB as float32)\n",
              static_cast<long long>(total), static_cast<double>(total) / 1e6,
              static_cast<double>(total) * 4.0 / 1e6);
  return 0;
}

int runConvertWeights(const std::vector<std::string>& argv) {
  const Args args(argv, {{"--config", "--out"}, {"--help"}});
  if (args.flag("--help")) {
    std::cout << kConvertHelp;
    return 0;
  }
  if (args.positional().size() != 1 || !args.value("--out")) {
    throw UsageError{
        "convert-weights needs SOURCE and --out FILE (see pare convert-weights --help)"};
  }
  const std::filesystem::path source = args.positional()[0];
  std::shared_ptr<ParenetModel> model;
  if (isParenetModelFile(source)) {
    model = loadParenetModel(source);
  } else {
    model = importReferenceWeights(source, parenetConfigByName(args.value("--config", "3dmatch")));
  }
  saveParenetModel(*model, *args.value("--out"));
  std::printf("wrote %s: config %s, %lld parameters\n", args.value("--out")->c_str(),
              modelConfig(*model).name.c_str(),
              static_cast<long long>(totalParameterCount(*model)));
  return 0;
}

}  // namespace pare::cli
#endif  // PARE_WITH_TORCH
