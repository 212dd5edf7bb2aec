#pragma once
// Private (core/src/io): reading files as text — whole-file bytes, lines, tokens and numbers.

#include <pare/error.hpp>

#include <cstddef>
#include <cstdint>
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
      : text_(text),
        pos_(text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0),
        nextLineNumber_(firstLineNumber) {}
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

}  // namespace pare::io::detail
