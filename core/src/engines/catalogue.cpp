#include <pare/engines/catalogue.hpp>
#include <pare/engines/option_table.hpp>
#include <pare/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace pare {

const char* toString(OptionType type) noexcept {
  switch (type) {
    case OptionType::Bool:
      return "bool";
    case OptionType::Int:
      return "int";
    case OptionType::Double:
      return "double";
    case OptionType::Choice:
      return "choice";
    case OptionType::Text:
      return "text";
    case OptionType::File:
      return "file";
  }
  return "?";
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string rangeText(const OptionSpec& s) {
  return s.type == OptionType::Int
             ? std::to_string(static_cast<std::int64_t>(s.minimum)) + " and " +
                   std::to_string(static_cast<std::int64_t>(s.maximum))
             : number(s.minimum) + " and " + number(s.maximum);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool sameValue(const OptionValue& a, const OptionValue& b) {
  if (std::holds_alternative<double>(a) && std::holds_alternative<double>(b)) {
    const double x = std::get<double>(a), y = std::get<double>(b);
    return std::abs(x - y) <= 1e-9 * std::max({1.0, std::abs(x), std::abs(y)});
  }
  return a == b;
}

}  // namespace

bool optionBool(const OptionValue& v) { return std::get<bool>(v); }
std::int64_t optionInt(const OptionValue& v) { return std::get<std::int64_t>(v); }
double optionDouble(const OptionValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
const std::string& optionText(const OptionValue& v) { return std::get<std::string>(v); }

std::string toString(const OptionValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return number(*d);
  return std::get<std::string>(v);
}

OptionValue checkedOptionValue(const OptionSpec& s, const OptionValue& value) {
  switch (s.type) {
    case OptionType::Bool:
      if (!std::holds_alternative<bool>(value)) throw InvalidInput("must be true or false");
      return value;
    case OptionType::Int: {
      const auto* i = std::get_if<std::int64_t>(&value);
      const auto* d = std::get_if<double>(&value);
      if (i == nullptr && (d == nullptr || std::floor(*d) != *d || std::abs(*d) > 9e15)) {
        throw InvalidInput("must be a whole number");
      }
      const std::int64_t n = i != nullptr ? *i : static_cast<std::int64_t>(*d);
      if (static_cast<double>(n) < s.minimum || static_cast<double>(n) > s.maximum) {
        throw InvalidInput("must be between " + rangeText(s) + " (got " + std::to_string(n) + ")");
      }
      return n;
    }
    case OptionType::Double: {
      if (std::holds_alternative<bool>(value) || std::holds_alternative<std::string>(value)) {
        throw InvalidInput("must be a number");
      }
      const double d = optionDouble(value);
      if (!std::isfinite(d) || d < s.minimum || d > s.maximum) {
        throw InvalidInput("must be between " + rangeText(s) +
                           (s.unit.empty() ? "" : " " + s.unit) + " (got " + number(d) + ")");
      }
      return d;
    }
    case OptionType::Choice: {
      const auto* t = std::get_if<std::string>(&value);
      if (t == nullptr || std::find(s.choices.begin(), s.choices.end(), *t) == s.choices.end()) {
        std::string known;
        for (const auto& c : s.choices) known += (known.empty() ? "" : ", ") + c;
        throw InvalidInput("must be one of " + known + (t != nullptr ? " (got '" + *t + "')" : ""));
      }
      return value;
    }
    case OptionType::Text:
    case OptionType::File:
      if (!std::holds_alternative<std::string>(value)) throw InvalidInput("must be text");
      return value;
  }
  return value;
}

OptionValue parseOptionValue(const OptionSpec& s, const std::string& text) {
  switch (s.type) {
    case OptionType::Bool: {
      const std::string t = lower(text);
      if (t == "true" || t == "1" || t == "on" || t == "yes") return true;
      if (t == "false" || t == "0" || t == "off" || t == "no") return false;
      throw InvalidInput("must be true or false (got '" + text + "')");
    }
    case OptionType::Int: {
      std::int64_t n = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, n);
      if (text.empty() || ec != std::errc{} || ptr != end)
        throw InvalidInput("must be a whole number (got '" + text + "')");
      return checkedOptionValue(s, n);
    }
    case OptionType::Double: {
      char* end = nullptr;
      const double d = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(d)) {
        throw InvalidInput("must be a number (got '" + text + "')");
      }
      return checkedOptionValue(s, d);
    }
    case OptionType::Choice:
    case OptionType::Text:
    case OptionType::File:
      return checkedOptionValue(s, text);
  }
  return text;
}

OptionSpec OptionSpec::make(std::string key, std::string flag, std::string label, OptionType type,
                            std::string help) {
  OptionSpec s;
  s.key = std::move(key);
  s.flag = std::move(flag);
  s.label = std::move(label);
  s.type = type;
  s.help = std::move(help);
  return s;
}

OptionSpec& OptionSpec::in(std::string unitName) {
  unit = std::move(unitName);
  return *this;
}

OptionSpec& OptionSpec::range(double lo, double hi) {
  minimum = lo;
  maximum = hi;
  return *this;
}

OptionSpec& OptionSpec::oneOf(std::vector<std::string> names) {
  choices = std::move(names);
  return *this;
}

OptionSpec& OptionSpec::byDefault(OptionValue value) {
  defaultValue = std::move(value);
  return *this;
}

OptionSpec& OptionSpec::offWhenGiven(std::string otherFlag) {
  cliOffWhenGiven = std::move(otherFlag);
  return *this;
}

OptionSpec& OptionSpec::needs(std::string boolKey) {
  enabledBy = std::move(boolKey);
  return *this;
}

const OptionValues& EngineSettings::of(const std::string& engineName) const {
  static const OptionValues none;
  const auto it = values.find(engineName);
  return it != values.end() ? it->second : none;
}

const OptionSpec* EngineSpec::option(const std::string& key) const {
  for (const auto& o : options) {
    if (o.key == key) return &o;
  }
  return nullptr;
}

void Catalogue::add(EngineSpec engine) { engines_.push_back(std::move(engine)); }

void Catalogue::setDefaultRule(std::function<std::string(const EngineSettings&)> rule,
                               std::string description) {
  defaultRule_ = std::move(rule);
  defaultRuleText_ = std::move(description);
}

std::vector<std::string> Catalogue::names() const {
  std::vector<std::string> n;
  for (const auto& e : engines_) n.push_back(e.name);
  return n;
}

const EngineSpec* Catalogue::find(const std::string& name) const {
  for (const auto& e : engines_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const EngineSpec& Catalogue::engine(const std::string& name) const {
  if (const EngineSpec* e = find(name)) return *e;
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("unknown engine '" + name + "' (known: " + known + ")");
}

std::string Catalogue::defaultEngine(const EngineSettings& settings) const {
  return defaultRule_       ? defaultRule_(settings)
         : engines_.empty() ? std::string()
                            : engines_.front().name;
}

std::string Catalogue::engineName(const EngineSettings& settings) const {
  return settings.engine.empty() ? defaultEngine(settings) : settings.engine;
}

OptionValue Catalogue::value(const EngineSettings& settings, const std::string& engineName,
                             const std::string& key) const {
  const OptionSpec* spec = engine(engineName).option(key);
  if (spec == nullptr) throw InvalidInput(engineName + " has no option '" + key + "'");
  const OptionValues& values = settings.of(engineName);
  const auto it = values.find(key);
  return it != values.end() ? it->second : spec->defaultValue;
}

void Catalogue::set(EngineSettings& settings, const std::string& engineName, const std::string& key,
                    const OptionValue& value) const {
  const OptionSpec* spec = engine(engineName).option(key);
  if (spec == nullptr) throw InvalidInput(engineName + " has no option '" + key + "'");
  OptionValue checked;
  try {
    checked = checkedOptionValue(*spec, value);
  } catch (const InvalidInput& e) {
    throw InvalidInput(engineName + " " + key + ": " + e.what());
  }
  if (sameValue(checked, spec->defaultValue)) {
    auto it = settings.values.find(engineName);
    if (it != settings.values.end()) {
      it->second.erase(key);
      if (it->second.empty()) settings.values.erase(it);
    }
    return;
  }
  settings.values[engineName][key] = checked;
}

std::vector<std::string> Catalogue::problems(const EngineSettings& settings) const {
  std::vector<std::string> p;
  if (!settings.engine.empty() && find(settings.engine) == nullptr)
    p.push_back("unknown engine '" + settings.engine + "'");
  for (const auto& [name, values] : settings.values) {
    const EngineSpec* e = find(name);
    if (e == nullptr) {
      p.push_back("unknown engine '" + name + "'");
      continue;
    }
    bool valid = true;
    for (const auto& [key, value] : values) {
      const OptionSpec* spec = e->option(key);
      try {
        if (spec == nullptr) throw InvalidInput("no such option");
        (void)checkedOptionValue(*spec, value);
      } catch (const InvalidInput& error) {
        p.push_back(name + " " + key + ": " + error.what());
        valid = false;
      }
    }
    if (valid && e->problems) {
      for (const auto& q : e->problems(values)) p.push_back(name + ": " + q);
    }
  }
  return p;
}

std::unique_ptr<Engine> Catalogue::make(const EngineSettings& settings) const {
  const EngineSpec& e = engine(engineName(settings));
  if (const auto p = problems(settings); !p.empty())
    throw InvalidInput("engine settings: " + p.front());
  return e.make(*this, settings);
}

std::string Catalogue::json() const {
  using nlohmann::ordered_json;
  const auto valueJson = [](const OptionValue& v) {
    return std::visit([](const auto& x) { return ordered_json(x); }, v);
  };
  ordered_json engines = ordered_json::array();
  for (const auto& e : engines_) {
    ordered_json options = ordered_json::array();
    for (const auto& o : e.options) {
      ordered_json j{{"key", o.key},
                     {"flag", o.flag},
                     {"type", toString(o.type)},
                     {"default", valueJson(o.defaultValue)}};
      if (!o.unit.empty()) j["unit"] = o.unit;
      if (o.type == OptionType::Int) {
        j["min"] = static_cast<std::int64_t>(o.minimum);
        j["max"] = static_cast<std::int64_t>(o.maximum);
      } else if (o.type == OptionType::Double) {
        j["min"] = o.minimum;
        j["max"] = o.maximum;
      }
      if (!o.choices.empty()) j["choices"] = o.choices;
      if (!o.enabledBy.empty()) j["enabled_by"] = o.enabledBy;
      if (!o.cliOffWhenGiven.empty()) j["cli_off_when_given"] = o.cliOffWhenGiven;
      j["label"] = o.label;
      j["help"] = o.help;
      options.push_back(std::move(j));
    }
    engines.push_back({{"name", e.name},
                       {"title", e.title},
                       {"summary", e.summary},
                       {"uses", e.uses},
                       {"options", options}});
  }
  const ordered_json root{
      {"default_engine", {{"now", defaultEngine({})}, {"rule", defaultRuleText_}}},
      {"engines", engines}};
  return root.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

namespace {

const OptionTable<FpfhRansacConfig>& fpfhTable() {
  using C = FpfhRansacConfig;
  using T = OptionType;
  using O = OptionSpec;
  static const OptionTable<C> table = [] {
    OptionTable<C> t;
    t.field(O::make("voxel_size", "--voxel", "Voxel size", T::Double,
                    "downsampling voxel; the radii below are multiples of it")
                .in("m")
                .range(1e-4, 100.0),
            &C::voxelSize);
    t.field(
        O::make("adapt_voxel", "--no-adapt-voxel", "Adapt the voxel to the clouds' scale", T::Bool,
                "when the smaller cloud would keep fewer than 2 000 or more than 60 000 points at "
                "the voxel (a "
                "small object, a LiDAR sweep), use the voxel that keeps about that many; a note "
                "says so (off "
                "when --voxel is given)")
            .offWhenGiven("--voxel"),
        &C::adaptVoxel, OptionValue{true});
    t.field(O::make("normal_radius_factor", "--fpfh-normal-radius", "Normal radius \u00d7 voxel",
                    T::Double, "normal estimation radius in voxels")
                .range(0.1, 50.0),
            &C::normalRadiusFactor);
    t.field(O::make("normal_max_neighbors", "--fpfh-normal-neighbors", "Normal neighbours", T::Int,
                    "at most this many neighbours per normal")
                .range(3, 10000),
            &C::normalMaxNeighbors);
    t.field(O::make("feature_radius_factor", "--fpfh-feature-radius", "Feature radius \u00d7 voxel",
                    T::Double, "FPFH radius in voxels")
                .range(0.1, 100.0),
            &C::featureRadiusFactor);
    t.field(O::make("feature_max_neighbors", "--fpfh-feature-neighbors", "Feature neighbours",
                    T::Int, "at most this many neighbours per feature")
                .range(3, 100000),
            &C::featureMaxNeighbors);
    t.field(O::make("mutual_filter", "--no-mutual", "Mutual nearest features only", T::Bool,
                    "keep only mutual nearest feature matches (off: every nearest match)"),
            &C::mutualFilter);
    t.field(O::make("distance_factor", "--fpfh-inlier-distance", "Inlier distance \u00d7 voxel",
                    T::Double, "RANSAC counts a match within this many voxels as an inlier")
                .range(0.01, 100.0),
            &C::distanceFactor);
    t.field(
        O::make("edge_length_ratio", "--fpfh-edge-ratio", "Edge length ratio", T::Double,
                "a sample is tried only when its edge lengths agree in both clouds to this ratio")
            .range(0.01, 1.0),
        &C::edgeLengthRatio);
    t.field(O::make("max_iterations", "--iterations", "Max iterations", T::Int,
                    "RANSAC iterations at most")
                .range(1, 100000000),
            &C::maxIterations);
    t.field(O::make("confidence", "--fpfh-confidence", "Confidence", T::Double,
                    "RANSAC stops early once it reaches this confidence")
                .range(0.5, 0.999999),
            &C::confidence);
    t.field(O::make("seed", "--seed", "Seed", T::Int,
                    "RANSAC seed: the same seed gives the same result")
                .range(0, 2147483647),
            &C::seed);
    t.field(O::make("num_threads", "--threads", "Threads", T::Int, "worker threads; 0 = all cores")
                .range(0, 1024),
            &C::numThreads);
    t.field(
        O::make("max_recorded_hypotheses", "--fpfh-hypotheses", "Hypotheses kept", T::Int,
                "best RANSAC hypotheses kept in the result (the workbench's hypothesis browser)")
            .range(1, 100000),
        &C::maxRecordedHypotheses);
    t.field(O::make("refine_with_icp", "--no-icp", "Refine with ICP", T::Bool,
                    "point-to-plane ICP on the voxelised clouds at the end"),
            &C::refineWithIcp);
    t.field(O::make("icp_distance_factor", "--fpfh-icp-distance", "ICP distance \u00d7 voxel",
                    T::Double, "the final ICP's correspondence distance in voxels")
                .range(0.01, 100.0)
                .needs("refine_with_icp"),
            &C::icpDistanceFactor);
    return t;
  }();
  return table;
}

const OptionTable<IcpConfig>& icpTable() {
  using C = IcpConfig;
  using T = OptionType;
  using O = OptionSpec;
  static const OptionTable<C> table = [] {
    OptionTable<C> t;
    t.custom(O::make("method", "--icp-method", "Method", T::Choice, "the error ICP minimises")
                 .oneOf({"point-to-point", "point-to-plane", "gicp"})
                 .byDefault(std::string(toString(C{}.method))),
             [](C& c, const OptionValue& v) { c.method = icpMethodFromString(optionText(v)); });
    t.field(O::make("voxel_size", "--voxel", "Voxel size", T::Double,
                    "downsample both clouds first; 0 = no downsampling")
                .in("m")
                .range(0.0, 100.0),
            &C::voxelSize);
    t.field(
        O::make("adapt_voxel", "--no-adapt-voxel", "Adapt the voxel to the clouds' scale", T::Bool,
                "as fpfh's; the correspondence distance scales with an adapted voxel unless it is "
                "kept (off "
                "when --voxel is given)")
            .offWhenGiven("--voxel"),
        &C::adaptVoxel, OptionValue{true});
    t.field(O::make("max_correspondence_distance", "--max-distance", "Max correspondence distance",
                    T::Double, "pairs farther apart are ignored")
                .in("m")
                .range(1e-6, 1000.0),
            &C::maxCorrespondenceDistance);
    t.field(O::make("distance_fixed", "--keep-distance", "Keep the distance when the voxel adapts",
                    T::Bool,
                    "do not scale the correspondence distance with an adapted voxel (on when "
                    "--max-distance is "
                    "given)")
                .offWhenGiven("--max-distance")
                .needs("adapt_voxel"),
            &C::distanceFixed);
    t.field(O::make("max_iterations", "--iterations", "Max iterations", T::Int,
                    "ICP iterations at most")
                .range(1, 100000000),  // as RANSAC's: one --iterations sets both
            &C::maxIterations);
    t.field(O::make("translation_epsilon", "--icp-translation-epsilon", "Translation epsilon",
                    T::Double, "stop when an update moves less than this ...")
                .in("m")
                .range(0.0, 1.0),
            &C::translationEpsilon);
    t.field(O::make("rotation_epsilon_deg", "--icp-rotation-epsilon", "Rotation epsilon", T::Double,
                    "... and turns less than this")
                .in("deg")
                .range(0.0, 10.0),
            &C::rotationEpsilonDeg);
    t.field(O::make("normal_radius_factor", "--icp-normal-radius", "Normal radius \u00d7 voxel",
                    T::Double, "normal estimation radius in voxels (0.05 m without a voxel)")
                .range(0.1, 50.0),
            &C::normalRadiusFactor);
    t.field(O::make("num_threads", "--threads", "Threads", T::Int, "worker threads; 0 = all cores")
                .range(0, 1024),
            &C::numThreads);
    return t;
  }();
  return table;
}

}  // namespace

FpfhRansacConfig fpfhConfig(const OptionValues& values) { return fpfhTable().build(values); }
IcpConfig icpConfig(const OptionValues& values) { return icpTable().build(values); }

EngineSpec fpfhEngineSpec() {
  EngineSpec e;
  e.name = "fpfh";
  e.title = "FPFH + RANSAC";
  e.summary = "classical global registration: FPFH features, RANSAC on their matches, ICP polish";
  e.options = fpfhTable().specs();
  e.make = [](const Catalogue&, const EngineSettings& s) {
    return std::make_unique<FpfhRansacEngine>(fpfhConfig(s.of("fpfh")));
  };
  e.problems = [](const OptionValues& v) { return validate(fpfhConfig(v)); };
  return e;
}

EngineSpec icpEngineSpec() {
  EngineSpec e;
  e.name = "icp";
  e.title = "ICP";
  e.summary = "local refinement from the current pose (--init): needs a rough alignment";
  e.options = icpTable().specs();
  e.make = [](const Catalogue&, const EngineSettings& s) {
    return std::make_unique<IcpEngine>(icpConfig(s.of("icp")));
  };
  e.problems = [](const OptionValues& v) { return validate(icpConfig(v)); };
  return e;
}

Catalogue classicalCatalogue() {
  Catalogue c;
  c.add(fpfhEngineSpec());
  c.add(icpEngineSpec());
  c.setDefaultRule([](const EngineSettings&) { return std::string("fpfh"); }, "fpfh");
  return c;
}

}  // namespace pare
