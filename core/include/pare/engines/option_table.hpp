#pragma once
/// @file option_table.hpp
/// @brief The options of one engine config, each bound to its field: one entry gives the
///        option's spec (for the CLI, the dialog, the workspace and `pare engines --json`) and
///        how its value reaches the config, and the default is read from the config itself.

#include <pare/engines/catalogue.hpp>

#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pare {

template <class Config>
class OptionTable {
public:
  using Apply = std::function<void(Config&, const OptionValue&)>;

  /// @brief An option bound to @p member; its default is the member's value in Config{} unless
  ///        @p defaultValue is given (a front-end default that differs from the config's).
  template <class Field>
  OptionTable& field(OptionSpec spec, Field Config::*member,
                     std::optional<OptionValue> defaultValue = {}) {
    spec.defaultValue = defaultValue ? *defaultValue : asValue(Config{}.*member);
    return custom(std::move(spec),
                  [member](Config& c, const OptionValue& v) { assign(c.*member, v); });
  }

  /// @brief An option with its own way into the config (spec.defaultValue must be set).
  OptionTable& custom(OptionSpec spec, Apply apply) {
    specs_.push_back(std::move(spec));
    apply_.push_back(std::move(apply));
    return *this;
  }

  [[nodiscard]] const std::vector<OptionSpec>& specs() const noexcept { return specs_; }

  /// @brief Config{} with every option applied: its value in @p values, else its default.
  [[nodiscard]] Config build(const OptionValues& values) const {
    Config c;
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      const auto it = values.find(specs_[i].key);
      apply_[i](c, it != values.end() ? it->second : specs_[i].defaultValue);
    }
    return c;
  }

private:
  template <class Field>
  static OptionValue asValue(const Field& v) {
    if constexpr (std::is_same_v<Field, bool>) {
      return v;
    } else if constexpr (std::is_integral_v<Field>) {
      return static_cast<std::int64_t>(v);
    } else if constexpr (std::is_floating_point_v<Field>) {
      return static_cast<double>(v);
    } else {
      return std::string(v);
    }
  }

  template <class Field>
  static void assign(Field& field, const OptionValue& v) {
    if constexpr (std::is_same_v<Field, bool>) {
      field = optionBool(v);
    } else if constexpr (std::is_integral_v<Field>) {
      field = static_cast<Field>(optionInt(v));
    } else if constexpr (std::is_floating_point_v<Field>) {
      field = static_cast<Field>(optionDouble(v));
    } else {
      field = optionText(v);
    }
  }

  std::vector<OptionSpec> specs_;
  std::vector<Apply> apply_;
};

}  // namespace pare
