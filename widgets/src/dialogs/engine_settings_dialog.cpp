#include "engine_settings_dialog.hpp"

#include <pare/error.hpp>
#include <pare/learned/parenet.hpp>
#include <pare/learned/parenet_config.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QFrame>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSpinBox>
#include <QStringList>
#include <QTabWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <climits>
#include <cmath>

namespace pare::ui::detail {

namespace {

QString tooltip(const OptionSpec& spec) {
  QString tip = QString::fromStdString(spec.help);
  if (spec.type != OptionType::Bool) {
    const std::string value = toString(spec.defaultValue);
    tip += QStringLiteral("\nDefault: %1%2")
               .arg(value.empty() ? QStringLiteral("none") : QString::fromStdString(value),
                    spec.unit.empty() ? QString()
                                      : QStringLiteral(" ") + QString::fromStdString(spec.unit));
  }
  if (!spec.flag.empty())
    tip += QStringLiteral("\npare: %1").arg(QString::fromStdString(spec.flag));
  return tip;
}

/// The default's magnitude sets the digits and the step: 0.05 m shows as 0.05000 and steps by
/// 0.005.
double magnitude(const OptionSpec& spec) {
  const double d = std::abs(optionDouble(spec.defaultValue));
  return d > 0.0 ? d : 1.0;
}

int decimalsFor(const OptionSpec& spec) {
  return std::clamp(static_cast<int>(std::ceil(-std::log10(magnitude(spec)))) + 3, 2, 8);
}

}  // namespace

QWidget* EngineSettingsDialog::makeField(const EngineSpec& engine, const OptionSpec& spec) {
  Field f;
  f.engine = engine.name;
  f.spec = &spec;
  const QString label = QString::fromStdString(spec.label);
  QWidget* row = nullptr;
  switch (spec.type) {
    case OptionType::Bool: {
      auto* box = new QCheckBox(label, this);
      f.widget = row = box;
      f.read = [box] { return OptionValue{box->isChecked()}; };
      f.write = [box](const OptionValue& v) { box->setChecked(optionBool(v)); };
      connect(box, &QCheckBox::toggled, this, &EngineSettingsDialog::validateFields);
      break;
    }
    case OptionType::Int: {
      auto* spin = new QSpinBox(this);
      spin->setRange(static_cast<int>(std::max<double>(spec.minimum, INT_MIN)),
                     static_cast<int>(std::min<double>(spec.maximum, INT_MAX)));
      if (spec.key == "num_threads") spin->setSpecialValueText(QStringLiteral("all cores"));
      f.widget = row = spin;
      f.read = [spin] { return OptionValue{std::int64_t{spin->value()}}; };
      f.write = [spin](const OptionValue& v) { spin->setValue(static_cast<int>(optionInt(v))); };
      connect(spin, &QSpinBox::valueChanged, this, &EngineSettingsDialog::validateFields);
      break;
    }
    case OptionType::Double: {
      auto* spin = new QDoubleSpinBox(this);
      spin->setDecimals(decimalsFor(spec));
      spin->setRange(spec.minimum, spec.maximum);
      spin->setSingleStep(magnitude(spec) / 10.0);
      if (!spec.unit.empty())
        spin->setSuffix(QStringLiteral(" ") + QString::fromStdString(spec.unit));
      f.widget = row = spin;
      f.read = [spin] { return OptionValue{spin->value()}; };
      f.write = [spin](const OptionValue& v) { spin->setValue(optionDouble(v)); };
      connect(spin, &QDoubleSpinBox::valueChanged, this, &EngineSettingsDialog::validateFields);
      break;
    }
    case OptionType::Choice: {
      auto* combo = new QComboBox(this);
      for (const std::string& c : spec.choices) combo->addItem(QString::fromStdString(c));
      f.widget = row = combo;
      f.read = [combo] { return OptionValue{combo->currentText().toStdString()}; };
      f.write = [combo](const OptionValue& v) {
        combo->setCurrentText(QString::fromStdString(optionText(v)));
      };
      connect(combo, &QComboBox::currentTextChanged, this, &EngineSettingsDialog::validateFields);
      break;
    }
    case OptionType::Text:
    case OptionType::File: {
      auto* edit = new QLineEdit(this);
      f.widget = edit;
      f.read = [edit] { return OptionValue{edit->text().trimmed().toStdString()}; };
      f.write = [edit](const OptionValue& v) {
        edit->setText(QString::fromStdString(optionText(v)));
      };
      connect(edit, &QLineEdit::textChanged, this, &EngineSettingsDialog::validateFields);
      row = edit;
      if (spec.type == OptionType::File) {
        edit->setPlaceholderText(QStringLiteral("none"));
        auto* box = new QWidget(this);
        auto* layout = new QHBoxLayout(box);
        layout->setContentsMargins(0, 0, 0, 0);
        auto* browse = new QPushButton(QStringLiteral("Browse..."), box);
        layout->addWidget(edit);
        layout->addWidget(browse);
        connect(browse, &QPushButton::clicked, this, [this, edit] {
          const QString file = QFileDialog::getOpenFileName(
              this, QStringLiteral("Choose a file"), edit->text(),
              QStringLiteral("PARE Workbench models (*.pt);;All files (*)"));
          if (!file.isEmpty()) edit->setText(file);
        });
        row = box;
      }
      break;
    }
  }
  f.widget->setObjectName(QString::fromStdString(engine.name + "." + spec.key));
  f.widget->setToolTip(tooltip(spec));
  fields_.push_back(std::move(f));
  return row;
}

EngineSettingsDialog::EngineSettingsDialog(QWidget* parent)
    : QDialog(parent),
      engine_(new QComboBox(this)),
      parenetModel_(new QLabel(this)),
      problems_(new QLabel(this)) {
  setWindowTitle(QStringLiteral("Engine settings"));
  const Catalogue& catalogue = engineCatalogue();
  engine_->setObjectName(QStringLiteral("engine"));
  auto* tabs = new QTabWidget(this);
  for (const EngineSpec& engine : catalogue.engines()) {
    engine_->addItem(QString::fromStdString(engine.name));
    engine_->setItemData(engine_->count() - 1, QString::fromStdString(engine.summary),
                         Qt::ToolTipRole);
    auto* page = new QWidget(tabs);
    auto* form = new QFormLayout(page);
    auto* summary = new QLabel(QString::fromStdString(engine.summary), page);
    summary->setWordWrap(true);
    form->addRow(summary);
    if (!engine.uses.empty()) {
      QStringList uses;
      for (const auto& u : engine.uses) uses << QString::fromStdString(catalogue.engine(u).title);
      form->addRow(new QLabel(
          QStringLiteral("Also uses the settings of: %1").arg(uses.join(QStringLiteral(", "))),
          page));
    }
    for (const OptionSpec& spec : engine.options) {
      QWidget* row = makeField(engine, spec);
      if (spec.type == OptionType::Bool) {
        form->addRow(row);
      } else {
        form->addRow(QString::fromStdString(spec.label), row);
      }
    }
    if (engine.name == "parenet") {
      parenetModel_->setObjectName(QStringLiteral("parenetModel"));
      parenetModel_->setWordWrap(true);
      form->addRow(parenetModel_);
    }
    // A tab scrolls rather than grow the dialog past a small screen.
    auto* scroll = new QScrollArea(tabs);
    scroll->setWidget(page);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    tabs->addTab(scroll, QString::fromStdString(engine.title));
  }
  // An option that needs a switch is greyed out while the switch is off.
  for (const Field& f : fields_) {
    if (f.spec->enabledBy.empty()) continue;
    const auto it = std::find_if(fields_.begin(), fields_.end(), [&f](const Field& g) {
      return g.engine == f.engine && g.spec->key == f.spec->enabledBy;
    });
    if (it != fields_.end()) {
      auto* box = qobject_cast<QCheckBox*>(it->widget);
      connect(box, &QCheckBox::toggled, f.widget, &QWidget::setEnabled);
    }
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  auto* defaults = buttons->addButton(QStringLiteral("Defaults"), QDialogButtonBox::ResetRole);
  connect(defaults, &QPushButton::clicked, this, [this] {
    EngineSettings none;
    none.engine = engine_->currentText().toStdString();
    setConfig(none);
  });
  auto* top = new QFormLayout;
  top->addRow(QStringLiteral("Run engine"), engine_);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addWidget(tabs);
  problems_->setObjectName(QStringLiteral("settingsProblems"));
  problems_->setWordWrap(true);
  layout->addWidget(problems_);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(engine_, &QComboBox::currentTextChanged, this, &EngineSettingsDialog::validateFields);
  setConfig(EngineSettings{});
  if (const QScreen* screen = QGuiApplication::primaryScreen()) {
    const QRect available = screen->availableGeometry();
    setMaximumSize(available.size());
    resize(std::min(sizeHint().width(), available.width()),
           std::min(sizeHint().height(), available.height() * 85 / 100));
  }
}

EngineSettings EngineSettingsDialog::config() const {
  const Catalogue& catalogue = engineCatalogue();
  EngineSettings s;
  s.engine = engine_->currentText().toStdString();
  for (const Field& f : fields_) {
    try {
      catalogue.set(s, f.engine, f.spec->key, f.read());  // a default is stored as unset
    } catch (const InvalidInput&) {
      // A widget's range is the option's: only a free-text value can be invalid, and
      // validateFields() says which.
    }
  }
  return s;
}

void EngineSettingsDialog::setConfig(const EngineSettings& settings) {
  const Catalogue& catalogue = engineCatalogue();
  engine_->setCurrentText(QString::fromStdString(catalogue.engineName(settings)));
  for (const Field& f : fields_) {
    f.write(catalogue.value(settings, f.engine, f.spec->key));
  }
  for (const Field& f : fields_) {
    if (auto* box = qobject_cast<QCheckBox*>(f.widget)) Q_EMIT box->toggled(box->isChecked());
  }
  validateFields();
}

void EngineSettingsDialog::validateFields() {
  const EngineSettings s = config();
  QStringList problems;
  for (const std::string& p : engineCatalogue().problems(s)) problems << QString::fromStdString(p);
  // Which model PARE-Net would load; a missing one blocks only when the engine runs the network.
  const std::string weights = optionText(engineCatalogue().value(s, "parenet", "weights"));
  const std::string config = optionText(engineCatalogue().value(s, "parenet", "config"));
  const std::filesystem::path model = parenetModelFile(s);
  QString modelProblem;
  if (weights == "random") {
    parenetModel_->setText(QStringLiteral("untrained weights of %1: for speed tests only")
                               .arg(QString::fromStdString(config)));
  } else if (model.empty()) {
    modelProblem = QStringLiteral("no bundled model for config %1; choose a model file")
                       .arg(QString::fromStdString(config));
  } else if (!QFileInfo(QString::fromStdString(model.string())).isFile()) {
    modelProblem =
        QStringLiteral("model file %1 does not exist").arg(QString::fromStdString(model.string()));
  } else {
    const QString file = QString::fromStdString(model.string());
    if (file != describedModel_) {
      describedModel_ = file;
      try {
        // The file brings its configuration; say which, so the settings are read against it.
        const auto loaded = loadParenetModel(model);
        const ParenetConfig& c = modelConfig(*loaded);
        modelDescription_ = QStringLiteral("config %1, input voxel %2 m")
                                .arg(QString::fromStdString(c.name))
                                .arg(c.initVoxelSize);
      } catch (const std::exception& error) {
        modelDescription_ =
            QStringLiteral("cannot be read: %1").arg(QString::fromUtf8(error.what()));
      }
    }
    parenetModel_->setText(QStringLiteral("loads %1: %2").arg(file, modelDescription_));
  }
  if (!modelProblem.isEmpty()) {
    parenetModel_->setText(modelProblem);
    if (s.engine == "parenet" || s.engine == "auto")
      problems << QStringLiteral("PARE-Net: %1").arg(modelProblem);
  }
  problems_->setText(problems.join(QLatin1Char('\n')));
  if (auto* buttons = findChild<QDialogButtonBox*>()) {
    buttons->button(QDialogButtonBox::Ok)->setEnabled(problems.isEmpty());
  }
}

}  // namespace pare::ui::detail
