#include "args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace pare::cli {

Args::Args(const std::vector<std::string>& argv, const ArgSpec& spec) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a;
      std::optional<std::string> inlineValue;
      if (const auto eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        inlineValue = a.substr(eq + 1);
      }
      if (spec.flags.count(name) && !inlineValue) {
        flags_.insert(name);
      } else if (spec.valueOptions.count(name)) {
        if (inlineValue) {
          values_[name] = *inlineValue;
        } else if (i + 1 < argv.size()) {
          values_[name] = argv[++i];
        } else {
          throw UsageError{"option " + name + " needs a value"};
        }
      } else {
        throw UsageError{"unknown option " + name + " (see --help)"};
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::value(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

std::optional<double> Args::number(const std::string& name) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno != 0 || !std::isfinite(d)) {
    throw UsageError{"option " + name + " expects a number, got '" + *v + "'"};
  }
  return d;
}

std::optional<long> Args::integer(const std::string& name) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno != 0) {
    throw UsageError{"option " + name + " expects an integer, got '" + *v + "'"};
  }
  return n;
}

}  // namespace pare::cli
