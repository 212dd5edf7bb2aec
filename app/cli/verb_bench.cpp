// pare bench: per-stage time and peak RSS per pair for one or more engines in one run.
#include <pare/engines/fpfh_ransac.hpp>
#include <pare/error.hpp>
#include <pare/eval/pair_list.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/resources.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "args.hpp"
#include "engine_options.hpp"
#include "verbs.hpp"

namespace pare::cli {
namespace {

const char* kHelp =
    "usage: pare bench PAIRS... [--engine auto,fpfh] [--repeat N] [--no-baseline] [--cancel-after "
    "S]\n"
    "                  [engine options]\n"
    "Runs each engine (default: the default engine) on every pair of the given pairs files (or\n"
    "3DMatch folders, or SRC TGT cloud pairs given as 'SRC:TGT') and prints per-stage wall time "
    "and\n"
    "the peak resident memory of the process during that run (Linux VmHWM, reset before each "
    "run).\n"
    "Then, per pair, the time of Open3D's FPFH + RANSAC on the same files in the same run (the\n"
    "resources/bench/open3d_fpfh_ransac.py recipe at the FPFH voxel; needs the Debian package\n"
    "python3-open3d, else a line says it is absent) and each engine's time as a multiple of it.\n\n"
    "  --no-baseline        skip the Open3D baseline\n"
    "  --cancel-after S     ask each run to cancel S seconds after it starts (as the workbench's\n"
    "                       Cancel and Ctrl-C do) and print how long it took to stop\n\n";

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
    if (const auto colon = in.find(':');
        colon != std::string::npos && !std::filesystem::exists(in)) {
      io::PairEntry e;
      e.source = in.substr(0, colon);
      e.target = in.substr(colon + 1);
      e.hasGroundTruth = false;
      pairs.push_back(e);
    } else {
      const auto more = eval::readPairList(in).pairs;
      pairs.insert(pairs.end(), more.begin(), more.end());
    }
  }
  return pairs;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The Python with Debian's python3-open3d: $PARE_PYTHON, else /usr/bin/python3 (a python3 first
/// on PATH, e.g. pyenv's, usually lacks the system packages).
std::string baselinePython() {
  const char* p = std::getenv("PARE_PYTHON");
  return p && *p ? p : "/usr/bin/python3";
}

std::string shellQuoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Runs @p command and returns its standard output; empty when it fails.
std::string captured(const std::string& command) {
  std::string out;
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  return pclose(pipe) == 0 ? out : std::string();
}

/// Open3D's FPFH + RANSAC time on one pair [s], or a negative value when it could not run.
double open3dSeconds(const std::filesystem::path& script, const io::PairEntry& pair, double voxel) {
  const std::string out =
      captured(shellQuoted(baselinePython()) + " " + shellQuoted(script.string()) + " " +
               shellQuoted(pair.source.string()) + " " + shellQuoted(pair.target.string()) + " " +
               std::to_string(voxel));
  double seconds = -1.0;
  if (std::sscanf(out.c_str(), "seconds %lf", &seconds) != 1) return -1.0;
  return seconds;
}

bool open3dReadable(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  return ext == ".npy" || ext == ".ply" || ext == ".pcd";
}

using Clock = std::chrono::steady_clock;

}  // namespace

int runBench(const std::vector<std::string>& argv) {
  ArgSpec spec{{"--repeat", "--cancel-after"}, {"--help", "--no-baseline"}};
  addEngineOptions(spec);
  const Args args(argv, spec);
  if (args.flag("--help")) {
    std::cout << kHelp << engineOptionsHelp();
    return 0;
  }
  if (args.positional().empty())
    throw UsageError{"bench needs at least one pairs file (see pare bench --help)"};
  const auto pairs = collectPairs(args.positional());
  const std::vector<std::string> names = io::pairNames(pairs);
  const auto repeat = static_cast<int>(args.integer("--repeat").value_or(1));
  if (repeat < 1) throw UsageError{"--repeat needs a count >= 1"};
  const std::optional<double> cancelAfter = args.number("--cancel-after");
  if (cancelAfter && !(*cancelAfter >= 0.0)) throw UsageError{"--cancel-after needs seconds >= 0"};
  const bool rssOk = resetPeakRss();
  // Median engine time per engine and pair, for the comparison with the baseline.
  std::vector<std::pair<std::string, std::vector<double>>> engineSeconds;
  const std::optional<std::string> engineList =
      args.value("--engine");  // a comma list: not one name
  for (const auto& name : split(engineList ? *engineList : engineName(args), ',')) {
    std::vector<std::string> engineArgv = argv;
    engineArgv.push_back("--engine=" + name);
    const auto engine = makeEngine(Args(engineArgv, spec));
    engineSeconds.push_back({engine->name(), {}});
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const io::PairEntry& pair = pairs[i];
      const auto src = std::make_shared<PointCloud>(io::readCloud(pair.source));
      const auto tgt = std::make_shared<PointCloud>(io::readCloud(pair.target));
      std::vector<double> seconds;
      for (int r = 0; r < repeat; ++r) {
        resetPeakRss();
        const auto start = Clock::now();
        const auto elapsed = [&] {
          return std::chrono::duration<double>(Clock::now() - start).count();
        };
        ProgressFn progress;
        std::string lastStage,
            cancelSeenIn;  // the stage running when the cancel was asked, and where it was seen
        if (cancelAfter) {
          progress = [&](float, const std::string& stage) {
            if (elapsed() < *cancelAfter) {
              lastStage = stage;
              return true;
            }
            if (cancelSeenIn.empty()) cancelSeenIn = stage;
            return false;
          };
        }
        const RegistrationResult res =
            engine->run({src, tgt, Eigen::Isometry3d::Identity()}, progress);
        const double wall = elapsed();
        seconds.push_back(res.totalSeconds());
        std::printf("%-8s %-34s run %d  total %7.3f s  peak RSS %s MB  status %s\n",
                    engine->name().c_str(), names[i].c_str(), r + 1, res.totalSeconds(),
                    rssOk ? std::to_string(static_cast<long>(peakRssMb())).c_str() : "n/a",
                    toString(res.status));
        for (const auto& t : res.timings)
          std::printf("           %-24s %7.3f s\n", t.stage.c_str(), t.seconds);
        if (cancelAfter && wall > *cancelAfter) {
          std::printf(
              "           cancel asked at %.3f s (after stage '%s'), seen in '%s', run returned "
              "%.3f s later "
              "(%s)\n",
              *cancelAfter, lastStage.c_str(), cancelSeenIn.c_str(), wall - *cancelAfter,
              toString(res.status));
        }
        std::fflush(stdout);
      }
      std::sort(seconds.begin(), seconds.end());
      engineSeconds.back().second.push_back(seconds[seconds.size() / 2]);
    }
  }
  if (args.flag("--no-baseline") || cancelAfter) return 0;
  const std::filesystem::path script =
      findResourcesDir(PARE_SOURCE_RESOURCES_DIR) / "bench" / "open3d_fpfh_ransac.py";
  if (!std::filesystem::exists(script) ||
      captured(shellQuoted(baselinePython()) + " -c 'import open3d; print(1)'").empty()) {
    std::printf("open3d   baseline not run: %s\n",
                std::filesystem::exists(script)
                    ? ("no Open3D for " + baselinePython() +
                       " (Debian: apt install python3-open3d; or set PARE_PYTHON)")
                          .c_str()
                    : ("no " + script.string()).c_str());
    return 0;
  }
  const double voxel =
      optionDouble(engineCatalogue().value(engineSettings(args), "fpfh", "voxel_size"));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!open3dReadable(pairs[i].source) || !open3dReadable(pairs[i].target)) {
      std::printf("open3d   %-34s not run: Open3D reads .npy, .ply and .pcd here\n",
                  names[i].c_str());
      continue;
    }
    std::vector<double> seconds;
    for (int r = 0; r < repeat; ++r) {
      const double s = open3dSeconds(script, pairs[i], voxel);
      if (s >= 0.0) seconds.push_back(s);
    }
    if (seconds.empty()) {
      std::printf("open3d   %-34s failed (run %s by hand to see why)\n", names[i].c_str(),
                  script.c_str());
      continue;
    }
    std::sort(seconds.begin(), seconds.end());
    const double median = seconds[seconds.size() / 2];
    std::printf("open3d   %-34s FPFH + RANSAC (voxel %g m) median %7.3f s over %zu runs;",
                names[i].c_str(), voxel, median, seconds.size());
    for (const auto& [engine, perPair] : engineSeconds)
      std::printf("  %s %.2fx", engine.c_str(), perPair[i] / median);
    std::printf("\n");
  }
  return 0;
}

}  // namespace pare::cli
