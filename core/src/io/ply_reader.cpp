// PLY reading: ascii, binary_little_endian and binary_big_endian; the vertex element gives the
// cloud, every other element is skipped (elements after the vertex element are never parsed).

#include <pare/io/cloud_io.hpp>

#include <limits>

#include "byte_order.hpp"
#include "cloud_builder.hpp"
#include "ply_format.hpp"
#include "text_input.hpp"

namespace pare::io {

namespace {

using namespace detail;
namespace fs = std::filesystem;

constexpr std::size_t kBadItem = std::numeric_limits<std::size_t>::max();

/// Where each cloud attribute comes from in the vertex element.
struct RoleSlot {
  int property = -1;
  PlyType type = PlyType::Float32;
  bool color = false;
};

struct VertexLayout {
  std::array<RoleSlot, RoleCount> slots;
  AttributeSet attributes;
};

VertexLayout vertexLayout(const fs::path& file, const PlyElement& vertex) {
  VertexLayout layout;
  std::array<bool, RoleCount> present{};
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    const PlyProperty& p = vertex.properties[k];
    const int role = roleFromName(p.name);
    if (role < 0 || p.isList || present[static_cast<std::size_t>(role)]) continue;
    present[static_cast<std::size_t>(role)] = true;
    layout.slots[static_cast<std::size_t>(role)] = {
        static_cast<int>(k), p.type, role == RoleRed || role == RoleGreen || role == RoleBlue};
  }
  if (!present[RoleX] || !present[RoleY] || !present[RoleZ]) {
    throw IoError(file, "PLY vertex element has no x, y and z properties");
  }
  layout.attributes = attributesFrom(present);
  return layout;
}

double slotValue(const RoleSlot& slot, double raw) {
  if (!slot.color) return raw;
  return colorChannel(raw, plyTypeIsFloat(slot.type), plyTypeSize(slot.type));
}

/// Byte length of one binary item at @p p (filling @p offsets, one per property, when given), or
/// kBadItem when it overruns @p end or has a negative list count.
std::size_t layoutItem(const PlyElement& e, const char* p, const char* end, bool swap,
                       std::size_t* offsets) {
  const auto avail = static_cast<std::size_t>(end - p);
  std::size_t off = 0;
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& prop = e.properties[k];
    if (offsets) offsets[k] = off;
    if (!prop.isList) {
      off += plyTypeSize(prop.type);
      continue;
    }
    const std::size_t countBytes = plyTypeSize(prop.countType);
    if (off + countBytes > avail) return kBadItem;
    const double count = loadPlyScalar(p + off, prop.countType, swap);
    off += countBytes;
    if (count < 0.0) return kBadItem;
    // Count types are integers of at most 32 bits, so the conversion is exact.
    const auto items = static_cast<std::size_t>(count);
    const std::size_t itemBytes = plyTypeSize(prop.type);
    if (items > (avail - off) / itemBytes) return kBadItem;
    off += items * itemBytes;
  }
  return off > avail ? kBadItem : off;
}

[[noreturn]] void failTruncated(const fs::path& file, const PlyElement& e, std::uint64_t index) {
  throw IoError(file, "truncated data: PLY element '" + e.name + "' declares " +
                          std::to_string(e.count) + " items but item " + std::to_string(index) +
                          " is incomplete");
}

void checkBinaryCount(const fs::path& file, const PlyElement& e, const char* p, const char* end) {
  const std::size_t minBytes = e.minBinaryBytes();
  const auto avail = static_cast<std::size_t>(end - p);
  if (minBytes > 0 && e.count > avail / minBytes) {
    throw IoError(file, "truncated data: PLY element '" + e.name + "' declares " +
                            std::to_string(e.count) + " items (at least " +
                            std::to_string(minBytes) + " bytes each) but only " +
                            std::to_string(avail) + " bytes follow");
  }
}

const char* skipBinaryElement(const fs::path& file, const PlyElement& e, const char* p,
                              const char* end, bool swap) {
  checkBinaryCount(file, e, p, end);
  if (!e.hasLists()) return p + e.count * e.minBinaryBytes();
  for (std::uint64_t i = 0; i < e.count; ++i) {
    const std::size_t n = layoutItem(e, p, end, swap, nullptr);
    if (n == kBadItem) failTruncated(file, e, i);
    p += n;
  }
  return p;
}

PointCloud readBinaryVertices(const fs::path& file, const PlyHeader& h, std::size_t vertexIndex,
                              std::string_view bytes, std::vector<std::string>* notes) {
  const bool swap = (h.encoding == PlyEncoding::BinaryBigEndian) == hostIsLittleEndian();
  const char* p = bytes.data() + h.dataOffset;
  const char* end = bytes.data() + bytes.size();
  for (std::size_t k = 0; k < vertexIndex; ++k)
    p = skipBinaryElement(file, h.elements[k], p, end, swap);
  const PlyElement& vertex = h.elements[vertexIndex];
  const VertexLayout layout = vertexLayout(file, vertex);
  checkBinaryCount(file, vertex, p, end);
  std::vector<std::size_t> offsets(vertex.properties.size());
  const bool fixed = !vertex.hasLists();
  const std::size_t stride = fixed ? layoutItem(vertex, p, end, swap, offsets.data()) : 0;
  CloudBuilder builder(layout.attributes, static_cast<std::size_t>(vertex.count));
  RoleValues values{};
  for (std::uint64_t i = 0; i < vertex.count; ++i) {
    const std::size_t n = fixed ? stride : layoutItem(vertex, p, end, swap, offsets.data());
    if (n == kBadItem) failTruncated(file, vertex, i);
    for (std::size_t r = 0; r < RoleCount; ++r) {
      const RoleSlot& s = layout.slots[r];
      if (s.property < 0) continue;
      const double raw =
          loadPlyScalar(p + offsets[static_cast<std::size_t>(s.property)], s.type, swap);
      values[r] = slotValue(s, raw);
    }
    builder.add(values);
    p += n;
  }
  if (notes) {
    try {
      for (std::size_t k = vertexIndex + 1; k < h.elements.size(); ++k)
        p = skipBinaryElement(file, h.elements[k], p, end, swap);
      if (p < end) {
        addNote(notes, file,
                std::to_string(end - p) +
                    " bytes after the last element the header declares (ignored)");
      }
    } catch (const IoError&) {
      // A truncated element after the vertices: they are all there, and nothing else is read.
    }
  }
  return builder.take();
}

/// Next non-blank line of ascii data, or throws "truncated" for element @p e item @p index.
std::string_view nextAsciiItem(const fs::path& file, LineReader& lines, const PlyElement& e,
                               std::uint64_t index) {
  std::string_view line;
  while (lines.next(line)) {
    if (!trim(line).empty()) return line;
  }
  throw IoError(file, "truncated data: PLY element '" + e.name + "' declares " +
                          std::to_string(e.count) + " items but the file ends after " +
                          std::to_string(index));
}

/// The numbers of one ascii item and where each property starts among them.
struct AsciiItem {
  std::vector<double> values;
  std::vector<std::size_t> at;
};

void parseAsciiItem(const fs::path& file, std::size_t lineNo, std::string_view line,
                    const PlyElement& e, AsciiItem& item) {
  std::vector<double>& row = item.values;
  const auto fail = [&](const std::string& problem) {
    throw IoError(file, "line " + std::to_string(lineNo) + ": " + problem);
  };
  row.clear();
  for (const std::string_view word : splitWords(line)) {
    double v = 0.0;
    if (!parseDouble(word, v)) fail(detail::quoted(word) + " is not a number");
    row.push_back(v);
  }
  std::size_t j = 0;
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    item.at[k] = j;
    if (j >= row.size()) fail("too few values for element '" + e.name + "'");
    if (!e.properties[k].isList) {
      ++j;
      continue;
    }
    const double count = row[j];
    if (!(count >= 0.0) || count > static_cast<double>(row.size())) fail("bad list count");
    j += 1 + static_cast<std::size_t>(count);
  }
  if (j != row.size()) {
    fail("expected " + std::to_string(j) + " values for element '" + e.name + "', found " +
         std::to_string(row.size()));
  }
}

PointCloud readAsciiVertices(const fs::path& file, const PlyHeader& h, std::size_t vertexIndex,
                             std::string_view bytes, std::vector<std::string>* notes) {
  LineReader lines(bytes.substr(h.dataOffset), h.headerLines + 1);
  for (std::size_t k = 0; k < vertexIndex; ++k) {
    for (std::uint64_t i = 0; i < h.elements[k].count; ++i) {
      nextAsciiItem(file, lines, h.elements[k], i);
    }
  }
  const PlyElement& vertex = h.elements[vertexIndex];
  const VertexLayout layout = vertexLayout(file, vertex);
  // Each value takes at least one character and one separator.
  const std::size_t minBytes = 2 * vertex.properties.size() - 1;
  const std::size_t avail = bytes.size() - h.dataOffset - lines.offset();
  if (vertex.count > avail / minBytes + 1) {
    throw IoError(file, "truncated data: PLY header declares " + std::to_string(vertex.count) +
                            " vertices but only " + std::to_string(avail) + " bytes follow");
  }
  CloudBuilder builder(layout.attributes, static_cast<std::size_t>(vertex.count));
  AsciiItem item;
  item.at.resize(vertex.properties.size());
  RoleValues values{};
  for (std::uint64_t i = 0; i < vertex.count; ++i) {
    const std::string_view line = nextAsciiItem(file, lines, vertex, i);
    parseAsciiItem(file, lines.lineNumber(), line, vertex, item);
    for (std::size_t r = 0; r < RoleCount; ++r) {
      const RoleSlot& s = layout.slots[r];
      if (s.property < 0) continue;
      values[r] = slotValue(s, item.values[item.at[static_cast<std::size_t>(s.property)]]);
    }
    builder.add(values);
  }
  if (notes) {
    try {
      for (std::size_t k = vertexIndex + 1; k < h.elements.size(); ++k) {
        for (std::uint64_t i = 0; i < h.elements[k].count; ++i)
          nextAsciiItem(file, lines, h.elements[k], i);
      }
      std::size_t extra = 0;
      std::string_view line;
      while (lines.next(line)) extra += trim(line).empty() ? 0 : 1;
      if (extra > 0) {
        addNote(notes, file,
                std::to_string(extra) + " rows after the " + std::to_string(vertex.count) +
                    " vertices (and other elements) the header declares (ignored)");
      }
    } catch (const IoError&) {
      // A truncated element after the vertices: they are all there, and nothing else is read.
    }
  }
  return builder.take();
}

}  // namespace

PointCloud readPly(const fs::path& file, std::vector<std::string>* notes) {
  const std::string bytes = readFileBytes(file);
  const PlyHeader header = parsePlyHeader(file, bytes);
  std::size_t vertexIndex = header.elements.size();
  for (std::size_t k = 0; k < header.elements.size(); ++k) {
    if (header.elements[k].name == "vertex") {
      vertexIndex = k;
      break;
    }
  }
  if (vertexIndex == header.elements.size()) throw IoError(file, "PLY file has no vertex element");
  if (header.elements[vertexIndex].count == 0) throw IoError(file, "no points (0 vertices)");
  PointCloud cloud = header.encoding == PlyEncoding::Ascii
                         ? readAsciiVertices(file, header, vertexIndex, bytes, notes)
                         : readBinaryVertices(file, header, vertexIndex, bytes, notes);
  checkCloud(file, cloud);
  return cloud;
}

}  // namespace pare::io
