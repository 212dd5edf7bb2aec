#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>

#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "io/text_input.hpp"

namespace pare::io {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kScenePrefix = "scene=";
constexpr std::string_view kOverlapPrefix = "overlap=";
constexpr std::string_view kFragmentPrefix = "cloud_bin_";
constexpr std::size_t kMatrixValues = 16;

/// A problem on the current line; readPairsFile() adds the file and line number.
class LineError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct Field {
  std::string text;
  bool quoted = false;  ///< written as "..." (never a number)
};

/// Splits a line into fields: whitespace separated, `"..."` for fields with spaces, a `#` at
/// the start of a field begins a comment.
std::vector<Field> splitFields(std::string_view line) {
  std::vector<Field> fields;
  std::size_t i = 0;
  const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    if (i >= line.size() || line[i] == '#') break;
    Field field;
    if (line[i] == '"') {
      const std::size_t close = line.find('"', i + 1);
      if (close == std::string_view::npos) throw LineError("unterminated quoted field");
      field.text = std::string(line.substr(i + 1, close - i - 1));
      field.quoted = true;
      i = close + 1;
      if (i < line.size() && !isSpace(line[i])) throw LineError("no space after a quoted field");
    } else {
      const std::size_t start = i;
      while (i < line.size() && !isSpace(line[i])) ++i;
      field.text = std::string(line.substr(start, i - start));
    }
    fields.push_back(std::move(field));
  }
  return fields;
}

bool isNumber(const Field& f, double& value) {
  return !f.quoted && detail::parseDouble(f.text, value);
}

bool isNumber(const std::string& s) {
  double ignored = 0.0;
  return detail::parseDouble(s, ignored);
}

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

/// The id of a `cloud_bin_<n>` file stem, else -1.
int fragmentId(const fs::path& file) {
  const std::string stem = file.stem().string();
  if (!startsWith(stem, kFragmentPrefix) || stem.size() == kFragmentPrefix.size()) return -1;
  std::uint64_t id = 0;
  if (!detail::parseUnsigned(std::string_view(stem).substr(kFragmentPrefix.size()), id)) return -1;
  return id > 1000000000u ? -1 : static_cast<int>(id);
}

fs::path resolve(const fs::path& folder, const std::string& text) {
  const fs::path p(text);
  if (p.is_absolute() || folder.empty()) return p.lexically_normal();
  return (folder / p).lexically_normal();
}

/// Moves `scene=`, `overlap=` and the benchmark-overlap number out of the labels. Quoted fields
/// are text: never an overlap, and a quoted first label counts as a benchmark name.
void applyLabels(PairEntry& entry, const std::vector<Field>& labels) {
  std::vector<Field> kept;
  for (const Field& label : labels) {
    if (!label.quoted && startsWith(label.text, kScenePrefix)) {
      entry.scene = label.text.substr(kScenePrefix.size());
    } else if (!label.quoted && startsWith(label.text, kOverlapPrefix)) {
      const std::string_view number = std::string_view(label.text).substr(kOverlapPrefix.size());
      if (!detail::parseDouble(number, entry.overlap)) {
        throw LineError("bad number in label " + detail::quoted(label.text));
      }
    } else {
      kept.push_back(label);
    }
  }
  double value = 0.0;
  if (entry.overlap < 0.0 && kept.size() >= 2 && !isNumber(kept[0], value) &&
      isNumber(kept[1], value) && value >= 0.0 && value <= 1.0) {
    entry.overlap = value;
    kept.erase(kept.begin() + 1);
  }
  for (const Field& label : kept) entry.labels.push_back(label.text);
}

/// Fields after the two paths: labels, then (optionally) the 16 matrix values.
void parseRest(PairEntry& entry, const std::vector<Field>& rest) {
  const std::size_t n = rest.size();
  std::vector<double> values(n, 0.0);
  std::vector<bool> numeric(n, false);
  std::size_t numericCount = 0;
  for (std::size_t i = 0; i < n; ++i) {
    numeric[i] = isNumber(rest[i], values[i]);
    if (numeric[i]) ++numericCount;
  }
  std::size_t trailing = 0;
  while (trailing < n && numeric[n - 1 - trailing]) ++trailing;

  std::size_t numLabels = n;
  if (trailing >= kMatrixValues) {
    numLabels = n - kMatrixValues;
    entry.T_target_source = transformFromRowMajor(values.data() + numLabels, "matrix");
    entry.hasGroundTruth = true;
  } else if (n >= kMatrixValues) {
    const Field& bad = rest[n - 1 - trailing];
    throw LineError("bad number " + detail::quoted(bad.text) + " (matrix value " +
                    std::to_string(kMatrixValues - trailing) + " of 16)");
  } else if (numericCount == 0) {
    entry.hasGroundTruth = false;  // `SRC TGT [LABEL ...]`: a pair without ground truth
  } else {
    throw LineError("expected 16 matrix values, found " + std::to_string(numericCount));
  }
  applyLabels(entry, std::vector<Field>(rest.begin(),
                                        rest.begin() + static_cast<std::ptrdiff_t>(numLabels)));
}

PairEntry parseLine(const std::vector<Field>& fields, const fs::path& folder, int line) {
  if (fields.size() < 2) {
    throw LineError("expected 'SRC TGT [LABEL ...] T00 ... T33', found 1 field");
  }
  PairEntry entry;
  entry.line = line;
  entry.source = resolve(folder, fields[0].text);
  entry.target = resolve(folder, fields[1].text);
  parseRest(entry, std::vector<Field>(fields.begin() + 2, fields.end()));
  entry.sourceId = fragmentId(entry.source);
  entry.targetId = fragmentId(entry.target);
  return entry;
}

// ---- writing ---------------------------------------------------------------------------------

std::string formatDouble17(double v) {
  std::array<char, 64> buf{};
  const auto r =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, 17);
  return std::string(buf.data(), r.ptr);
}

std::string formatShortest(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

/// A field as the reader will split it back: quoted when empty or holding spaces or a `#`, and
/// (with @p asText) when it would otherwise read as a number or a `scene=`/`overlap=` label.
std::string fieldText(const std::string& text, bool asText = false) {
  if (text.find('"') != std::string::npos) {
    throw InvalidInput("pairs file fields cannot contain '\"': " + text);
  }
  bool plain = !text.empty() && text.find_first_of(" \t\r\n#") == std::string::npos;
  if (asText &&
      (isNumber(text) || startsWith(text, kScenePrefix) || startsWith(text, kOverlapPrefix))) {
    plain = false;
  }
  return plain ? text : "\"" + text + "\"";
}

std::string pathText(const fs::path& p, const fs::path& folder) {
  if (p.empty()) throw InvalidInput("pairs file entry with an empty path");
  const fs::path absolute = fs::absolute(p).lexically_normal();
  const fs::path relative = absolute.lexically_relative(folder);
  const bool inside = !relative.empty() && *relative.begin() != "..";
  return fieldText((inside ? relative : absolute).generic_string());
}

std::vector<std::string> labelFields(const PairEntry& e) {
  std::vector<std::string> out;
  const bool overlapKnown = e.overlap >= 0.0;
  const bool inline01 = overlapKnown && e.overlap <= 1.0 && !e.labels.empty();
  for (std::size_t i = 0; i < e.labels.size(); ++i) {
    out.push_back(fieldText(e.labels[i], true));
    if (i == 0 && inline01) out.push_back(formatShortest(e.overlap));
  }
  if (overlapKnown && !inline01)
    out.push_back(std::string(kOverlapPrefix) + formatShortest(e.overlap));
  if (!e.scene.empty()) out.push_back(fieldText(std::string(kScenePrefix) + e.scene));
  return out;
}

std::string formatLine(const PairEntry& e, const fs::path& folder) {
  std::string line = pathText(e.source, folder) + " " + pathText(e.target, folder);
  for (const std::string& label : labelFields(e)) line += " " + label;
  if (e.hasGroundTruth) {
    const Eigen::Matrix4d& m = e.T_target_source.matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) line += " " + formatDouble17(m(r, c));
    }
  }
  return line;
}

}  // namespace

std::string PairEntry::name() const {
  return source.stem().string() + "->" + target.stem().string();
}

std::vector<std::string> pairNames(const std::vector<PairEntry>& pairs) {
  const auto withFolder = [](const fs::path& p) {
    const std::string folder = p.parent_path().filename().string();
    return folder.empty() ? p.stem().string() : folder + "/" + p.stem().string();
  };
  const auto duplicated = [](const std::vector<std::string>& names) {
    std::map<std::string, int> count;
    for (const std::string& n : names) ++count[n];
    std::vector<bool> out;
    for (const std::string& n : names) out.push_back(count[n] > 1);
    return out;
  };
  std::vector<std::string> names;
  for (const PairEntry& p : pairs) names.push_back(p.name());
  const std::vector<bool> shared = duplicated(names);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (shared[i]) names[i] = withFolder(pairs[i].source) + "->" + withFolder(pairs[i].target);
  }
  const std::vector<bool> stillShared = duplicated(names);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!stillShared[i]) continue;
    names[i] += pairs[i].line > 0 ? " (line " + std::to_string(pairs[i].line) + ")"
                                  : " (#" + std::to_string(i + 1) + ")";
  }
  return names;
}

std::vector<PairEntry> readPairsFile(const fs::path& file) {
  const std::string text = detail::readFileBytes(file);
  const fs::path folder = file.parent_path();
  detail::LineReader reader(text);
  std::vector<PairEntry> pairs;
  std::string_view line;
  while (reader.next(line)) {
    const int lineNumber = static_cast<int>(reader.lineNumber());
    const std::string where = "line " + std::to_string(lineNumber) + ": ";
    try {
      const std::vector<Field> fields = splitFields(line);
      if (!fields.empty()) pairs.push_back(parseLine(fields, folder, lineNumber));
    } catch (const LineError& e) {
      throw IoError(file, where + e.what());
    } catch (const InvalidInput& e) {
      throw IoError(file, where + e.what());
    }
  }
  return pairs;
}

void writePairsFile(const fs::path& file, const std::vector<PairEntry>& pairs) {
  const fs::path folder = fs::absolute(file).parent_path().lexically_normal();
  std::vector<std::string> lines;
  lines.reserve(pairs.size());
  for (const PairEntry& e : pairs) lines.push_back(formatLine(e, folder));
  writeFileAtomically(file, [&lines](std::ostream& out) {
    out << "# SRC TGT [LABEL ...] T_tgt_src (16 values, row-major; p_tgt = T * p_src)\n";
    for (const std::string& line : lines) out << line << '\n';
  });
}

}  // namespace pare::io
