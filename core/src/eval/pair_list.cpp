#include <pare/error.hpp>
#include <pare/eval/pair_list.hpp>

#include <string>
#include <system_error>

namespace pare::eval {

PairList readPairList(const std::filesystem::path& path,
                      const std::filesystem::path& fragmentsRoot) {
  PairList out;
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(path, ec);
  if (folder || path.filename() == "gt.log") {
    const std::filesystem::path dir = folder ? path : path.parent_path();
    out.scenes = readBenchmark(dir);
    out.pairs = benchmarkPairs(out.scenes, fragmentsRoot, &out.missing);
    if (out.pairs.empty()) {
      throw IoError(
          dir, "no pair has its fragments (cloud_bin_N.*) beside gt.log" +
                   std::string(fragmentsRoot.empty() ? "" : " or under " + fragmentsRoot.string()) +
                   " (" + std::to_string(out.missing) + " missing)");
    }
    return out;
  }
  out.pairs = io::readPairsFile(path);
  if (out.pairs.empty()) throw IoError(path, "no pairs in the file (only comments or blank lines)");
  return out;
}

}  // namespace pare::eval
