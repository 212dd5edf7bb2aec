#pragma once
/// @file csv.hpp
/// @brief One CSV field as RFC 4180 writes it: quoted (inner quotes doubled) when it holds a
///        comma, a quote or a line break, else as it is.

#include <string>

namespace pare::io {

[[nodiscard]] inline std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace pare::io
