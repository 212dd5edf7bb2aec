#include "text_input.hpp"

#include <pare/system_memory.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>

namespace pare::io::detail {

namespace fs = std::filesystem;

std::string readFileBytes(const fs::path& file) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw IoError(file, "cannot access: " + ec.message());
  if (ec || !fs::exists(status)) throw IoError(file, "file not found");
  if (fs::is_directory(status)) throw IoError(file, "is a directory, not a file");
  // A device (/dev/zero, /dev/urandom) never ends; a pipe is read to its end, within memory.
  if (fs::is_character_file(status) || fs::is_block_file(status) || fs::is_socket(status)) {
    throw IoError(file, "is a device or socket, not a file of points");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw IoError(file, std::string("cannot open file for reading: ") + std::strerror(errno));
  const double budget = availableMemoryBytes();
  std::string bytes;
  const auto size = fs::file_size(file, ec);
  try {
    if (!ec && size > 0) {
      if (budget > 0.0 && static_cast<double>(size) > budget) {
        throw IoError(file, "out of memory: the file has " + std::to_string(size) +
                                " bytes, more than the " +
                                std::to_string(static_cast<std::uintmax_t>(budget)) +
                                " bytes of memory available");
      }
      bytes.resize(static_cast<std::size_t>(size));
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      bytes.resize(static_cast<std::size_t>(in.gcount()));
    } else {
      constexpr std::size_t kChunk = 1 << 20;
      std::vector<char> chunk(kChunk);
      while (in.read(chunk.data(), static_cast<std::streamsize>(kChunk)) || in.gcount() > 0) {
        bytes.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
        if (budget > 0.0 && static_cast<double>(bytes.size()) > budget) {
          throw IoError(file, "out of memory: the stream goes on past the " +
                                  std::to_string(static_cast<std::uintmax_t>(budget)) +
                                  " bytes of memory available");
        }
      }
    }
  } catch (const std::bad_alloc&) {
    throw IoError(file, "out of memory (" + std::to_string(!ec ? size : bytes.size()) +
                            " bytes needed to read it)");
  }
  if (in.bad()) throw IoError(file, "read error");
  if (bytes.empty()) throw IoError(file, "file is empty (0 bytes)");
  return bytes;
}

void refuseWideText(const fs::path& file, std::string_view bytes) {
  const auto starts = [&bytes](std::string_view mark) {
    return bytes.substr(0, mark.size()) == mark;
  };
  if (starts(std::string_view("\xFF\xFE", 2)) || starts(std::string_view("\xFE\xFF", 2)) ||
      starts(std::string_view("\x00\x00\xFE\xFF", 4))) {
    throw IoError(file,
                  "UTF-16/UTF-32 text (byte-order mark at the start): save it as UTF-8 or ASCII");
  }
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t newline = text_.find('\n', pos_);
  const std::size_t stop = newline == std::string_view::npos ? text_.size() : newline;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = newline == std::string_view::npos ? text_.size() : newline + 1;
  ++nextLineNumber_;
  return true;
}

bool LineReader::nextContent(std::string_view& line) {
  while (next(line)) {
    const std::string_view t = trim(line);
    if (!t.empty() && t.front() != '#') return true;
  }
  return false;
}

std::string_view trim(std::string_view s) noexcept {
  const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::string toLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::vector<std::string_view> splitWords(std::string_view s) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) words.push_back(s.substr(start, i - start));
  }
  return words;
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  out += token.size() > kMax ? std::string(token.substr(0, kMax)) + "..." : std::string(token);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  }
  return out + "'";
}

bool parseDouble(std::string_view token, double& value) noexcept {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    // Too small or too large for a double: decide from the exponent sign.
    const std::string_view t(first, static_cast<std::size_t>(last - first));
    const std::size_t e = t.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < t.size() && t[e + 1] == '-';
    const bool negative = t.front() == '-';
    value = tiny ? 0.0 : std::numeric_limits<double>::infinity();
    if (negative) value = -value;
    return true;
  }
  return ec == std::errc();
}

bool parseUnsigned(std::string_view token, std::uint64_t& value) noexcept {
  if (token.empty()) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

}  // namespace pare::io::detail
