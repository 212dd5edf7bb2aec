// pare: the command-line front end of PARE Workbench. Wiring only: verbs live in verb_*.cpp.
#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>

#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "args.hpp"
#include "verbs.hpp"

namespace {

const char* kUsage =
    "usage: pare <verb> [options]   (pare <verb> --help for details)\n\n"
    "verbs:\n"
    "  register SRC TGT   align one pair of clouds\n"
    "  eval PAIRS|DIR     evaluate an engine over a pairs file or a 3DMatch benchmark folder\n"
    "  bench PAIRS...     per-stage time and peak memory of engines on pairs\n"
    "  engines            the engines and all their options (--json for tools)\n"
    "  model-info         PARE-Net parameter counts per module\n"
    "  convert-weights    reference (official) PARE-Net weights -> our model file\n"
    "  sim                synthetic training pairs with exact ground truth (ScanSim)\n"
    "  train              train PARE-Net (resumable; validation on real pairs)\n\n"
    "Clouds: .ply .pcd .xyz/.txt/.csv .npy .bin (KITTI), in metres. Transforms: 4x4 text,\n"
    ".json, .npy; T_target_source maps source points into the target frame.\n";

int dispatch(const std::string& verb, const std::vector<std::string>& rest) {
  if (verb == "register") return pare::cli::runRegister(rest);
  if (verb == "eval") return pare::cli::runEval(rest);
  if (verb == "bench") return pare::cli::runBench(rest);
  if (verb == "engines") return pare::cli::runEngines(rest);
  if (verb == "sim") return pare::cli::runSim(rest);
#ifdef PARE_WITH_TORCH
  if (verb == "model-info") return pare::cli::runModelInfo(rest);
  if (verb == "convert-weights") return pare::cli::runConvertWeights(rest);
  if (verb == "train") return pare::cli::runTrain(rest);
#endif
  throw pare::cli::UsageError{"unknown verb '" + verb + "' (see pare --help)"};
}

/// The first line of @p text: some libraries' messages (torch's) carry a C++ backtrace.
std::string firstLine(std::string text) {
  if (const auto newline = text.find('\n'); newline != std::string::npos) text.resize(newline);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::vector<std::string> rest(argv + 2, argv + argc);
  pare::io::removeTemporariesOnSignal();
  try {
    return dispatch(argv[1], rest);
  } catch (const pare::cli::UsageError& e) {
    std::fprintf(stderr, "pare: error: %s\n", e.message.c_str());
  } catch (const pare::Error& e) {
    std::fprintf(stderr, "pare: error: %s\n", firstLine(e.what()).c_str());
  } catch (const std::bad_alloc&) {
    std::fprintf(
        stderr,
        "pare: error: out of memory (the data need more memory than this process may use)\n");
  } catch (const std::exception& e) {
    const std::string what = firstLine(e.what());
    // torch's allocator reports running out of memory as a plain error.
    if (what.find("can't allocate memory") != std::string::npos ||
        what.find("not enough memory") != std::string::npos) {
      std::fprintf(stderr, "pare: error: out of memory: %s\n", what.c_str());
    } else {
      std::fprintf(stderr, "pare: internal error: %s\n", what.c_str());
    }
  }
  return 2;
}
