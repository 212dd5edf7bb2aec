#pragma once
/// @file catalogue.hpp
/// @brief The engines and their options as data. The CLI (parser and help), the workbench
///        (settings dialog, workspace file) and `pare engines --json` all loop over one
///        Catalogue, so a default or a range is written once. Adding an option is one entry
///        in the engine's table (catalogue.cpp; PARE-Net's in pare_learned).

#include <pare/engines/fpfh_ransac.hpp>
#include <pare/engines/icp.hpp>
#include <pare/registration/engine.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace pare {

enum class OptionType { Bool, Int, Double, Choice, Text, File };
[[nodiscard]] const char* toString(OptionType type) noexcept;

/// @brief A value of one option: bool, integer, number or text (Choice, Text and File).
using OptionValue = std::variant<bool, std::int64_t, double, std::string>;

/// @brief One engine setting.
struct OptionSpec {
  std::string key;  ///< unique within its engine; the workspace file's key: "voxel_size"
  /// CLI flag ("--voxel"); several engines may share one (it sets each). For a Bool, the switch
  /// that sets the non-default value ("--no-mutual"). Empty: not on the command line.
  std::string flag;
  std::string label;  ///< the settings dialog's label
  OptionType type = OptionType::Double;
  OptionValue defaultValue;
  std::string unit;      ///< "m" or empty
  double minimum = 0.0;  ///< Int and Double, inclusive
  double maximum = 0.0;
  std::vector<std::string> choices;  ///< Choice
  std::string help;
  /// Bool, CLI only: when this flag is given and the option is not set, the option takes the
  /// non-default value (an explicit `--voxel` switches the voxel adaptation off).
  std::string cliOffWhenGiven;
  /// Key of a Bool of the same engine without which this option does nothing (the dialog
  /// greys it out).
  std::string enabledBy;

  /// @brief The spec of an option; the setters below add the rest, e.g.
  ///        `OptionSpec::make("voxel_size", "--voxel", "Voxel size", OptionType::Double,
  ///        "...").in("m").range(1e-4, 100)`.
  [[nodiscard]] static OptionSpec make(std::string key, std::string flag, std::string label,
                                       OptionType type, std::string help);
  OptionSpec& in(std::string unitName);
  OptionSpec& range(double lo, double hi);
  OptionSpec& oneOf(std::vector<std::string> names);
  OptionSpec& byDefault(OptionValue value);
  OptionSpec& offWhenGiven(std::string otherFlag);
  OptionSpec& needs(std::string boolKey);
};

/// @brief Option values by key; an absent key has its default.
using OptionValues = std::map<std::string, OptionValue>;

/// @brief Which engine runs and the options set for each engine (by engine name).
struct EngineSettings {
  std::string engine;  ///< empty: Catalogue::defaultEngine()
  std::map<std::string, OptionValues> values;

  /// @brief The values set for @p engineName (empty when none).
  [[nodiscard]] const OptionValues& of(const std::string& engineName) const;
  [[nodiscard]] bool operator==(const EngineSettings& other) const {
    return engine == other.engine && values == other.values;
  }
  [[nodiscard]] bool operator!=(const EngineSettings& other) const { return !(*this == other); }
};

struct EngineSpec;
class Catalogue;

/// @brief Builds an engine from the settings (its own values and those of the engines it uses).
/// @throws pare::InvalidInput for invalid settings.
using EngineMaker = std::function<std::unique_ptr<Engine>(const Catalogue&, const EngineSettings&)>;

/// @brief One engine of the catalogue.
struct EngineSpec {
  std::string name;     ///< "fpfh"
  std::string title;    ///< "FPFH + RANSAC"
  std::string summary;  ///< one line: what it does and when to use it
  /// Engines whose options this one reads too (auto: parenet and fpfh).
  std::vector<std::string> uses;
  std::vector<OptionSpec> options;
  EngineMaker make;
  /// Problems of a set of values beyond each option's range (the config's own validate()).
  std::function<std::vector<std::string>(const OptionValues&)> problems;

  /// @brief The option @p key, or nullptr.
  [[nodiscard]] const OptionSpec* option(const std::string& key) const;
};

/// @brief The engines in menu order, with the rule that picks one when none is named.
class Catalogue {
public:
  void add(EngineSpec engine);
  /// @brief The rule for the default engine (it may look at the settings, e.g. a model file).
  void setDefaultRule(std::function<std::string(const EngineSettings&)> rule,
                      std::string description);

  [[nodiscard]] const std::vector<EngineSpec>& engines() const noexcept { return engines_; }
  [[nodiscard]] std::vector<std::string> names() const;
  /// @throws pare::InvalidInput naming the known engines.
  [[nodiscard]] const EngineSpec& engine(const std::string& name) const;
  [[nodiscard]] const EngineSpec* find(const std::string& name) const;
  [[nodiscard]] std::string defaultEngine(const EngineSettings& settings) const;
  [[nodiscard]] const std::string& defaultRuleDescription() const noexcept {
    return defaultRuleText_;
  }
  /// @brief settings.engine, or the default engine when it is empty.
  [[nodiscard]] std::string engineName(const EngineSettings& settings) const;

  /// @brief The value of @p key for @p engineName: as set, else its default.
  /// @throws pare::InvalidInput for an unknown engine or key.
  [[nodiscard]] OptionValue value(const EngineSettings& settings, const std::string& engineName,
                                  const std::string& key) const;
  /// @brief Sets a value after checking its type and range; a value equal to the default is
  ///        stored as unset (settings then follow the defaults of a later version).
  /// @throws pare::InvalidInput naming the engine, the option and the problem.
  void set(EngineSettings& settings, const std::string& engineName, const std::string& key,
           const OptionValue& value) const;
  /// @brief Every value's type and range, then each engine's own problems ("fpfh: ...").
  [[nodiscard]] std::vector<std::string> problems(const EngineSettings& settings) const;

  /// @brief The engine settings.engine names (or the default one).
  /// @throws pare::InvalidInput for an unknown engine or invalid settings.
  [[nodiscard]] std::unique_ptr<Engine> make(const EngineSettings& settings) const;

  /// @brief `{"default_engine": {...}, "engines": [{"name", "title", "summary", "uses",
  ///        "options": [{"key", "flag", "type", "default", "unit", "min", "max", "choices",
  ///        "label", "help"}]}]}`, for `pare engines --json`.
  [[nodiscard]] std::string json() const;

private:
  std::vector<EngineSpec> engines_;
  std::function<std::string(const EngineSettings&)> defaultRule_;
  std::string defaultRuleText_;
};

/// @brief The value @p text gives option @p spec (a Bool takes true/false/1/0/on/off).
/// @throws pare::InvalidInput ("not a number", out of range, not one of the choices).
[[nodiscard]] OptionValue parseOptionValue(const OptionSpec& spec, const std::string& text);
/// @brief Whether @p value has @p spec's type (an integer passes for a Double) and range.
/// @throws pare::InvalidInput saying what is wrong (without the option's name).
[[nodiscard]] OptionValue checkedOptionValue(const OptionSpec& spec, const OptionValue& value);
/// @brief "0.05", "true", "point-to-plane".
[[nodiscard]] std::string toString(const OptionValue& value);

/// @brief Typed reads of a checked value (Double accepts an integer).
[[nodiscard]] bool optionBool(const OptionValue& value);
[[nodiscard]] std::int64_t optionInt(const OptionValue& value);
[[nodiscard]] double optionDouble(const OptionValue& value);
[[nodiscard]] const std::string& optionText(const OptionValue& value);

/// @brief FPFH + RANSAC and ICP; pare_learned's engineCatalogue() adds PARE-Net and auto.
///        Default engine: fpfh.
[[nodiscard]] Catalogue classicalCatalogue();
/// @brief The specs of the classical engines, to build a larger catalogue from.
[[nodiscard]] EngineSpec fpfhEngineSpec();
[[nodiscard]] EngineSpec icpEngineSpec();

/// @brief The configs the catalogue's values make (unset values: the catalogue's defaults,
///        which adapt the voxel to the clouds' scale).
[[nodiscard]] FpfhRansacConfig fpfhConfig(const OptionValues& values);
[[nodiscard]] IcpConfig icpConfig(const OptionValues& values);

}  // namespace pare
