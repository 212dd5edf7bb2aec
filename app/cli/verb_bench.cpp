// pare bench: per-stage time and peak RSS per pair for one or more engines in one run.
#include "args.hpp"
#include "engine_options.hpp"
#include "verbs.hpp"

#include <pare/error.hpp>
#include <pare/eval/threedmatch.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace pare::cli {
namespace {

const char* kHelp =
    "usage: pare bench PAIRS... [--engine parenet,fpfh] [--repeat N] [engine options]\n"
    "Runs each engine on every pair of the given pairs files (or 3DMatch folders, or SRC TGT cloud\n"
    "pairs given as 'SRC:TGT') and prints per-stage wall time and the peak resident memory of the\n"
    "process during that run (Linux VmHWM, reset before each run).\n\n";

/// Resets the peak-RSS counter of this process (Linux >= 4.0); false when unsupported.
bool resetPeakRss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return static_cast<bool>(f);
}

/// Peak resident set size in MB (VmHWM), or -1.
double peakRssMb() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1.0;
}

std::vector<io::PairEntry> collectPairs(const std::vector<std::string>& inputs) {
  std::vector<io::PairEntry> pairs;
  for (const auto& in : inputs) {
    if (const auto colon = in.find(':'); colon != std::string::npos && !std::filesystem::exists(in)) {
      io::PairEntry e;
      e.source = in.substr(0, colon);
      e.target = in.substr(colon + 1);
      e.hasGroundTruth = false;
      pairs.push_back(e);
    } else if (std::filesystem::is_directory(in)) {
      const auto more = eval::benchmarkPairs(eval::readBenchmark(in), {});
      pairs.insert(pairs.end(), more.begin(), more.end());
    } else {
      const auto more = io::readPairsFile(in);
      pairs.insert(pairs.end(), more.begin(), more.end());
    }
  }
  return pairs;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int runBench(const std::vector<std::string>& argv) {
  ArgSpec spec{{"--repeat"}, {"--help"}};
  addEngineOptions(spec);
  const Args args(argv, spec);
  if (args.flag("--help")) {
    std::cout << kHelp << engineOptionsHelp();
    return 0;
  }
  if (args.positional().empty()) throw UsageError{"bench needs at least one pairs file (see pare bench --help)"};
  const auto pairs = collectPairs(args.positional());
  const std::vector<std::string> names = io::pairNames(pairs);
  const auto repeat = static_cast<int>(args.integer("--repeat").value_or(1));
  const bool rssOk = resetPeakRss();
  for (const auto& engineName : split(args.value("--engine", "parenet,fpfh"), ',')) {
    std::vector<std::string> engineArgv = argv;
    engineArgv.push_back("--engine=" + engineName);
    const auto engine = makeEngine(Args(engineArgv, spec));
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const io::PairEntry& pair = pairs[i];
      const auto src = std::make_shared<PointCloud>(io::readCloud(pair.source));
      const auto tgt = std::make_shared<PointCloud>(io::readCloud(pair.target));
      for (int r = 0; r < repeat; ++r) {
        resetPeakRss();
        const RegistrationResult res = engine->run({src, tgt, Eigen::Isometry3d::Identity()});
        std::printf("%-8s %-34s run %d  total %7.3f s  peak RSS %s MB  status %s\n", engine->name().c_str(),
                    names[i].c_str(), r + 1, res.totalSeconds(),
                    rssOk ? std::to_string(static_cast<long>(peakRssMb())).c_str() : "n/a", toString(res.status));
        for (const auto& t : res.timings) std::printf("           %-24s %7.3f s\n", t.stage.c_str(), t.seconds);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace pare::cli
