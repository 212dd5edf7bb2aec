#pragma once
// Minimal command-line parsing for the pare verbs: positionals, `--name value` options and flags.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace pare::cli {

/// Thrown for any command-line problem; main() prints it as one line and exits 2.
struct UsageError {
  std::string message;
};

struct ArgSpec {
  std::set<std::string> valueOptions;  ///< e.g. "--engine"
  std::set<std::string> flags;         ///< e.g. "--quiet"
};

class Args {
public:
  Args(const std::vector<std::string>& argv, const ArgSpec& spec);
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }
  [[nodiscard]] bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  [[nodiscard]] std::optional<std::string> value(const std::string& name) const;
  [[nodiscard]] std::string value(const std::string& name, const std::string& fallback) const;
  [[nodiscard]] std::optional<double> number(const std::string& name) const;
  [[nodiscard]] std::optional<long> integer(const std::string& name) const;

private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace pare::cli
