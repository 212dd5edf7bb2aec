#pragma once
/// @file pair_list.hpp
/// @brief The one reader of "a list of pairs" that `pare eval`, `pare bench` and the workbench
///        accept: a pairs file, or a 3DMatch-style benchmark folder (or its gt.log).

#include <pare/eval/threedmatch.hpp>
#include <pare/io/pairs_file.hpp>

#include <filesystem>
#include <vector>

namespace pare::eval {

struct PairList {
  std::vector<io::PairEntry> pairs;
  std::vector<BenchmarkScene>
      scenes;       ///< the benchmark's scenes (gt.info included); empty for a pairs file
  int missing = 0;  ///< benchmark pairs skipped because a fragment was not found
};

/// @brief Reads @p path: a folder, or a file named gt.log, is a benchmark (readBenchmark() of the
///        folder, pairs from benchmarkPairs() with fragments beside gt.log or under
///        @p fragmentsRoot); anything else is a pairs file (io::readPairsFile()).
/// @throws IoError naming @p path when it cannot be read or lists no usable pair (a benchmark
///         whose fragments are all missing says how many).
[[nodiscard]] PairList readPairList(const std::filesystem::path& path,
                                    const std::filesystem::path& fragmentsRoot = {});

}  // namespace pare::eval
