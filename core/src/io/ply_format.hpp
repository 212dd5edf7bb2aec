#pragma once
// PLY header model and scalar-type helpers shared by the PLY reader and its header parser.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pare::io::detail {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< value type (item type for lists)
  bool isList = false;
  PlyType countType = PlyType::UInt8;  ///< lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  [[nodiscard]] bool hasLists() const;
  /// Bytes of one item when every property is a scalar; the minimum bytes of one item otherwise.
  [[nodiscard]] std::size_t minBinaryBytes() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  std::size_t dataOffset = 0;  ///< first byte after the end_header line
  std::size_t headerLines = 0;
};

[[nodiscard]] std::size_t plyTypeSize(PlyType type) noexcept;
[[nodiscard]] bool plyTypeIsFloat(PlyType type) noexcept;

/// Reads the value at @p p as a double (binary data; swaps bytes when @p swap).
[[nodiscard]] double loadPlyScalar(const char* p, PlyType type, bool swap) noexcept;

/// Parses the header of a PLY file.
/// @throws pare::IoError: no 'ply' magic, unknown format/type/keyword, no end_header.
[[nodiscard]] PlyHeader parsePlyHeader(const std::filesystem::path& file, std::string_view bytes);

}  // namespace pare::io::detail
