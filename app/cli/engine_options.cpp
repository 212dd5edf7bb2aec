#include "engine_options.hpp"

#include <pare/error.hpp>
#ifdef PARE_WITH_TORCH
#include <pare/learned/engine_catalogue.hpp>
#endif

#include <cstdio>

namespace pare::cli {

const Catalogue& engineCatalogue() {
#ifdef PARE_WITH_TORCH
  static const Catalogue catalogue = pare::engineCatalogue({PARE_SOURCE_RESOURCES_DIR});
#else
  static const Catalogue catalogue = classicalCatalogue();
#endif
  return catalogue;
}

void addEngineOptions(ArgSpec& spec) {
  spec.valueOptions.insert("--engine");
  for (const EngineSpec& engine : engineCatalogue().engines()) {
    for (const OptionSpec& o : engine.options) {
      if (o.flag.empty()) continue;
      (o.type == OptionType::Bool ? spec.flags : spec.valueOptions).insert(o.flag);
    }
  }
}

namespace {

std::string metavar(const OptionSpec& o) {
  switch (o.type) {
    case OptionType::Bool:
      return "";
    case OptionType::Int:
      return "N";
    case OptionType::Double:
      return o.unit == "m" ? "M" : "X";
    case OptionType::Choice:
      return "NAME";
    case OptionType::Text:
      return "TEXT";
    case OptionType::File:
      return "FILE";
  }
  return "";
}

/// @p text wrapped at 100 columns; the first line starts with @p line (already indented), the
/// others with @p indent spaces.
void appendWrapped(std::string& out, std::string line, std::size_t indent,
                   const std::string& text) {
  constexpr std::size_t width = 100;
  const std::size_t first = line.size();
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    const bool fresh = line.size() == first || line.size() == indent;
    if (line.size() + word.size() + 1 > width && !fresh) {
      out += line + "\n";
      line.assign(indent, ' ');
    }
    line += (line.size() == first || line.size() == indent ? "" : " ") + word;
    start = end + 1;
  }
  out += line + "\n";
}

/// `  --flag META   help ...`, the help in a column from 25.
void appendEntry(std::string& out, const std::string& head, const std::string& help) {
  constexpr std::size_t indent = 25;
  std::string line = "  " + head;
  if (line.size() + 1 > indent) {
    out += line + "\n";
    line.clear();
  }
  line.resize(indent, ' ');
  appendWrapped(out, line, indent, help);
}

std::string defaultText(const OptionSpec& o) {
  if (o.type == OptionType::Bool) return "";
  const std::string v = toString(o.defaultValue);
  return " (default " + (v.empty() ? std::string("none") : v) +
         (o.unit.empty() ? "" : " " + o.unit) + ")";
}

/// Whether @p flag is on the command line (a value option or a switch).
bool given(const Args& args, const std::string& flag) {
  return args.flag(flag) || args.value(flag).has_value();
}

}  // namespace

std::string engineOptionsHelp() {
  const Catalogue& catalogue = engineCatalogue();
  std::string names;
  for (const auto& n : catalogue.names()) names += (names.empty() ? "" : " | ") + n;
  std::string out =
      "engine options (`pare engines` lists them with their ranges; a flag sets the option of\n"
      "every engine that has it):\n";
  appendEntry(out, "--engine NAME", names + "; default: " + catalogue.defaultRuleDescription());
  for (const EngineSpec& e : catalogue.engines()) {
    std::string summary = e.summary;
    if (!e.uses.empty()) {
      std::string uses;
      for (const auto& u : e.uses) uses += (uses.empty() ? "" : " and ") + u;
      summary += " (reads the options of " + uses + " too)";
    }
    appendWrapped(out, e.name + ": ", 2, summary);
    for (const OptionSpec& o : e.options) {
      if (o.flag.empty()) continue;
      const std::string meta = metavar(o);
      appendEntry(out, o.flag + (meta.empty() ? "" : " " + meta), o.help + defaultText(o));
    }
  }
  return out;
}

EngineSettings engineSettings(const Args& args) {
  const Catalogue& catalogue = engineCatalogue();
  EngineSettings s;
  s.engine = args.value("--engine").value_or("");
  if (!s.engine.empty()) {
    try {
      (void)catalogue.engine(s.engine);
    } catch (const InvalidInput& e) {
      throw UsageError{e.what()};
    }
  }
  // Every option given is parsed, whichever engine runs: a malformed value is an error even
  // where the option does not apply (e.g. `--voxel abc` with auto).
  for (const EngineSpec& e : catalogue.engines()) {
    for (const OptionSpec& o : e.options) {
      if (o.flag.empty()) continue;
      if (o.type == OptionType::Bool) {
        if (args.flag(o.flag) || (!o.cliOffWhenGiven.empty() && given(args, o.cliOffWhenGiven))) {
          s.values[e.name][o.key] = !optionBool(o.defaultValue);
        }
        continue;
      }
      if (const auto text = args.value(o.flag)) {
        try {
          s.values[e.name][o.key] = parseOptionValue(o, *text);
        } catch (const InvalidInput& error) {
          throw UsageError{o.flag + " " + error.what()};
        }
      }
    }
  }
  return s;
}

std::string engineName(const Args& args) {
  return engineCatalogue().engineName(engineSettings(args));
}

std::string engineLabel(const Args& args) {
  const EngineSettings s = engineSettings(args);
  std::string name = engineCatalogue().engineName(s);
#ifdef PARE_WITH_TORCH
  if (name == "parenet" || name == "auto") {
    const auto& p = s.of("parenet");
    const auto weights = p.find("weights");
    if (weights != p.end() && optionText(weights->second) == "random")
      return name + " (untrained random weights)";
    name += " (model " + parenetModelFile(p, PARE_SOURCE_RESOURCES_DIR).string() + ")";
  }
#endif
  return name;
}

std::unique_ptr<Engine> makeEngine(const Args& args) {
  const EngineSettings s = engineSettings(args);
  const std::string name = engineCatalogue().engineName(s);
  const auto& p = s.of("parenet");
  if (const auto w = p.find("weights");
      (name == "parenet" || name == "auto") && w != p.end() && optionText(w->second) == "random") {
    std::fprintf(stderr,
                 "pare: warning: PARE-Net with untrained random weights (speed tests only)\n");
  }
  try {
    return engineCatalogue().make(s);
  } catch (const InvalidInput& e) {
    throw UsageError{e.what()};
  }
}

}  // namespace pare::cli
