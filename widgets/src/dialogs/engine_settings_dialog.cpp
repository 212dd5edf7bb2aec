#include "engine_settings_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QStringList>
#include <QVBoxLayout>

namespace pare::ui::detail {

namespace {

QDoubleSpinBox* metres(double hi, QWidget* parent) {
  auto* spin = new QDoubleSpinBox(parent);
  spin->setRange(0.0, hi);
  spin->setDecimals(4);
  spin->setSingleStep(0.005);
  spin->setSuffix(QStringLiteral(" m"));
  return spin;
}

QSpinBox* count(int lo, int hi, QWidget* parent) {
  auto* spin = new QSpinBox(parent);
  spin->setRange(lo, hi);
  return spin;
}

}  // namespace

EngineSettingsDialog::EngineSettingsDialog(QWidget* parent)
    : QDialog(parent),
      engine_(new QComboBox(this)),
      fpfhVoxel_(metres(10.0, this)),
      fpfhDistance_(new QDoubleSpinBox(this)),
      fpfhIterations_(count(1, 100000000, this)),
      fpfhSeed_(count(0, 2147483647, this)),
      fpfhRecorded_(count(0, 100000, this)),
      fpfhMutual_(new QCheckBox(QStringLiteral("mutual nearest features only"), this)),
      fpfhIcp_(new QCheckBox(QStringLiteral("refine with ICP"), this)),
      adaptVoxel_(new QCheckBox(QStringLiteral("adapt voxel sizes to the clouds' scale"), this)),
      icpMethod_(new QComboBox(this)),
      icpVoxel_(metres(10.0, this)),
      icpDistance_(metres(100.0, this)),
      icpIterations_(count(1, 100000, this)),
      parenetWeights_(new QLineEdit(this)),
      parenetConfig_(new QComboBox(this)),
      parenetThreads_(count(0, 256, this)),
      parenetVoxelize_(new QCheckBox(QStringLiteral("voxelise input at the model's voxel"), this)),
      parenetExactKnn_(new QCheckBox(QStringLiteral("exact reference k-NN order (slower)"), this)),
      parenetVerify_(new QCheckBox(QStringLiteral("verify hypotheses with ICP"), this)),
      parenetVerifyStarts_(count(1, 10000, this)),
      parenetGridPlacements_(count(1, ParenetEngineConfig::kMaxGridPlacements, this)),
      parenetModel_(new QLabel(this)),
      problems_(new QLabel(this)) {
  setWindowTitle(QStringLiteral("Engine settings"));
  for (const std::string& name : engineNames()) {
    engine_->addItem(QString::fromStdString(name));
  }
  for (const std::string& name : parenetConfigNames()) {
    parenetConfig_->addItem(QString::fromStdString(name));
  }
  parenetWeights_->setObjectName(QStringLiteral("parenetWeights"));
  parenetWeights_->setPlaceholderText(QStringLiteral("bundled model of the config"));
  parenetWeights_->setToolTip(QStringLiteral(
      "A model file (.pt) saved by pare train; empty = the bundled model of the config; "
      "'random' = untrained weights (speed tests only)"));
  parenetThreads_->setSpecialValueText(QStringLiteral("all cores"));
  parenetModel_->setWordWrap(true);
  auto* parenet = new QGroupBox(QStringLiteral("PARE-Net"), this);
  auto* parenetForm = new QFormLayout(parenet);
  auto* weightsRow = new QHBoxLayout;
  auto* browse = new QPushButton(QStringLiteral("Browse..."), this);
  weightsRow->addWidget(parenetWeights_);
  weightsRow->addWidget(browse);
  parenetForm->addRow(QStringLiteral("Model file"), weightsRow);
  parenetForm->addRow(QStringLiteral("Config"), parenetConfig_);
  parenetForm->addRow(QStringLiteral("Threads"), parenetThreads_);
  parenetForm->addRow(parenetVoxelize_);
  parenetForm->addRow(parenetExactKnn_);
  parenetVerify_->setToolTip(QStringLiteral(
      "Refine the network's pose and its best distinct hypotheses with ICP and keep the one that "
      "fits the clouds best. Off: the network's own (LGR) pose, as the paper evaluates it."));
  parenetForm->addRow(parenetVerify_);
  parenetForm->addRow(QStringLiteral("Poses verified"), parenetVerifyStarts_);
  connect(parenetVerify_, &QCheckBox::toggled, parenetVerifyStarts_, &QWidget::setEnabled);
  parenetGridPlacements_->setObjectName(QStringLiteral("parenetGridPlacements"));
  parenetGridPlacements_->setToolTip(QStringLiteral(
      "Run the network on this many placements of its voxel grids and keep the pose that the most "
      "pooled point matches support. Where the grids fall can decide a hard pair; each placement "
      "costs one more run. 1 = the reference's grids only."));
  parenetForm->addRow(QStringLiteral("Grid placements"), parenetGridPlacements_);
  parenetForm->addRow(parenetModel_);
  connect(browse, &QPushButton::clicked, this, &EngineSettingsDialog::browseWeights);
  connect(parenetWeights_, &QLineEdit::textChanged, this, &EngineSettingsDialog::validateFields);
  connect(parenetConfig_, &QComboBox::currentTextChanged, this,
          &EngineSettingsDialog::validateFields);
  connect(engine_, &QComboBox::currentTextChanged, this, &EngineSettingsDialog::validateFields);
  icpMethod_->addItems({QStringLiteral("point-to-point"), QStringLiteral("point-to-plane"),
                        QStringLiteral("gicp")});
  fpfhDistance_->setRange(0.1, 100.0);
  auto* fpfh = new QGroupBox(QStringLiteral("FPFH + RANSAC"), this);
  auto* fpfhForm = new QFormLayout(fpfh);
  fpfhForm->addRow(QStringLiteral("Voxel size"), fpfhVoxel_);
  fpfhForm->addRow(QStringLiteral("Inlier distance \u00d7 voxel"), fpfhDistance_);
  fpfhForm->addRow(QStringLiteral("Max iterations"), fpfhIterations_);
  fpfhForm->addRow(QStringLiteral("Seed"), fpfhSeed_);
  fpfhForm->addRow(QStringLiteral("Hypotheses kept"), fpfhRecorded_);
  fpfhForm->addRow(fpfhMutual_);
  fpfhForm->addRow(fpfhIcp_);
  auto* icp = new QGroupBox(QStringLiteral("ICP"), this);
  auto* icpForm = new QFormLayout(icp);
  icpForm->addRow(QStringLiteral("Method"), icpMethod_);
  icpForm->addRow(QStringLiteral("Voxel size"), icpVoxel_);
  icpForm->addRow(QStringLiteral("Max correspondence distance"), icpDistance_);
  icpForm->addRow(QStringLiteral("Max iterations"), icpIterations_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  auto* layout = new QVBoxLayout(this);
  auto* top = new QFormLayout;
  top->addRow(QStringLiteral("Run engine"), engine_);
  adaptVoxel_->setObjectName(QStringLiteral("adaptVoxel"));
  adaptVoxel_->setToolTip(QStringLiteral(
      "FPFH and ICP: the voxel sizes below are for room-scale scans. When a cloud would keep fewer "
      "than 2 000 or more than 60 000 points (a small object, a large LiDAR sweep), use the voxel "
      "that keeps about that many instead; the result's status says which."));
  top->addRow(adaptVoxel_);
  layout->addLayout(top);
  layout->addWidget(parenet);
  layout->addWidget(fpfh);
  layout->addWidget(icp);
  layout->addWidget(problems_);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  for (auto* spin : {fpfhVoxel_, fpfhDistance_, icpVoxel_, icpDistance_}) {
    connect(spin, &QDoubleSpinBox::valueChanged, this, &EngineSettingsDialog::validateFields);
  }
  setConfig(EngineSettings{});
}

EngineSettings EngineSettingsDialog::config() const {
  EngineSettings s = base_;
  s.engine = engine_->currentText().toStdString();
  s.fpfh.voxelSize = fpfhVoxel_->value();
  s.fpfh.distanceFactor = fpfhDistance_->value();
  s.fpfh.maxIterations = fpfhIterations_->value();
  s.fpfh.seed = static_cast<std::uint64_t>(fpfhSeed_->value());
  s.fpfh.maxRecordedHypotheses = fpfhRecorded_->value();
  s.fpfh.mutualFilter = fpfhMutual_->isChecked();
  s.fpfh.refineWithIcp = fpfhIcp_->isChecked();
  s.fpfh.adaptVoxel = adaptVoxel_->isChecked();
  s.icp.adaptVoxel = adaptVoxel_->isChecked();
  s.icp.method = icpMethodFromString(icpMethod_->currentText().toStdString());
  s.icp.voxelSize = icpVoxel_->value();
  s.icp.maxCorrespondenceDistance = icpDistance_->value();
  s.icp.maxIterations = icpIterations_->value();
  s.parenet.weights = parenetWeights_->text().trimmed().toStdString();
  s.parenet.config = parenetConfig_->currentText().toStdString();
  s.parenet.engine.numThreads = parenetThreads_->value();
  s.parenet.engine.voxelizeInput = parenetVoxelize_->isChecked();
  s.parenet.engine.referenceKnnOrder = parenetExactKnn_->isChecked();
  s.parenet.engine.verifyWithIcp = parenetVerify_->isChecked();
  s.parenet.engine.verifyCandidates = parenetVerifyStarts_->value();
  s.parenet.engine.gridPlacements = parenetGridPlacements_->value();
  return s;
}

void EngineSettingsDialog::setConfig(const EngineSettings& settings) {
  base_ = settings;
  engine_->setCurrentText(QString::fromStdString(settings.engine));
  fpfhVoxel_->setValue(settings.fpfh.voxelSize);
  fpfhDistance_->setValue(settings.fpfh.distanceFactor);
  fpfhIterations_->setValue(settings.fpfh.maxIterations);
  fpfhSeed_->setValue(static_cast<int>(settings.fpfh.seed & 0x7fffffffU));
  fpfhRecorded_->setValue(settings.fpfh.maxRecordedHypotheses);
  fpfhMutual_->setChecked(settings.fpfh.mutualFilter);
  fpfhIcp_->setChecked(settings.fpfh.refineWithIcp);
  adaptVoxel_->setChecked(settings.fpfh.adaptVoxel);
  icpMethod_->setCurrentText(QLatin1String(toString(settings.icp.method)));
  icpVoxel_->setValue(settings.icp.voxelSize);
  icpDistance_->setValue(settings.icp.maxCorrespondenceDistance);
  icpIterations_->setValue(settings.icp.maxIterations);
  parenetWeights_->setText(QString::fromStdString(settings.parenet.weights));
  parenetConfig_->setCurrentText(QString::fromStdString(settings.parenet.config));
  parenetThreads_->setValue(settings.parenet.engine.numThreads);
  parenetVoxelize_->setChecked(settings.parenet.engine.voxelizeInput);
  parenetExactKnn_->setChecked(settings.parenet.engine.referenceKnnOrder);
  parenetVerify_->setChecked(settings.parenet.engine.verifyWithIcp);
  parenetVerifyStarts_->setValue(settings.parenet.engine.verifyCandidates);
  parenetVerifyStarts_->setEnabled(settings.parenet.engine.verifyWithIcp);
  parenetGridPlacements_->setValue(settings.parenet.engine.gridPlacements);
  validateFields();
}

void EngineSettingsDialog::validateFields() {
  const EngineSettings s = config();
  QStringList problems;
  for (const std::string& p : validate(s.fpfh)) {
    problems << QStringLiteral("FPFH: %1").arg(QString::fromStdString(p));
  }
  for (const std::string& p : validate(s.icp)) {
    problems << QStringLiteral("ICP: %1").arg(QString::fromStdString(p));
  }
  // PARE-Net: say which model would load; a missing one blocks only when it is the run engine.
  const std::filesystem::path model = parenetModelFile(s.parenet);
  QString modelProblem;
  if (s.parenet.weights == "random") {
    parenetModel_->setText(QStringLiteral("untrained weights of %1: for speed tests only")
                               .arg(QString::fromStdString(s.parenet.config)));
  } else if (model.empty()) {
    modelProblem = QStringLiteral("no bundled model for config %1; choose a model file")
                       .arg(QString::fromStdString(s.parenet.config));
  } else if (!QFileInfo(QString::fromStdString(model.string())).isFile()) {
    modelProblem = QStringLiteral("model file %1 does not exist")
                       .arg(QString::fromStdString(model.string()));
  } else {
    parenetModel_->setText(
        QStringLiteral("loads %1").arg(QString::fromStdString(model.string())));
  }
  if (!modelProblem.isEmpty()) {
    parenetModel_->setText(modelProblem);
    if (s.engine == "parenet") {
      problems << QStringLiteral("PARE-Net: %1").arg(modelProblem);
    }
  }
  problems_->setText(problems.join(QLatin1Char('\n')));
  if (auto* buttons = findChild<QDialogButtonBox*>()) {
    buttons->button(QDialogButtonBox::Ok)->setEnabled(problems.isEmpty());
  }
}

void EngineSettingsDialog::browseWeights() {
  const QString file = QFileDialog::getOpenFileName(
      this, QStringLiteral("PARE-Net model"), parenetWeights_->text(),
      QStringLiteral("PARE Workbench models (*.pt);;All files (*)"));
  if (!file.isEmpty()) {
    parenetWeights_->setText(file);
  }
}

}  // namespace pare::ui::detail
