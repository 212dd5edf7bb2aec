// PCD (v0.5 to v0.7) reading: DATA ascii, binary and binary_compressed (LZF, column-major).

#include <pare/io/cloud_io.hpp>

#include <cctype>
#include <limits>

#include "byte_order.hpp"
#include "cloud_builder.hpp"
#include "lzf.hpp"
#include "text_input.hpp"

namespace pare::io {

namespace {

using namespace detail;
namespace fs = std::filesystem;

struct PcdField {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  ///< bytes before this field in one point
  std::size_t token = 0;   ///< values before this field in one ascii row
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::vector<std::string_view> sizes, types, counts;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  bool sawWidth = false;
  bool sawPoints = false;
  std::string data;
  std::size_t dataOffset = 0;
  std::size_t headerLines = 0;
  std::size_t pointBytes = 0;
  std::size_t rowValues = 0;
};

/// Where each attribute comes from: a field index per role, and an optional packed rgb field.
struct PcdLayout {
  std::array<int, RoleCount> field;
  int packedColor = -1;
  AttributeSet attributes;
};

std::uint64_t headerNumber(const fs::path& file, const std::vector<std::string_view>& w) {
  std::uint64_t v = 0;
  if (w.size() != 2 || !parseUnsigned(w[1], v)) {
    throw IoError(file, "malformed PCD header line '" + std::string(w[0]) + "'");
  }
  return v;
}

/// Returns true on the DATA line.
bool pcdHeaderLine(const fs::path& file, const std::vector<std::string_view>& w, PcdHeader& h) {
  const std::string key = toLower(w[0]);
  const std::vector<std::string_view> rest(w.begin() + 1, w.end());
  if (key == "version" || key == "viewpoint") return false;
  if (key == "fields" || key == "columns") {
    for (const auto name : rest) h.fields.push_back(PcdField{std::string(name)});
  } else if (key == "size") {
    h.sizes = rest;
  } else if (key == "type") {
    h.types = rest;
  } else if (key == "count") {
    h.counts = rest;
  } else if (key == "width") {
    h.width = headerNumber(file, w);
    h.sawWidth = true;
  } else if (key == "height") {
    h.height = headerNumber(file, w);
  } else if (key == "points") {
    h.points = headerNumber(file, w);
    h.sawPoints = true;
  } else if (key == "data") {
    if (w.size() != 2) throw IoError(file, "malformed PCD DATA line");
    h.data = toLower(w[1]);
    return true;
  } else {
    throw IoError(file, "not a PCD file (unknown header keyword " + detail::quoted(w[0]) + ")");
  }
  return false;
}

void setFieldTypes(const fs::path& file, PcdHeader& h) {
  const std::size_t n = h.fields.size();
  if (n == 0) throw IoError(file, "PCD header has no FIELDS line");
  if (h.sizes.size() != n || h.types.size() != n || (!h.counts.empty() && h.counts.size() != n)) {
    throw IoError(file, "PCD header: FIELDS, SIZE, TYPE and COUNT have different lengths");
  }
  for (std::size_t k = 0; k < n; ++k) {
    PcdField& f = h.fields[k];
    std::uint64_t size = 0;
    std::uint64_t count = 1;
    const bool okSize = parseUnsigned(h.sizes[k], size);
    const bool okCount = h.counts.empty() || parseUnsigned(h.counts[k], count);
    f.type = h.types[k].size() == 1
                 ? static_cast<char>(std::toupper(static_cast<unsigned char>(h.types[k][0])))
                 : '?';
    const bool intType =
        (f.type == 'I' || f.type == 'U') && (size == 1 || size == 2 || size == 4 || size == 8);
    const bool floatType = f.type == 'F' && (size == 4 || size == 8);
    if (!okSize || !okCount || count == 0 || count > 1u << 20 || !(intType || floatType)) {
      throw IoError(file, "PCD field '" + f.name + "' has an unsupported SIZE/TYPE/COUNT");
    }
    f.size = static_cast<std::size_t>(size);
    f.count = static_cast<std::size_t>(count);
    f.offset = h.pointBytes;
    f.token = h.rowValues;
    h.pointBytes += f.size * f.count;
    h.rowValues += f.count;
  }
}

PcdHeader parsePcdHeader(const fs::path& file, std::string_view bytes) {
  PcdHeader h;
  LineReader lines(bytes);
  std::string_view line;
  bool ended = false;
  while (!ended && lines.nextContent(line)) ended = pcdHeaderLine(file, splitWords(trim(line)), h);
  if (!ended) throw IoError(file, "not a PCD file or truncated header (no DATA line)");
  h.dataOffset = lines.offset();
  h.headerLines = lines.lineNumber();
  setFieldTypes(file, h);
  if (!h.sawWidth) throw IoError(file, "PCD header has no WIDTH line");
  if (!h.sawPoints) h.points = h.width * h.height;
  if (h.height == 0 || h.width > std::numeric_limits<std::uint64_t>::max() / h.height ||
      h.points != h.width * h.height) {
    throw IoError(file,
                  "PCD header: POINTS " + std::to_string(h.points) + " differs from WIDTH*HEIGHT");
  }
  if (h.points == 0) throw IoError(file, "no points (POINTS 0)");
  return h;
}

PcdLayout pcdLayout(const fs::path& file, const PcdHeader& h) {
  PcdLayout layout;
  layout.field.fill(-1);
  std::array<bool, RoleCount> present{};
  for (std::size_t k = 0; k < h.fields.size(); ++k) {
    const PcdField& f = h.fields[k];
    if (f.count != 1) continue;
    const std::string name = toLower(f.name);
    if ((name == "rgb" || name == "rgba") && f.size == 4 && layout.packedColor < 0) {
      layout.packedColor = static_cast<int>(k);
      present[RoleRed] = present[RoleGreen] = present[RoleBlue] = true;
      continue;
    }
    const int role = roleFromName(name);
    if (role < 0 || role == RoleRed || role == RoleGreen || role == RoleBlue) continue;
    if (present[static_cast<std::size_t>(role)]) continue;
    present[static_cast<std::size_t>(role)] = true;
    layout.field[static_cast<std::size_t>(role)] = static_cast<int>(k);
  }
  if (!present[RoleX] || !present[RoleY] || !present[RoleZ]) {
    throw IoError(file, "PCD file has no x, y and z fields");
  }
  layout.attributes = attributesFrom(present);
  return layout;
}

double loadPcdValue(const char* p, const PcdField& f, bool swap) {
  if (f.type == 'F') return f.size == 4 ? loadValue<float>(p, swap) : loadValue<double>(p, swap);
  const bool u = f.type == 'U';
  switch (f.size) {
    case 1:
      return u ? static_cast<double>(loadValue<std::uint8_t>(p, false))
               : static_cast<double>(loadValue<std::int8_t>(p, false));
    case 2:
      return u ? static_cast<double>(loadValue<std::uint16_t>(p, swap))
               : static_cast<double>(loadValue<std::int16_t>(p, swap));
    case 4:
      return u ? static_cast<double>(loadValue<std::uint32_t>(p, swap))
               : static_cast<double>(loadValue<std::int32_t>(p, swap));
    default:
      return u ? static_cast<double>(loadValue<std::uint64_t>(p, swap))
               : static_cast<double>(loadValue<std::int64_t>(p, swap));
  }
}

void unpackColor(std::uint32_t packed, RoleValues& v) {
  v[RoleRed] = (packed >> 16) & 0xffu;
  v[RoleGreen] = (packed >> 8) & 0xffu;
  v[RoleBlue] = packed & 0xffu;
}

/// Binary points: field k of point i is at base + fieldStart[k] + i * fieldStep[k].
PointCloud readBinaryPoints(const PcdHeader& h, const PcdLayout& layout, const char* base,
                            const std::vector<std::size_t>& fieldStart,
                            const std::vector<std::size_t>& fieldStep) {
  const bool swap = !hostIsLittleEndian();
  CloudBuilder builder(layout.attributes, static_cast<std::size_t>(h.points), h.height > 1);
  RoleValues v{};
  for (std::size_t i = 0; i < h.points; ++i) {
    for (std::size_t r = 0; r < RoleCount; ++r) {
      const int k = layout.field[r];
      if (k < 0) continue;
      const auto fk = static_cast<std::size_t>(k);
      v[r] = loadPcdValue(base + fieldStart[fk] + i * fieldStep[fk], h.fields[fk], swap);
    }
    if (layout.packedColor >= 0) {
      const auto fk = static_cast<std::size_t>(layout.packedColor);
      unpackColor(loadValue<std::uint32_t>(base + fieldStart[fk] + i * fieldStep[fk], swap), v);
    }
    builder.add(v);
  }
  return builder.take();
}

PointCloud readBinary(const fs::path& file, const PcdHeader& h, const PcdLayout& layout,
                      std::string_view bytes, std::vector<std::string>* notes) {
  const std::size_t avail = bytes.size() - h.dataOffset;
  if (h.points > avail / h.pointBytes) {
    throw IoError(file, "truncated data: PCD header declares " + std::to_string(h.points) +
                            " points (" + std::to_string(h.pointBytes) + " bytes each) but only " +
                            std::to_string(avail) + " bytes follow");
  }
  std::vector<std::size_t> start(h.fields.size());
  for (std::size_t k = 0; k < h.fields.size(); ++k) start[k] = h.fields[k].offset;
  const std::vector<std::size_t> step(h.fields.size(), h.pointBytes);
  if (const std::size_t extra = avail - h.points * h.pointBytes; extra > 0) {
    addNote(notes, file,
            std::to_string(extra) + " bytes after the " + std::to_string(h.points) +
                " points the header declares (ignored)");
  }
  return readBinaryPoints(h, layout, bytes.data() + h.dataOffset, start, step);
}

PointCloud readCompressed(const fs::path& file, const PcdHeader& h, const PcdLayout& layout,
                          std::string_view bytes) {
  const std::size_t avail = bytes.size() - h.dataOffset;
  if (avail < 8) throw IoError(file, "truncated data: no binary_compressed size words");
  const bool swap = !hostIsLittleEndian();
  const char* p = bytes.data() + h.dataOffset;
  const std::size_t packedSize = loadValue<std::uint32_t>(p, swap);
  const std::size_t rawSize = loadValue<std::uint32_t>(p + 4, swap);
  if (packedSize > avail - 8) {
    throw IoError(file, "truncated data: compressed block of " + std::to_string(packedSize) +
                            " bytes but only " + std::to_string(avail - 8) + " bytes follow");
  }
  if (h.points > rawSize / h.pointBytes || rawSize != h.points * h.pointBytes) {
    throw IoError(file, "corrupt binary_compressed data: uncompressed size " +
                            std::to_string(rawSize) + " does not match POINTS x point size");
  }
  // LZF expands at most 264 bytes per 3 input bytes: a larger claim is corrupt, not a bomb.
  if (rawSize / 89 > packedSize) throw IoError(file, "corrupt binary_compressed data (sizes)");
  std::vector<unsigned char> raw(rawSize);
  if (!lzfDecompress(reinterpret_cast<const unsigned char*>(p + 8), packedSize, raw.data(),
                     rawSize)) {
    throw IoError(file, "corrupt binary_compressed data (LZF decompression failed)");
  }
  std::vector<std::size_t> start(h.fields.size());
  std::vector<std::size_t> step(h.fields.size());
  for (std::size_t k = 0; k < h.fields.size(); ++k) {
    start[k] = h.fields[k].offset * static_cast<std::size_t>(h.points);
    step[k] = h.fields[k].size * h.fields[k].count;
  }
  return readBinaryPoints(h, layout, reinterpret_cast<const char*>(raw.data()), start, step);
}

/// One ascii token of a packed colour: float text whose bits are the colour, or an integer.
std::uint32_t asciiPackedColor(double value, const PcdField& f) {
  if (f.type == 'F') {
    const auto asFloat = static_cast<float>(value);
    std::uint32_t bits = 0;
    std::memcpy(&bits, &asFloat, 4);
    return bits;
  }
  return value >= 0.0 && value <= 4294967295.0 ? static_cast<std::uint32_t>(value) : 0u;
}

void parseAsciiRow(const fs::path& file, std::size_t lineNo, std::string_view line,
                   std::size_t expected, std::vector<double>& row) {
  row.clear();
  for (const std::string_view word : splitWords(line)) {
    double v = 0.0;
    if (!parseDouble(word, v)) {
      throw IoError(file, "line " + std::to_string(lineNo) + ": " + detail::quoted(word) +
                              " is not a number");
    }
    row.push_back(v);
  }
  if (row.size() != expected) {
    throw IoError(file, "line " + std::to_string(lineNo) + ": expected " +
                            std::to_string(expected) + " values, found " +
                            std::to_string(row.size()));
  }
}

PointCloud readAscii(const fs::path& file, const PcdHeader& h, const PcdLayout& layout,
                     std::string_view bytes, std::vector<std::string>* notes) {
  const std::size_t avail = bytes.size() - h.dataOffset;
  if (h.points > avail / (2 * h.rowValues - 1) + 1) {
    throw IoError(file, "truncated data: PCD header declares " + std::to_string(h.points) +
                            " points but only " + std::to_string(avail) + " bytes follow");
  }
  LineReader lines(bytes.substr(h.dataOffset), h.headerLines + 1);
  CloudBuilder builder(layout.attributes, static_cast<std::size_t>(h.points), h.height > 1);
  std::vector<double> row;
  RoleValues v{};
  std::string_view line;
  for (std::uint64_t i = 0; i < h.points; ++i) {
    if (!lines.nextContent(line)) {
      throw IoError(file, "truncated data: PCD header declares " + std::to_string(h.points) +
                              " points but the file ends after " + std::to_string(i));
    }
    parseAsciiRow(file, lines.lineNumber(), line, h.rowValues, row);
    for (std::size_t r = 0; r < RoleCount; ++r) {
      if (layout.field[r] >= 0)
        v[r] = row[h.fields[static_cast<std::size_t>(layout.field[r])].token];
    }
    if (layout.packedColor >= 0) {
      const PcdField& f = h.fields[static_cast<std::size_t>(layout.packedColor)];
      unpackColor(asciiPackedColor(row[f.token], f), v);
    }
    builder.add(v);
  }
  std::size_t extra = 0;
  while (lines.nextContent(line)) ++extra;
  if (extra > 0) {
    addNote(notes, file,
            std::to_string(extra) + " rows after the " + std::to_string(h.points) +
                " points the header declares (ignored)");
  }
  return builder.take();
}

}  // namespace

PointCloud readPcd(const fs::path& file, std::vector<std::string>* notes) {
  const std::string bytes = readFileBytes(file);
  const PcdHeader header = parsePcdHeader(file, bytes);
  const PcdLayout layout = pcdLayout(file, header);
  PointCloud cloud;
  if (header.data == "ascii") {
    cloud = readAscii(file, header, layout, bytes, notes);
  } else if (header.data == "binary") {
    cloud = readBinary(file, header, layout, bytes, notes);
  } else if (header.data == "binary_compressed") {
    cloud = readCompressed(file, header, layout, bytes);
  } else {
    throw IoError(file, "unsupported PCD DATA kind " + detail::quoted(header.data));
  }
  if (header.height > 1 && cloud.empty()) {
    throw IoError(file, "no points (every point of the organized cloud is NaN)");
  }
  checkCloud(file, cloud);
  return cloud;
}

}  // namespace pare::io
