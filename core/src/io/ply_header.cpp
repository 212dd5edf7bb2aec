#include "byte_order.hpp"
#include "ply_format.hpp"
#include "text_input.hpp"

namespace pare::io::detail {

namespace {

bool plyTypeFromName(std::string_view name, PlyType& type) {
  struct Entry {
    const char* name;
    PlyType type;
  };
  static const Entry kTypes[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& e : kTypes) {
    if (name == e.name) {
      type = e.type;
      return true;
    }
  }
  return false;
}

/// Header parsing state: the line number for messages and the header being filled.
struct HeaderParser {
  const std::filesystem::path& file;
  PlyHeader header;
  bool sawFormat = false;

  [[noreturn]] void fail(std::size_t line, const std::string& problem) const {
    throw IoError(file, "PLY header line " + std::to_string(line) + ": " + problem);
  }

  PlyType type(std::size_t line, std::string_view name) const {
    PlyType t{};
    if (!plyTypeFromName(name, t)) fail(line, "unknown property type " + detail::quoted(name));
    return t;
  }

  void format(std::size_t line, const std::vector<std::string_view>& w) {
    if (w.size() != 3) fail(line, "malformed format line");
    if (w[1] == "ascii") {
      header.encoding = PlyEncoding::Ascii;
    } else if (w[1] == "binary_little_endian") {
      header.encoding = PlyEncoding::BinaryLittleEndian;
    } else if (w[1] == "binary_big_endian") {
      header.encoding = PlyEncoding::BinaryBigEndian;
    } else {
      fail(line, "unknown format " + detail::quoted(w[1]));
    }
    if (w[2] != "1.0") fail(line, "unsupported PLY version " + detail::quoted(w[2]));
    sawFormat = true;
  }

  void element(std::size_t line, const std::vector<std::string_view>& w) {
    PlyElement e;
    if (w.size() != 3 || !parseUnsigned(w[2], e.count)) fail(line, "malformed element line");
    e.name = std::string(w[1]);
    header.elements.push_back(std::move(e));
  }

  void property(std::size_t line, const std::vector<std::string_view>& w) {
    if (header.elements.empty()) fail(line, "property before any element");
    PlyProperty p;
    if (w.size() == 5 && w[1] == "list") {
      p.isList = true;
      p.countType = type(line, w[2]);
      if (plyTypeIsFloat(p.countType)) fail(line, "list count type must be an integer type");
      p.type = type(line, w[3]);
      p.name = std::string(w[4]);
    } else if (w.size() == 3) {
      p.type = type(line, w[1]);
      p.name = std::string(w[2]);
    } else {
      fail(line, "malformed property line");
    }
    header.elements.back().properties.push_back(std::move(p));
  }

  /// Returns true at end_header.
  bool line(std::size_t number, std::string_view text) {
    const auto w = splitWords(text);
    if (w.empty()) return false;
    if (w[0] == "comment" || w[0] == "obj_info") return false;
    if (w[0] == "format") {
      format(number, w);
    } else if (w[0] == "element") {
      element(number, w);
    } else if (w[0] == "property") {
      property(number, w);
    } else if (w[0] == "end_header") {
      return true;
    } else {
      fail(number, "unknown keyword " + detail::quoted(w[0]));
    }
    return false;
  }
};

}  // namespace

bool PlyElement::hasLists() const {
  for (const auto& p : properties) {
    if (p.isList) return true;
  }
  return false;
}

std::size_t PlyElement::minBinaryBytes() const {
  std::size_t bytes = 0;
  for (const auto& p : properties) bytes += plyTypeSize(p.isList ? p.countType : p.type);
  return bytes;
}

std::size_t plyTypeSize(PlyType type) noexcept {
  switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

bool plyTypeIsFloat(PlyType type) noexcept {
  return type == PlyType::Float32 || type == PlyType::Float64;
}

double loadPlyScalar(const char* p, PlyType type, bool swap) noexcept {
  switch (type) {
    case PlyType::Int8:
      return loadValue<std::int8_t>(p, false);
    case PlyType::UInt8:
      return loadValue<std::uint8_t>(p, false);
    case PlyType::Int16:
      return loadValue<std::int16_t>(p, swap);
    case PlyType::UInt16:
      return loadValue<std::uint16_t>(p, swap);
    case PlyType::Int32:
      return loadValue<std::int32_t>(p, swap);
    case PlyType::UInt32:
      return loadValue<std::uint32_t>(p, swap);
    case PlyType::Float32:
      return loadValue<float>(p, swap);
    case PlyType::Float64:
      return loadValue<double>(p, swap);
  }
  return 0.0;
}

PlyHeader parsePlyHeader(const std::filesystem::path& file, std::string_view bytes) {
  LineReader lines(bytes);
  std::string_view text;
  if (!lines.next(text) || trim(text) != "ply") {
    throw IoError(file, "not a PLY file (the first line is not 'ply')");
  }
  HeaderParser parser{file, PlyHeader{}};
  bool ended = false;
  while (!ended && lines.next(text)) ended = parser.line(lines.lineNumber(), trim(text));
  if (!ended) throw IoError(file, "PLY header has no end_header line (truncated or not PLY)");
  if (!parser.sawFormat) throw IoError(file, "PLY header has no format line");
  parser.header.dataOffset = lines.offset();
  parser.header.headerLines = lines.lineNumber();
  return std::move(parser.header);
}

}  // namespace pare::io::detail
