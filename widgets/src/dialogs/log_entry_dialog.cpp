#include "log_entry_dialog.hpp"

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QSpinBox>

#include <limits>

namespace pare::ui::detail {

namespace {

QSpinBox* makeSpin(int minimum, QWidget* parent) {
  auto* spin = new QSpinBox(parent);
  spin->setRange(minimum, std::numeric_limits<int>::max());
  return spin;
}

}  // namespace

LogEntryDialog::LogEntryDialog(QWidget* parent)
    : QDialog(parent), id0_(makeSpin(0, this)), id1_(makeSpin(0, this)), count_(makeSpin(1, this)) {
  setWindowTitle(QStringLiteral("3DMatch .log entry"));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  auto* form = new QFormLayout(this);
  form->addRow(QStringLiteral("id0 (target fragment)"), id0_);
  form->addRow(QStringLiteral("id1 (source fragment)"), id1_);
  form->addRow(QStringLiteral("fragments in scene"), count_);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  setConfig(LogEntryConfig{});
}

LogEntryConfig LogEntryDialog::config() const {
  return {id0_->value(), id1_->value(), count_->value()};
}

void LogEntryDialog::setConfig(const LogEntryConfig& config) {
  id0_->setValue(config.id0);
  id1_->setValue(config.id1);
  count_->setValue(config.numFragments);
}

}  // namespace pare::ui::detail
