#include "mini_json.hpp"
#include <algorithm>
#include <cctype>
#include "text_input.hpp"

namespace pare::io::detail {

namespace {

constexpr int kMaxDepth = 64;

class JsonParser {
public:
  explicit JsonParser(std::string_view text) : text_(text) {}

  JsonValue document() {
    JsonValue v = value(0);
    skipSpace();
    if (pos_ != text_.size()) fail("unexpected text after the JSON value");
    return v;
  }

private:
  [[noreturn]] void fail(const std::string& problem) const {
    const auto line = 1 + std::count(text_.begin(), text_.begin() + static_cast<long>(pos_), '\n');
    throw JsonError("invalid JSON at line " + std::to_string(line) + ": " + problem);
  }

  void skipSpace() {
    while (pos_ < text_.size() &&
           std::string_view(" \t\r\n").find(text_[pos_]) != std::string_view::npos) {
      ++pos_;
    }
  }

  bool consume(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  JsonValue value(int depth) {
    if (depth > kMaxDepth) fail("nesting deeper than 64 levels");
    skipSpace();
    if (pos_ >= text_.size()) fail("unexpected end of text");
    JsonValue v;
    const char c = text_[pos_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') {
      v.kind = JsonValue::Kind::String;
      v.text = string();
    } else if (consume("true")) {
      v.kind = JsonValue::Kind::Bool;
      v.boolean = true;
    } else if (consume("false")) {
      v.kind = JsonValue::Kind::Bool;
    } else if (consume("null")) {
      v.kind = JsonValue::Kind::Null;
    } else {
      v.kind = JsonValue::Kind::Number;
      v.number = number();
    }
    return v;
  }

  double number() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           std::string_view("+-.eE0123456789").find(text_[pos_]) != std::string_view::npos) {
      ++pos_;
    }
    double v = 0.0;
    const std::string_view token = text_.substr(start, pos_ - start);
    if (token.empty() || token.front() == '+' || !parseDouble(token, v)) {
      pos_ = start;
      fail("expected a value, found " + detail::quoted(text_.substr(start, 12)));
    }
    return v;
  }

  void appendUtf8(std::string& out, unsigned long cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  void escape(std::string& out) {
    if (pos_ >= text_.size()) fail("unterminated string");
    const char e = text_[pos_++];
    const std::string_view simple = "\"\\/bfnrt";
    const std::string_view meaning = "\"\\/\b\f\n\r\t";
    const std::size_t k = simple.find(e);
    if (k != std::string_view::npos) {
      out += meaning[k];
      return;
    }
    if (e != 'u' || pos_ + 4 > text_.size()) fail("bad escape in string");
    unsigned long cp = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = text_[pos_++];
      const auto digit =
          std::string_view("0123456789abcdef").find(static_cast<char>(std::tolower(h)));
      if (digit == std::string_view::npos) fail("bad \\u escape in string");
      cp = cp * 16 + digit;
    }
    appendUtf8(out, cp);  // surrogate halves are kept as-is: keys we look up are ASCII
  }

  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    while (true) {
      if (pos_ >= text_.size()) fail("unterminated string");
      const char c = text_[pos_++];
      if (c == '"') return out;
      if (c == '\\') {
        escape(out);
      } else {
        out += c;
      }
    }
  }

  JsonValue array(int depth) {
    JsonValue v;
    v.kind = JsonValue::Kind::Array;
    ++pos_;
    skipSpace();
    if (consume("]")) return v;
    while (true) {
      v.items.push_back(value(depth + 1));
      skipSpace();
      if (consume("]")) return v;
      if (!consume(",")) fail("expected ',' or ']' in array");
    }
  }

  JsonValue object(int depth) {
    JsonValue v;
    v.kind = JsonValue::Kind::Object;
    ++pos_;
    skipSpace();
    if (consume("}")) return v;
    while (true) {
      skipSpace();
      if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a quoted key in object");
      std::string key = string();
      skipSpace();
      if (!consume(":")) fail("expected ':' after key \"" + key + "\"");
      v.members.emplace_back(std::move(key), value(depth + 1));
      skipSpace();
      if (consume("}")) return v;
      if (!consume(",")) fail("expected ',' or '}' in object");
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

const JsonValue* JsonValue::find(std::string_view key) const {
  for (const auto& [name, value] : members) {
    if (name == key) return &value;
  }
  return nullptr;
}

JsonValue parseJson(std::string_view text) { return JsonParser(text).document(); }

}  // namespace pare::io::detail
