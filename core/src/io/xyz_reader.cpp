// Delimited text clouds (.xyz .txt .csv .pts): one point a line, delimiter auto-detected.

#include <pare/io/cloud_io.hpp>

#include <optional>

#include "cloud_builder.hpp"
#include "text_input.hpp"

namespace pare::io {

namespace {

using namespace detail;
namespace fs = std::filesystem;

/// ' ' means "runs of spaces and tabs".
char detectDelimiter(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return ',';
  if (line.find(';') != std::string_view::npos) return ';';
  return ' ';
}

std::string delimiterName(char d) {
  return d == ',' ? "comma" : d == ';' ? "semicolon" : "whitespace";
}

std::vector<std::string_view> splitFields(std::string_view line, char delimiter) {
  if (delimiter == ' ') return splitWords(line);
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t stop = line.find(delimiter, start);
    fields.push_back(
        trim(line.substr(start, stop == std::string_view::npos ? stop : stop - start)));
    if (stop == std::string_view::npos) break;
    start = stop + 1;
  }
  // A trailing delimiter ("1,2,3,") leaves an empty last field: not a column.
  if (fields.size() > 1 && fields.back().empty()) fields.pop_back();
  return fields;
}

bool isSingleInteger(std::string_view line) {
  std::uint64_t n = 0;
  return parseUnsigned(trim(line), n);
}

/// Column layout of the file: which column feeds which role, and how many columns a row has.
struct TextLayout {
  char delimiter = ' ';
  std::size_t columns = 0;
  std::array<int, RoleCount> column;
  AttributeSet attributes;
};

/// Roles from a header line; false when it does not name x, y and z.
bool layoutFromHeader(std::string_view header, TextLayout& layout) {
  std::array<bool, RoleCount> present{};
  std::array<int, RoleCount> column;
  column.fill(-1);
  const auto names = splitFields(
      header, header.find(layout.delimiter) != std::string_view::npos ? layout.delimiter : ' ');
  for (std::size_t c = 0; c < names.size() && c < layout.columns; ++c) {
    std::string_view name = names[c];
    if (name.size() >= 2 && (name.front() == '"' || name.front() == '\'')) {
      name = name.substr(1, name.size() - 2);
    }
    const int role = roleFromName(name);
    if (role < 0 || present[static_cast<std::size_t>(role)]) continue;
    present[static_cast<std::size_t>(role)] = true;
    column[static_cast<std::size_t>(role)] = static_cast<int>(c);
  }
  if (!present[RoleX] || !present[RoleY] || !present[RoleZ]) return false;
  layout.column = column;
  layout.attributes = attributesFrom(present);
  return true;
}

/// Without a header: xyz first; .pts files also carry intensity and/or colour by column count
/// (x y z i, x y z r g b, x y z i r g b).
void defaultLayout(const fs::path& file, TextLayout& layout) {
  std::array<bool, RoleCount> present{};
  for (int r = RoleX; r <= RoleZ; ++r) {
    layout.column[static_cast<std::size_t>(r)] = r;
    present[static_cast<std::size_t>(r)] = true;
  }
  if (toLower(file.extension().string()) == ".pts") {
    const std::size_t n = layout.columns;
    const int firstColor = n == 6 ? 3 : n == 7 ? 4 : -1;
    if (n == 4 || n == 7) {
      layout.column[RoleIntensity] = 3;
      present[RoleIntensity] = true;
    }
    if (firstColor > 0) {
      for (int c = 0; c < 3; ++c)
        layout.column[RoleRed + static_cast<std::size_t>(c)] = firstColor + c;
      present[RoleRed] = present[RoleGreen] = present[RoleBlue] = true;
    }
  }
  layout.attributes = attributesFrom(present);
}

void parseRow(const fs::path& file, std::size_t lineNo, std::string_view line,
              const TextLayout& layout, std::vector<double>& row) {
  const auto fail = [&](const std::string& problem) {
    throw IoError(file, "line " + std::to_string(lineNo) + ": " + problem);
  };
  const auto fields = splitFields(line, layout.delimiter);
  if (fields.size() != layout.columns) {
    fail("expected " + std::to_string(layout.columns) + " values (" +
         delimiterName(layout.delimiter) + " separated), found " + std::to_string(fields.size()));
  }
  for (std::size_t c = 0; c < fields.size(); ++c) {
    if (!parseDouble(fields[c], row[c])) {
      fail(detail::quoted(fields[c]) + " is not a number (" + delimiterName(layout.delimiter) +
           " separated columns)");
    }
  }
}

}  // namespace

PointCloud readXyz(const fs::path& file, std::vector<std::string>* notes) {
  const std::string bytes = readFileBytes(file);
  refuseWideText(file, bytes);
  LineReader lines(bytes);
  std::string_view line;
  if (!lines.nextContent(line)) throw IoError(file, "no points (only blank or comment lines)");
  // A PTS file's first line is its point count.
  std::optional<std::uint64_t> declared;
  if (isSingleInteger(line)) {
    std::uint64_t n = 0;
    if (parseUnsigned(trim(line), n)) declared = n;
    if (!lines.nextContent(line)) throw IoError(file, "no points");
  }
  std::string_view header;
  TextLayout layout;
  layout.column.fill(-1);
  double probe = 0.0;
  const auto firstWords = splitFields(line, detectDelimiter(line));
  if (!firstWords.empty() && !parseDouble(firstWords[0], probe)) {
    header = line;
    if (!lines.nextContent(line)) throw IoError(file, "no points (only a header line)");
  }
  layout.delimiter = detectDelimiter(line);
  layout.columns = splitFields(line, layout.delimiter).size();
  if (layout.columns < 3) {
    throw IoError(file, "line " + std::to_string(lines.lineNumber()) +
                            ": expected at least 3 columns (x y z), found " +
                            std::to_string(layout.columns));
  }
  if (header.empty() || !layoutFromHeader(header, layout)) defaultLayout(file, layout);
  CloudBuilder builder(layout.attributes, bytes.size() / (line.size() + 1) + 1);
  std::vector<double> row(layout.columns);
  RoleValues v{};
  do {
    parseRow(file, lines.lineNumber(), line, layout, row);
    for (std::size_t r = 0; r < RoleCount; ++r) {
      if (layout.column[r] >= 0) v[r] = row[static_cast<std::size_t>(layout.column[r])];
    }
    builder.add(v);
  } while (lines.nextContent(line));
  PointCloud cloud = builder.take();
  checkCloud(file, cloud);
  if (declared && *declared != cloud.size()) {
    addNote(notes, file,
            "the count line says " + std::to_string(*declared) + " points, the file has " +
                std::to_string(cloud.size()) + " (all read)");
  }
  return cloud;
}

}  // namespace pare::io
