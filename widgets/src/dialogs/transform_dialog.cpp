#include "transform_dialog.hpp"

#include <pare/io/transform_io.hpp>

#include <QDialogButtonBox>
#include <QFontDatabase>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QVBoxLayout>

#include <exception>
#include <optional>
#include <vector>

namespace pare::ui::detail {

namespace {

/// The 16 numbers of @p text as a rigid transform; the problem otherwise.
std::optional<Eigen::Isometry3d> parse(const QString& text, QString& problem) {
  static const QRegularExpression kSeparators(QStringLiteral("[\\s,;\\[\\]]+"));
  const QStringList tokens = text.split(kSeparators, Qt::SkipEmptyParts);
  if (tokens.size() != 16) {
    problem = QStringLiteral("need 16 numbers, got %1").arg(tokens.size());
    return std::nullopt;
  }
  std::vector<double> values;
  for (const QString& token : tokens) {
    bool ok = false;
    values.push_back(token.toDouble(&ok));
    if (!ok) {
      problem = QStringLiteral("not a number: %1").arg(token);
      return std::nullopt;
    }
  }
  try {
    return io::transformFromRowMajor(values.data(), "transform");
  } catch (const std::exception& error) {
    problem = QString::fromUtf8(error.what());
    return std::nullopt;
  }
}

}  // namespace

TransformDialog::TransformDialog(QWidget* parent)
    : QDialog(parent), text_(new QPlainTextEdit(this)), problem_(new QLabel(this)) {
  setWindowTitle(QStringLiteral("Set alignment T_target_source"));
  text_->setObjectName(QStringLiteral("transformText"));
  text_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  problem_->setObjectName(QStringLiteral("transformProblem"));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(QStringLiteral("4\u00d74 row-major, p_target = T p_source:"), this));
  layout->addWidget(text_);
  layout->addWidget(problem_);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(text_, &QPlainTextEdit::textChanged, this, &TransformDialog::validateText);
  setConfig(Eigen::Isometry3d::Identity());
  resize(520, 260);
}

Eigen::Isometry3d TransformDialog::config() const {
  QString ignored;
  return parse(text_->toPlainText(), ignored).value_or(Eigen::Isometry3d::Identity());
}

void TransformDialog::setConfig(const Eigen::Isometry3d& T_target_source) {
  text_->setPlainText(QString::fromStdString(io::formatTransform(T_target_source)));
}

void TransformDialog::validateText() {
  QString problem;
  const bool valid = parse(text_->toPlainText(), problem).has_value();
  problem_->setText(valid ? QString() : problem);
  if (auto* buttons = findChild<QDialogButtonBox*>()) {
    buttons->button(QDialogButtonBox::Ok)->setEnabled(valid);
  }
}

}  // namespace pare::ui::detail
