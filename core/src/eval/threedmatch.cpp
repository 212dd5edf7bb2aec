#include <pare/error.hpp>
#include <pare/eval/threedmatch.hpp>
#include <pare/io/transform_io.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string_view>

#include "io/text_input.hpp"

namespace pare::eval {

namespace fs = std::filesystem;
namespace detail = io::detail;

namespace {

/// Reads the content lines (not blank, not `#`) of a benchmark text file as fields separated by
/// spaces, tabs or commas; every problem becomes an IoError naming the file and line.
class RecordReader {
public:
  explicit RecordReader(const fs::path& file)
      : file_(file), text_(detail::readFileBytes(file)), lines_(text_) {}
  RecordReader(const RecordReader&) = delete;  // lines_ views text_
  RecordReader& operator=(const RecordReader&) = delete;

  bool next(std::vector<std::string_view>& fields) {
    std::string_view line;
    if (!lines_.nextContent(line)) return false;
    fields = splitFields(line);
    return true;
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw IoError(file_, "line " + std::to_string(lines_.lineNumber()) + ": " + problem);
  }

  [[nodiscard]] int lineNumber() const { return static_cast<int>(lines_.lineNumber()); }

  [[nodiscard]] int parseId(std::string_view token) const {
    std::uint64_t value = 0;
    if (!detail::parseUnsigned(token, value) || value > 100000000u) {
      fail("bad fragment id " + detail::quoted(token));
    }
    return static_cast<int>(value);
  }

  [[nodiscard]] double parseNumber(std::string_view token) const {
    double value = 0.0;
    if (!detail::parseDouble(token, value)) fail("bad number " + detail::quoted(token));
    return value;
  }

  /// The next line as exactly @p count fields; @p what describes the expected line.
  std::vector<std::string_view> expectLine(std::size_t count, const std::string& what) {
    std::vector<std::string_view> fields;
    if (!next(fields)) fail("unexpected end of file: expected " + what);
    if (fields.size() != count) {
      fail("expected " + what + " (" + std::to_string(count) + " values), found " +
           std::to_string(fields.size()) + " values");
    }
    return fields;
  }

private:
  static std::vector<std::string_view> splitFields(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t i = 0;
    const auto isSep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
    while (i < line.size()) {
      while (i < line.size() && isSep(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !isSep(line[i])) ++i;
      if (i > start) fields.push_back(line.substr(start, i - start));
    }
    return fields;
  }

  fs::path file_;
  std::string text_;
  detail::LineReader lines_;
};

/// "id0 id1 n" header of a gt.log / gt.info record.
struct RecordHeader {
  int id0 = 0;
  int id1 = 0;
  int count = 0;
};

RecordHeader readHeader(RecordReader& reader, const std::vector<std::string_view>& fields,
                        const char* what) {
  if (fields.size() != 3) {
    reader.fail(std::string("expected a record header '") + what + "', found " +
                std::to_string(fields.size()) + " values");
  }
  return {reader.parseId(fields[0]), reader.parseId(fields[1]), reader.parseId(fields[2])};
}

/// @p rows lines of @p cols numbers, row-major into @p out.
void readMatrixRows(RecordReader& reader, int rows, int cols, const RecordHeader& h, double* out) {
  const std::string what =
      "matrix row of pair (" + std::to_string(h.id0) + ", " + std::to_string(h.id1) + ")";
  for (int r = 0; r < rows; ++r) {
    const auto fields = reader.expectLine(static_cast<std::size_t>(cols), what);
    for (int c = 0; c < cols; ++c)
      out[r * cols + c] = reader.parseNumber(fields[static_cast<std::size_t>(c)]);
  }
}

std::string pairText(const PairKey& key) {
  return "(" + std::to_string(key.first) + ", " + std::to_string(key.second) + ")";
}

/// The folder's own name, also for "a/b/" and ".".
std::string folderName(const fs::path& folder) {
  fs::path p = fs::absolute(folder).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

/// "3DMatch"/"3DLoMatch"... from the folder above the scene, else the scene name.
std::string benchmarkLabel(const BenchmarkScene& scene) {
  fs::path p = fs::absolute(scene.folder).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::string parent = p.parent_path().filename().string();
  if (detail::toLower(parent).find("match") != std::string::npos) return parent;
  return scene.name;
}

}  // namespace

std::vector<GtLogEntry> readGtLog(const fs::path& file) {
  RecordReader reader(file);
  std::vector<GtLogEntry> entries;
  std::vector<std::string_view> fields;
  while (reader.next(fields)) {
    const RecordHeader h = readHeader(reader, fields, "id0 id1 numFragments");
    std::array<double, 16> values{};
    readMatrixRows(reader, 4, 4, h, values.data());
    GtLogEntry entry;
    entry.id0 = h.id0;
    entry.id1 = h.id1;
    entry.numFragments = h.count;
    try {
      entry.T_target_source =
          io::transformFromRowMajor(values.data(), "pair " + pairText({h.id0, h.id1}));
    } catch (const InvalidInput& e) {
      reader.fail(e.what());
    }
    entries.push_back(entry);
  }
  return entries;
}

std::map<PairKey, InfoMatrix> readGtInfo(const fs::path& file) {
  RecordReader reader(file);
  std::map<PairKey, InfoMatrix> infos;
  std::vector<std::string_view> fields;
  while (reader.next(fields)) {
    const RecordHeader h = readHeader(reader, fields, "id0 id1 n");
    const int headerLine = reader.lineNumber();
    std::array<double, 36> values{};
    readMatrixRows(reader, 6, 6, h, values.data());
    InfoMatrix info;
    for (std::size_t i = 0; i < values.size(); ++i) {
      info(static_cast<Eigen::Index>(i / 6), static_cast<Eigen::Index>(i % 6)) = values[i];
    }
    if (!info.allFinite()) reader.fail("non-finite value in the information matrix");
    if (!infos.emplace(PairKey{h.id0, h.id1}, info).second) {
      reader.fail("duplicate pair " + pairText({h.id0, h.id1}) + " (record at line " +
                  std::to_string(headerLine) + ")");
    }
  }
  return infos;
}

std::map<PairKey, double> readGtOverlap(const fs::path& file) {
  RecordReader reader(file);
  std::map<PairKey, double> overlaps;
  std::vector<std::string_view> fields;
  while (reader.next(fields)) {
    if (fields.size() != 3) {
      reader.fail("expected 'id0 id1 overlap', found " + std::to_string(fields.size()) + " values");
    }
    const PairKey key{reader.parseId(fields[0]), reader.parseId(fields[1])};
    const double overlap = reader.parseNumber(fields[2]);
    if (!(overlap >= 0.0 && overlap <= 1.0)) {
      reader.fail("overlap " + detail::quoted(fields[2]) + " is outside [0, 1]");
    }
    if (!overlaps.emplace(key, overlap).second) reader.fail("duplicate pair " + pairText(key));
  }
  return overlaps;
}

BenchmarkScene readBenchmarkScene(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw IoError(folder, "benchmark scene folder not found");
  BenchmarkScene scene;
  scene.folder = folder;
  scene.name = folderName(folder);
  scene.gtLog = readGtLog(folder / "gt.log");
  if (fs::exists(folder / "gt.info", ec)) scene.gtInfo = readGtInfo(folder / "gt.info");
  if (fs::exists(folder / "gt_overlap.log", ec)) {
    scene.gtOverlap = readGtOverlap(folder / "gt_overlap.log");
  }
  return scene;
}

std::vector<BenchmarkScene> readBenchmark(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw IoError(root, "benchmark folder not found");
  if (fs::exists(root / "gt.log", ec)) return {readBenchmarkScene(root)};
  std::vector<fs::path> folders;
  for (const auto& item : fs::directory_iterator(root, ec)) {
    std::error_code itemEc;
    if (item.is_directory(itemEc) && fs::exists(item.path() / "gt.log", itemEc)) {
      folders.push_back(item.path());
    }
  }
  if (ec) throw IoError(root, "cannot list the folder: " + ec.message());
  if (folders.empty()) throw IoError(root, "no gt.log in the folder or its sub-folders");
  std::sort(folders.begin(), folders.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  std::vector<BenchmarkScene> scenes;
  scenes.reserve(folders.size());
  for (const fs::path& f : folders) scenes.push_back(readBenchmarkScene(f));
  return scenes;
}

fs::path findFragment(const BenchmarkScene& scene, int id, const fs::path& fragmentsRoot) {
  static const char* const kExtensions[] = {".ply", ".pcd", ".npy", ".bin", ".xyz"};
  std::vector<fs::path> folders{scene.folder};
  if (!fragmentsRoot.empty()) folders.push_back(fragmentsRoot / scene.name);
  const std::string stem = "cloud_bin_" + std::to_string(id);
  for (const fs::path& folder : folders) {
    for (const char* ext : kExtensions) {
      fs::path candidate = folder / (stem + ext);
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return candidate;
    }
  }
  return {};
}

std::vector<io::PairEntry> benchmarkPairs(const std::vector<BenchmarkScene>& scenes,
                                          const fs::path& fragmentsRoot, int* missing) {
  std::vector<io::PairEntry> pairs;
  int notFound = 0;
  for (const BenchmarkScene& scene : scenes) {
    const std::string label = benchmarkLabel(scene);
    for (const GtLogEntry& gt : scene.gtLog) {
      io::PairEntry entry;
      entry.source = findFragment(scene, gt.id1, fragmentsRoot);
      entry.target = findFragment(scene, gt.id0, fragmentsRoot);
      if (entry.source.empty() || entry.target.empty()) {
        ++notFound;
        continue;
      }
      entry.labels = {label};
      entry.T_target_source = gt.T_target_source;
      entry.hasGroundTruth = true;
      entry.scene = scene.name;
      entry.sourceId = gt.id1;
      entry.targetId = gt.id0;
      const auto overlap = scene.gtOverlap.find({gt.id0, gt.id1});
      if (overlap != scene.gtOverlap.end()) entry.overlap = overlap->second;
      pairs.push_back(std::move(entry));
    }
  }
  if (missing != nullptr) *missing = notFound;
  return pairs;
}

}  // namespace pare::eval
