#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/result_json.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/workspace.hpp>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <variant>

#include "file_loading.hpp"

namespace pare::ui {

namespace {

const QString kFormatName = QStringLiteral("pare-workbench-workspace");

/// Writes the view's fields into a JSON object (the visitor of bindView).
struct Writer {
  QJsonObject object;
  void operator()(const char* key, const double& v) { object[QLatin1String(key)] = v; }
  void operator()(const char* key, const float& v) { object[QLatin1String(key)] = double(v); }
  void operator()(const char* key, const int& v) { object[QLatin1String(key)] = v; }
  void operator()(const char* key, const bool& v) { object[QLatin1String(key)] = v; }
};

/// Reads fields that are present; absent or mistyped ones keep their value.
struct Reader {
  QJsonObject object;
  void operator()(const char* key, double& v) { v = object[QLatin1String(key)].toDouble(v); }
  void operator()(const char* key, float& v) {
    v = static_cast<float>(object[QLatin1String(key)].toDouble(v));
  }
  void operator()(const char* key, int& v) { v = object[QLatin1String(key)].toInt(v); }
  void operator()(const char* key, bool& v) { v = object[QLatin1String(key)].toBool(v); }
};

template <typename Visitor, typename Config>
void bindView(Visitor& v, Config& c) {
  v("point_size", c.pointSize);
  v("inlier_radius", c.inlierRadius);
  v("inlier_radius_by_user", c.inlierRadiusByUser);
  v("side_by_side_axis", c.sideBySideAxis);
  v("height_axis", c.heightAxis);
  v("color_mode_by_user", c.colorModeByUser);
  v("overlap_only", c.overlapOnly);
  v("match_limit", c.matchLimit);
  v("min_match_score", c.minMatchScore);
}

QJsonArray matrixJson(const Eigen::Isometry3d& T) {
  QJsonArray values;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      values.append(T.matrix()(r, c));
    }
  }
  return values;
}

Eigen::Isometry3d matrixFromJson(const QJsonValue& value, const QString& what) {
  const QJsonArray values = value.toArray();
  if (values.size() != 16) {
    throw InvalidInput(what.toStdString() + ": a transform needs 16 numbers");
  }
  double m[16];
  for (int i = 0; i < 16; ++i) {
    if (!values[i].isDouble()) {
      throw InvalidInput(what.toStdString() + ": a transform entry is not a number");
    }
    m[i] = values[i].toDouble();
  }
  return io::transformFromRowMajor(m, what.toStdString());
}

/// The options set, per engine, under the catalogue's keys (unset ones follow the defaults of
/// the version that reads the file).
QJsonObject engineJson(const EngineSettings& settings) {
  QJsonObject object{{QStringLiteral("name"), QString::fromStdString(settings.engine)}};
  for (const auto& [engine, values] : settings.values) {
    QJsonObject options;
    for (const auto& [key, value] : values) {
      options[QString::fromStdString(key)] = std::visit(
          [](const auto& v) -> QJsonValue {
            using V = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<V, std::string>) {
              return QString::fromStdString(v);
            } else if constexpr (std::is_same_v<V, std::int64_t>) {
              return static_cast<qint64>(v);
            } else {
              return v;
            }
          },
          value);
    }
    object[QString::fromStdString(engine)] = options;
  }
  return object;
}

/// A JSON value as the option's type; an integer written as text (older files' seeds) is read.
OptionValue optionFromJson(const OptionSpec& spec, const QJsonValue& value) {
  switch (spec.type) {
    case OptionType::Bool:
      if (value.isBool()) return value.toBool();
      break;
    case OptionType::Int:
      if (value.isString()) return parseOptionValue(spec, value.toString().toStdString());
      if (value.isDouble()) return value.toDouble();  // checked as a whole number by Catalogue::set
      break;
    case OptionType::Double:
      if (value.isDouble()) return value.toDouble();
      break;
    default:
      if (value.isString()) return value.toString().toStdString();
      break;
  }
  throw InvalidInput(std::string("must be ") +
                     (spec.type == OptionType::Bool ? "true or false"
                      : spec.type == OptionType::Int || spec.type == OptionType::Double ? "a number"
                                                                                        : "text"));
}

/// Options of engines or keys this version does not know are skipped (a newer file); a value of
/// the wrong type or out of range is an error naming it.
EngineSettings engineFromJson(const QJsonObject& object, const QString& what) {
  const Catalogue& catalogue = engineCatalogue();
  EngineSettings settings;
  settings.engine = object[QStringLiteral("name")].toString().toStdString();
  if (!settings.engine.empty() && catalogue.find(settings.engine) == nullptr) {
    throw InvalidInput(what.toStdString() + ": engine.name: unknown engine '" + settings.engine +
                       "'");
  }
  for (const EngineSpec& engine : catalogue.engines()) {
    const QJsonObject options = object[QString::fromStdString(engine.name)].toObject();
    for (const OptionSpec& spec : engine.options) {
      const QJsonValue value = options[QString::fromStdString(spec.key)];
      if (value.isUndefined() || value.isNull()) continue;
      try {
        catalogue.set(settings, engine.name, spec.key, optionFromJson(spec, value));
      } catch (const InvalidInput& error) {
        throw InvalidInput(what.toStdString() + ": engine." + engine.name + "." + spec.key + ": " +
                           error.what());
      }
    }
  }
  return settings;
}

QJsonObject viewJson(const ViewConfig& config) {
  Writer writer;
  bindView(writer, config);
  writer.object[QStringLiteral("mode")] = QLatin1String(toString(config.mode));
  writer.object[QStringLiteral("color_mode")] = QLatin1String(toString(config.colorMode));
  writer.object[QStringLiteral("match_filter")] = QLatin1String(toString(config.matchFilter));
  QJsonArray layers;
  for (const bool visible : config.layerVisible) {
    layers.append(visible);
  }
  writer.object[QStringLiteral("layers_visible")] = layers;
  return writer.object;
}

ViewConfig viewFromJson(const QJsonObject& object) {
  ViewConfig config;
  Reader reader{object};
  bindView(reader, config);
  viewModeFromString(object[QStringLiteral("mode")].toString().toLatin1().constData(), config.mode);
  colorModeFromString(object[QStringLiteral("color_mode")].toString().toLatin1().constData(),
                      config.colorMode);
  matchFilterFromString(object[QStringLiteral("match_filter")].toString().toLatin1().constData(),
                        config.matchFilter);
  const QJsonArray layers = object[QStringLiteral("layers_visible")].toArray();
  for (qsizetype i = 0; i < layers.size() && i < qsizetype(kLayerCount); ++i) {
    config.layerVisible[static_cast<std::size_t>(i)] = layers[i].toBool(true);
  }
  return config;
}

/// The history, and each distinct engine result once (entries refer to them by index): a saved
/// failure case reopens with its matches, hypotheses, confidence and timings.
QJsonObject historyJson(const Workspace& workspace) {
  QJsonArray entries;
  QJsonArray results;
  std::vector<const RegistrationResult*> seen;
  io::ResultJsonOptions everything;
  everything.includeMatches = true;
  everything.includeLayers = true;
  for (const HistoryEntry& entry : workspace.history) {
    QJsonObject object{{QStringLiteral("label"), entry.label},
                       {QStringLiteral("T_target_source"), matrixJson(entry.T_target_source)}};
    if (entry.result) {
      auto at = std::find(seen.begin(), seen.end(), entry.result.get());
      if (at == seen.end()) {
        const std::string text = io::resultToJson(*entry.result, everything);
        results.append(QJsonDocument::fromJson(QByteArray::fromStdString(text)).object());
        seen.push_back(entry.result.get());
        at = seen.end() - 1;
      }
      object[QStringLiteral("result")] = static_cast<int>(at - seen.begin());
      object[QStringLiteral("accepted_hypothesis")] = entry.acceptedHypothesis;
    }
    entries.append(object);
  }
  return {{QStringLiteral("index"), workspace.historyIndex},
          {QStringLiteral("entries"), entries},
          {QStringLiteral("results"), results}};
}

void historyFromJson(const QJsonObject& object, Workspace& workspace, const QString& what) {
  workspace.historyIndex = object[QStringLiteral("index")].toInt(0);
  std::vector<std::shared_ptr<const RegistrationResult>> results;
  const QJsonArray stored = object[QStringLiteral("results")].toArray();
  for (qsizetype i = 0; i < stored.size(); ++i) {
    const QByteArray text = QJsonDocument(stored[i].toObject()).toJson(QJsonDocument::Compact);
    results.push_back(std::make_shared<const RegistrationResult>(io::resultFromJson(
        text.toStdString(), QStringLiteral("%1: result %2").arg(what).arg(i).toStdString())));
  }
  const QJsonArray entries = object[QStringLiteral("entries")].toArray();
  for (qsizetype i = 0; i < entries.size(); ++i) {
    const QJsonObject entry = entries[i].toObject();
    const QString where = QStringLiteral("%1: history entry %2").arg(what).arg(i);
    HistoryEntry e{entry[QStringLiteral("label")].toString(),
                   matrixFromJson(entry[QStringLiteral("T_target_source")], where), nullptr, -1};
    if (entry.contains(QStringLiteral("result"))) {
      const int r = entry[QStringLiteral("result")].toInt(-1);
      if (r < 0 || static_cast<std::size_t>(r) >= results.size()) {
        throw InvalidInput(where.toStdString() + ": no result " + std::to_string(r));
      }
      e.result = results[static_cast<std::size_t>(r)];
      e.acceptedHypothesis = entry[QStringLiteral("accepted_hypothesis")].toInt(-1);
    }
    workspace.history.push_back(std::move(e));
  }
}

QString resolved(const QString& path, const QDir& base) {
  return path.isEmpty() || QFileInfo(path).isAbsolute() ? path
                                                        : QDir::cleanPath(base.filePath(path));
}

QString absolute(const QString& path) {
  return path.isEmpty() ? path : QFileInfo(path).absoluteFilePath();
}

}  // namespace

QByteArray workspaceToJson(const Workspace& workspace) {
  const QJsonObject root{
      {QStringLiteral("format"), kFormatName},
      {QStringLiteral("version"), Workspace::kFormatVersion},
      {QStringLiteral("source"), workspace.sourcePath},
      {QStringLiteral("target"), workspace.targetPath},
      {QStringLiteral("ground_truth"), workspace.groundTruthPath},
      {QStringLiteral("history"), historyJson(workspace)},
      {QStringLiteral("engine"), engineJson(workspace.engineSettings)},
      {QStringLiteral("view"), viewJson(workspace.viewConfig)},
  };
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

Workspace workspaceFromJson(const QByteArray& json, const QString& what) {
  QJsonParseError error{};
  const QJsonDocument document = QJsonDocument::fromJson(json, &error);
  if (error.error != QJsonParseError::NoError || !document.isObject()) {
    throw InvalidInput(QStringLiteral("%1: not a JSON object (%2 at offset %3)")
                           .arg(what, error.errorString())
                           .arg(error.offset)
                           .toStdString());
  }
  const QJsonObject root = document.object();
  if (root[QStringLiteral("format")].toString() != kFormatName ||
      root[QStringLiteral("version")].toInt() != Workspace::kFormatVersion) {
    throw InvalidInput(what.toStdString() + ": not a pare-workbench workspace (version 1)");
  }
  Workspace workspace;
  workspace.sourcePath = root[QStringLiteral("source")].toString();
  workspace.targetPath = root[QStringLiteral("target")].toString();
  workspace.groundTruthPath = root[QStringLiteral("ground_truth")].toString();
  historyFromJson(root[QStringLiteral("history")].toObject(), workspace, what);
  workspace.engineSettings = engineFromJson(root[QStringLiteral("engine")].toObject(), what);
  workspace.viewConfig = viewFromJson(root[QStringLiteral("view")].toObject());
  return workspace;
}

void saveWorkspaceFile(const QString& path, const Workspace& workspace) {
  const QByteArray json = workspaceToJson(workspace);
  io::writeFileAtomically(path.toStdString(), [&json](std::ostream& out) {
    out.write(json.constData(), static_cast<std::streamsize>(json.size()));
  });
}

Workspace loadWorkspaceFile(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    throw IoError(path.toStdString(), file.errorString().toStdString());
  }
  Workspace workspace;
  try {
    workspace = workspaceFromJson(file.readAll(), QStringLiteral("workspace"));
  } catch (const InvalidInput& error) {
    throw IoError(path.toStdString(), error.what());
  }
  const QDir base = QFileInfo(path).absoluteDir();
  workspace.sourcePath = resolved(workspace.sourcePath, base);
  workspace.targetPath = resolved(workspace.targetPath, base);
  workspace.groundTruthPath = resolved(workspace.groundTruthPath, base);
  return workspace;
}

Workspace captureWorkspace(const Session& session) {
  Workspace workspace;
  workspace.sourcePath = absolute(session.sourcePath());
  workspace.targetPath = absolute(session.targetPath());
  workspace.groundTruthPath = absolute(session.groundTruthPath());
  workspace.history = session.history();
  workspace.historyIndex = session.historyIndex();
  workspace.engineSettings = session.engineSettings();
  workspace.viewConfig = session.viewConfig();
  return workspace;
}

void applyWorkspace(Session& session, const Workspace& workspace) {
  const auto source = detail::loadCloudFile(workspace.sourcePath);
  const auto target = detail::loadCloudFile(workspace.targetPath);
  std::optional<Eigen::Isometry3d> T_gt;
  if (!workspace.groundTruthPath.isEmpty()) {
    T_gt = detail::loadTransformFile(workspace.groundTruthPath);
  }
  session.setSource(source, workspace.sourcePath);
  session.setTarget(target, workspace.targetPath);
  session.setGroundTruth(T_gt, workspace.groundTruthPath);
  session.setEngineSettings(workspace.engineSettings);
  session.setViewConfig(workspace.viewConfig);
  session.restoreHistory(workspace.history, workspace.historyIndex);
}

}  // namespace pare::ui
