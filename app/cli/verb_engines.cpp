// pare engines [--json]: the engine catalogue, every engine and option with its flag, default,
// range and help, as text or as JSON for tools and scripts.
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "engine_options.hpp"
#include "verbs.hpp"

namespace pare::cli {
namespace {

const char* kHelp =
    "usage: pare engines [--json]\n"
    "Lists the registration engines and every option: its flag, workspace key, type, default,\n"
    "unit, range and help. The workbench's engine settings and workspace files use the same "
    "keys.\n\n"
    "  --json   the catalogue as JSON: {\"default_engine\": {...}, \"engines\": [{\"name\", "
    "\"title\",\n"
    "           \"summary\", \"uses\", \"options\": [{\"key\", \"flag\", \"type\", \"default\", "
    "...}]}]}\n";

std::string range(const OptionSpec& o) {
  switch (o.type) {
    case OptionType::Int:
    case OptionType::Double:
      return toString(o.type == OptionType::Int ? OptionValue{static_cast<std::int64_t>(o.minimum)}
                                                : OptionValue{o.minimum}) +
             " .. " +
             toString(o.type == OptionType::Int ? OptionValue{static_cast<std::int64_t>(o.maximum)}
                                                : OptionValue{o.maximum}) +
             (o.unit.empty() ? "" : " " + o.unit);
    case OptionType::Choice: {
      std::string names;
      for (const auto& c : o.choices) names += (names.empty() ? "" : " | ") + c;
      return names;
    }
    default:
      return "";
  }
}

void printText(const Catalogue& catalogue) {
  std::printf("default engine: %s (now: %s)\n", catalogue.defaultRuleDescription().c_str(),
              catalogue.defaultEngine({}).c_str());
  for (const EngineSpec& e : catalogue.engines()) {
    std::printf("\n%s: %s\n  %s\n", e.name.c_str(), e.title.c_str(), e.summary.c_str());
    if (!e.uses.empty()) {
      std::string uses;
      for (const auto& u : e.uses) uses += (uses.empty() ? "" : ", ") + u;
      std::printf("  also reads the options of: %s\n", uses.c_str());
    }
    for (const OptionSpec& o : e.options) {
      const std::string r = range(o);
      std::printf("  %-28s %-26s %-6s default %s%s%s\n      %s\n", o.key.c_str(), o.flag.c_str(),
                  toString(o.type),
                  toString(o.defaultValue).empty() ? "none" : toString(o.defaultValue).c_str(),
                  o.unit.empty() || o.type == OptionType::Choice ? "" : (" " + o.unit).c_str(),
                  r.empty() ? "" : ("; " + r).c_str(), o.help.c_str());
    }
  }
}

}  // namespace

int runEngines(const std::vector<std::string>& argv) {
  const ArgSpec spec{{}, {"--json", "--help"}};
  const Args args(argv, spec);
  if (args.flag("--help")) {
    std::cout << kHelp;
    return 0;
  }
  if (!args.positional().empty())
    throw UsageError{"engines takes no arguments (see pare engines --help)"};
  if (args.flag("--json")) {
    std::cout << engineCatalogue().json();
  } else {
    printText(engineCatalogue());
  }
  return 0;
}

}  // namespace pare::cli
