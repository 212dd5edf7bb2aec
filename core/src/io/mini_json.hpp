#pragma once
// A small JSON parser (RFC 8259 values) for transform files. Not a public header.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pare::io::detail {

struct JsonValue {
  enum class Kind { Null, Bool, Number, String, Array, Object };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;                            ///< arrays
  std::vector<std::pair<std::string, JsonValue>> members;  ///< objects, in file order

  /// Member @p key of an object, or nullptr.
  [[nodiscard]] const JsonValue* find(std::string_view key) const;
};

/// Thrown by parseJson(); what() says what is wrong and at which line.
class JsonError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Parses one JSON document (nesting depth limited to 64).
/// @throws JsonError on a syntax error or trailing garbage.
[[nodiscard]] JsonValue parseJson(std::string_view text);

}  // namespace pare::io::detail
