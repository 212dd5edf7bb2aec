// The engine catalogue drives every front end, so one loop over it checks them all: each
// option's default is valid and reaches its engine's config, each non-default value reaches it
// too, the settings dialog has a widget for every option and gives back what it was given, and
// a workspace file keeps every option.

#include <pare/error.hpp>
#include <pare/learned/auto_engine.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/workspace.hpp>

#include <QApplication>
#include <QCheckBox>
#include <QGuiApplication>
#include <QLabel>
#include <QScreen>

#include <map>
#include <set>

#include "dialogs/engine_settings_dialog.hpp"
#include "test_support.hpp"

class TestEngineCatalogue : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void specsAreConsistent();
  void everyOptionReachesItsConfig();
  void dialogEditsEveryOption();
  void workspaceKeepsEveryOption();
  void dialogNamesTheModelsConfigAndFitsTheScreen();
};

namespace {

using pare::OptionSpec;
using pare::OptionType;
using pare::OptionValue;

/// A valid value other than the default.
OptionValue otherValue(const OptionSpec& o) {
  switch (o.type) {
    case OptionType::Bool:
      return !pare::optionBool(o.defaultValue);
    case OptionType::Int: {
      const std::int64_t d = pare::optionInt(o.defaultValue);
      return d + 1 <= static_cast<std::int64_t>(o.maximum) ? d + 1 : d - 1;
    }
    case OptionType::Double: {
      const double d = pare::optionDouble(o.defaultValue);
      const double up =
          d > 0.0 ? d * 1.5 : (o.maximum > 0.0 ? std::min(o.maximum, 0.5) : o.maximum);
      return up <= o.maximum ? up : (d + o.minimum) / 2.0;
    }
    case OptionType::Choice:
      for (const std::string& c : o.choices) {
        if (OptionValue(c) != o.defaultValue) return c;
      }
      return o.defaultValue;
    case OptionType::Text:
    case OptionType::File:
      return std::string("/models/other model.pt");
  }
  return o.defaultValue;
}

/// Every field of the configs the catalogue builds, as numbers: a setting that reaches its
/// config changes this list.
std::vector<double> fingerprint(const pare::EngineSettings& s) {
  const pare::FpfhRansacConfig f = pare::ui::fpfhConfig(s);
  const pare::IcpConfig i = pare::ui::icpConfig(s);
  const pare::ParenetEngineConfig p = pare::parenetEngineConfig(s.of("parenet"));
  std::vector<double> v{f.voxelSize,
                        f.normalRadiusFactor,
                        double(f.normalMaxNeighbors),
                        f.featureRadiusFactor,
                        double(f.featureMaxNeighbors),
                        double(f.mutualFilter),
                        f.distanceFactor,
                        f.edgeLengthRatio,
                        double(f.maxIterations),
                        f.confidence,
                        double(f.seed),
                        double(f.numThreads),
                        double(f.maxRecordedHypotheses),
                        double(f.refineWithIcp),
                        f.icpDistanceFactor,
                        double(f.adaptVoxel),
                        double(f.adaptMinPoints),
                        double(f.adaptMaxPoints),
                        double(i.method),
                        i.voxelSize,
                        i.maxCorrespondenceDistance,
                        double(i.maxIterations),
                        i.translationEpsilon,
                        i.rotationEpsilonDeg,
                        i.normalRadiusFactor,
                        double(i.numThreads),
                        double(i.adaptVoxel),
                        double(i.distanceFixed),
                        double(p.voxelizeInput),
                        double(p.referenceKnnOrder),
                        double(p.numThreads),
                        double(p.verifyWithIcp),
                        double(p.verifyCandidates),
                        double(p.gridPlacements),
                        double(p.firstGridPlacement),
                        p.consensusRadius,
                        p.earlyExitMargin};
  // auto's config, from the engine the catalogue builds (untrained weights: no model file needed).
  pare::EngineSettings withRandom = s;
  withRandom.engine = "auto";
  pare::ui::engineCatalogue().set(withRandom, "parenet", "weights", std::string("random"));
  const auto engine = pare::ui::engineCatalogue().make(withRandom);
  const auto& a = dynamic_cast<const pare::AutoEngine&>(*engine).config();
  v.insert(v.end(), {double(a.startsPerEngine), double(a.fewestSuperpoints),
                     double(a.mostSuperpoints), double(a.parenet.gridPlacements),
                     double(a.fpfh.voxelSize), double(a.parenet.numThreads), a.ownPoseMargin});
  return v;
}

/// Options read outside the engine configs (the model file and its config).
bool readsTheModel(const std::string& engine, const std::string& key) {
  return engine == "parenet" && (key == "weights" || key == "config");
}

/// Every option of every engine at a non-default value.
pare::EngineSettings everythingChanged() {
  const pare::Catalogue& c = pare::ui::engineCatalogue();
  pare::EngineSettings s;
  s.engine = "icp";
  for (const pare::EngineSpec& e : c.engines()) {
    for (const OptionSpec& o : e.options) {
      if (e.name == "parenet" && o.key == "first_grid_placement")
        continue;  // 8 placements from 1 do not exist
      c.set(s, e.name, o.key, otherValue(o));
    }
  }
  return s;
}

}  // namespace

void TestEngineCatalogue::specsAreConsistent() {
  const pare::Catalogue& c = pare::ui::engineCatalogue();
  QCOMPARE(c.names(), (std::vector<std::string>{"auto", "parenet", "fpfh", "icp"}));
  std::map<std::string, const OptionSpec*> flags;
  for (const pare::EngineSpec& e : c.engines()) {
    QVERIFY(e.make);
    for (const std::string& used : e.uses) QVERIFY(c.find(used) != nullptr);
    std::set<std::string> keys;
    for (const OptionSpec& o : e.options) {
      const QString where = QString::fromStdString(e.name + "." + o.key);
      QVERIFY2(keys.insert(o.key).second, qPrintable(where + " twice"));
      QVERIFY2(!o.help.empty() && !o.label.empty(), qPrintable(where));
      QVERIFY2(pare::checkedOptionValue(o, o.defaultValue) == o.defaultValue, qPrintable(where));
      QVERIFY2(otherValue(o) != o.defaultValue, qPrintable(where));
      // A flag several engines share means one thing: the same type and range everywhere (else
      // one engine's range would refuse a value the other needs).
      if (!o.flag.empty()) {
        QVERIFY2(o.flag.rfind("--", 0) == 0, qPrintable(where));
        const auto [it, fresh] = flags.emplace(o.flag, &o);
        QVERIFY2(fresh || (it->second->type == o.type && it->second->maximum == o.maximum &&
                           (o.type != OptionType::Int || it->second->minimum == o.minimum)),
                 qPrintable(where + " " + QString::fromStdString(o.flag)));
      }
      if (!o.enabledBy.empty()) {
        QVERIFY2(e.option(o.enabledBy) && e.option(o.enabledBy)->type == OptionType::Bool,
                 qPrintable(where));
      }
      // A value parses back from its text (the CLI's way in).
      const OptionValue other = otherValue(o);
      if (o.type != OptionType::Bool) {
        const OptionValue parsed = pare::parseOptionValue(o, pare::toString(other));
        QVERIFY2(o.type == OptionType::Double
                     ? std::abs(pare::optionDouble(parsed) - pare::optionDouble(other)) < 1e-9
                     : parsed == other,
                 qPrintable(where));
      }
      // Out of range is refused with the range in the message.
      if (o.type == OptionType::Int || o.type == OptionType::Double) {
        QVERIFY_THROWS_EXCEPTION(pare::InvalidInput,
                                 (void)pare::checkedOptionValue(o, o.maximum + 1.0));
      }
    }
  }
  QVERIFY(c.problems(pare::EngineSettings{}).empty());
  QVERIFY(!c.json().empty());
}

void TestEngineCatalogue::everyOptionReachesItsConfig() {
  const pare::Catalogue& c = pare::ui::engineCatalogue();
  for (const pare::EngineSpec& e : c.engines()) {
    for (const OptionSpec& o : e.options) {
      if (readsTheModel(e.name, o.key)) continue;
      pare::EngineSettings s;
      // Placements from the second on exist only for fewer than all eight.
      if (o.key == "first_grid_placement") c.set(s, "parenet", "grid_placements", std::int64_t{1});
      const std::vector<double> before = fingerprint(s);
      c.set(s, e.name, o.key, otherValue(o));
      QVERIFY2(c.problems(s).empty(), qPrintable(QString::fromStdString(e.name + "." + o.key)));
      QVERIFY2(fingerprint(s) != before,
               qPrintable(QString::fromStdString(e.name + "." + o.key + " changes nothing")));
    }
  }
  // The model options reach the model lookup.
  pare::EngineSettings s;
  c.set(s, "parenet", "weights", std::string("/elsewhere/m.pt"));
  QCOMPARE(pare::ui::parenetModelFile(s), std::filesystem::path("/elsewhere/m.pt"));
  QCOMPARE(c.defaultEngine(s), std::string("auto"));  // a model given: auto
}

void TestEngineCatalogue::dialogEditsEveryOption() {
  const pare::Catalogue& c = pare::ui::engineCatalogue();
  pare::ui::detail::EngineSettingsDialog dialog;
  for (const pare::EngineSpec& e : c.engines()) {
    for (const OptionSpec& o : e.options) {
      auto* widget = dialog.findChild<QWidget*>(QString::fromStdString(e.name + "." + o.key));
      QVERIFY2(widget != nullptr,
               qPrintable(QString::fromStdString("no widget for " + e.name + "." + o.key)));
      QVERIFY(widget->toolTip().contains(QString::fromStdString(o.help)));
    }
  }
  // Defaults in, defaults out: nothing is stored, so later defaults apply.
  pare::EngineSettings none;
  none.engine = "fpfh";
  dialog.setConfig(none);
  QVERIFY(dialog.config() == none);
  const pare::EngineSettings changed = everythingChanged();
  dialog.setConfig(changed);
  const pare::EngineSettings back = dialog.config();
  for (const auto& [engine, values] : changed.values) {
    for (const auto& [key, value] : values) {
      const OptionValue got = c.value(back, engine, key);
      const bool same = std::holds_alternative<double>(value)
                            ? std::abs(pare::optionDouble(got) - pare::optionDouble(value)) <=
                                  1e-6 * std::max(1.0, std::abs(pare::optionDouble(value)))
                            : got == value;
      QVERIFY2(same, qPrintable(QString::fromStdString(engine + "." + key + ": set " +
                                                       pare::toString(value) + ", dialog gives " +
                                                       pare::toString(got))));
    }
  }
  QCOMPARE(back.engine, std::string("icp"));
  // A switch that another option needs greys that option out.
  auto* verify = dialog.findChild<QCheckBox*>(QStringLiteral("parenet.verify_with_icp"));
  auto* starts = dialog.findChild<QWidget*>(QStringLiteral("parenet.verify_starts"));
  verify->setChecked(true);
  QVERIFY(starts->isEnabled());
  verify->setChecked(false);
  QVERIFY(!starts->isEnabled());
}

void TestEngineCatalogue::dialogNamesTheModelsConfigAndFitsTheScreen() {
  const std::filesystem::path model = pare::ui::parenetModelFile(pare::ui::EngineSettings{});
  if (model.empty()) QSKIP("no bundled PARE-Net model in resources/models");
  pare::ui::detail::EngineSettingsDialog dialog;
  const auto* label = dialog.findChild<QLabel*>(QStringLiteral("parenetModel"));
  QVERIFY(label != nullptr);
  // The bundled model is the 5 cm one: the label says what the file holds, not only its name.
  QVERIFY2(label->text().contains(QStringLiteral("config 3dmatch-5cm, input voxel 0.05 m")),
           qPrintable(label->text()));
  const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
  QVERIFY(dialog.height() <= screen.height() && dialog.width() <= screen.width());
}

void TestEngineCatalogue::workspaceKeepsEveryOption() {
  pare::ui::Workspace w;
  w.sourcePath = QStringLiteral("a.ply");
  w.targetPath = QStringLiteral("b.ply");
  w.engineSettings = everythingChanged();
  const pare::ui::Workspace back =
      pare::ui::workspaceFromJson(pare::ui::workspaceToJson(w), QStringLiteral("w"));
  QVERIFY(back.engineSettings == w.engineSettings);
}

QTEST_MAIN(TestEngineCatalogue)
#include "tst_engine_catalogue.moc"
