#pragma once
// Private helpers shared by the file readers and writers in core/src/io. Not a public header.

#include <pare/error.hpp>
#include <pare/point_cloud.hpp>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pare::io::detail {

/// @throws pare::IoError when @p bytes start with a UTF-16 or UTF-32 byte-order mark (text a
///        reader would misread as binary noise).
void refuseWideText(const std::filesystem::path& file, std::string_view bytes);

/// Whole contents of @p file.
/// @throws pare::IoError: not found, a directory, a device, unreadable, larger than the memory
///         available, empty (0 bytes).
std::string readFileBytes(const std::filesystem::path& file);

/// Iterates over the lines of a text buffer ('\n' or "\r\n" endings; the '\r' is removed).
class LineReader {
public:
  /// A UTF-8 byte-order mark at the start of @p text is skipped (spreadsheets write one).
  explicit LineReader(std::string_view text, std::size_t firstLineNumber = 1)
      : text_(text), pos_(text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0), nextLineNumber_(firstLineNumber) {}
  /// Next line, or false at the end of the buffer.
  bool next(std::string_view& line);
  /// Next line that is neither blank nor a `#` comment, or false at the end.
  bool nextContent(std::string_view& line);
  /// 1-based number of the line last returned by next().
  [[nodiscard]] std::size_t lineNumber() const noexcept { return nextLineNumber_ - 1; }
  /// Bytes consumed so far (the offset of the next line).
  [[nodiscard]] std::size_t offset() const noexcept { return pos_; }

private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t nextLineNumber_;
};

[[nodiscard]] std::string_view trim(std::string_view s) noexcept;
[[nodiscard]] std::string toLower(std::string_view s);
/// Words separated by spaces and tabs.
[[nodiscard]] std::vector<std::string_view> splitWords(std::string_view s);
/// A token shortened to at most 40 characters, for error messages.
[[nodiscard]] std::string quoted(std::string_view token);

/// Parses the whole of @p token as a number ("+1.5", "-2e3", "nan", "inf" accepted).
[[nodiscard]] bool parseDouble(std::string_view token, double& value) noexcept;
/// Parses the whole of @p token as a non-negative integer.
[[nodiscard]] bool parseUnsigned(std::string_view token, std::uint64_t& value) noexcept;

/// Per-point attributes a reader can fill, in the order of CloudBuilder::add()'s values.
enum Role : int {
  RoleX,
  RoleY,
  RoleZ,
  RoleNx,
  RoleNy,
  RoleNz,
  RoleRed,
  RoleGreen,
  RoleBlue,
  RoleIntensity,
  RoleCount
};
using RoleValues = std::array<double, RoleCount>;

/// Role named by a column or property name (case-blind): x y z, nx ny nz / normal_x..., red
/// green blue / r g b, intensity / scalar_intensity / reflectance / i. -1 when none.
[[nodiscard]] int roleFromName(std::string_view name);

/// Which optional attribute groups are complete (normals need nx ny nz, colours r g b).
struct AttributeSet {
  bool normals = false;
  bool colors = false;
  bool intensity = false;
};
/// From a per-role "present" table.
[[nodiscard]] AttributeSet attributesFrom(const std::array<bool, RoleCount>& present);

/// Assembles a PointCloud from per-point RoleValues (colours already 0..255).
class CloudBuilder {
public:
  CloudBuilder(AttributeSet attributes, std::size_t expectedPoints, bool dropNonFinite = false);
  void add(const RoleValues& v);
  [[nodiscard]] PointCloud take() { return std::move(cloud_); }

private:
  AttributeSet attributes_;
  bool dropNonFinite_;
  PointCloud cloud_;
};

/// 0..255 colour channel from a stored value: float types are 0..1, 16-bit types 0..65535.
[[nodiscard]] double colorChannel(double value, bool isFloat, std::size_t byteSize) noexcept;

/// Adds "<file>: <text>" to @p notes when given (a reader's ignored rows or bytes).
void addNote(std::vector<std::string>* notes, const std::filesystem::path& file, const std::string& text);

/// @throws pare::IoError "no points" or "non-finite coordinate (NaN/Inf) at point i".
void checkCloud(const std::filesystem::path& file, const PointCloud& cloud);

/// Reads a trivially copyable value stored at @p p, swapping its bytes when @p swap.
template <typename T>
[[nodiscard]] inline T loadValue(const char* p, bool swap) noexcept {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, b.data(), sizeof(T));
  return value;
}

/// True on a little-endian host (all supported targets; checked at run time to stay portable).
[[nodiscard]] inline bool hostIsLittleEndian() noexcept {
  const std::uint16_t one = 1;
  char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace pare::io::detail
