#pragma once
// Private: the Data dock: what was loaded and how the engines will see it (units check, voxel
// fit, PARE-Net's predicted memory). Recomputed when a cloud or the engine settings change.

#include <pare/widgets/model/data_check.hpp>

#include <QWidget>

#include <memory>

class QLabel;

namespace pare::ui {
class Session;
}

namespace pare::ui::detail {

class DataPanel final : public QWidget {
  Q_OBJECT

public:
  explicit DataPanel(Session& session, QWidget* parent = nullptr);

  [[nodiscard]] const DataCheck& check() const noexcept { return check_; }

Q_SIGNALS:
  /// The check was recomputed; @p warnings is empty when everything looks plausible.
  void checked(QStringList warnings);

private:
  void refresh();

  Session& session_;
  DataCheck check_;
  /// CloudStats of the source (0) and target (1) clouds they were computed for: kept while the
  /// session shows the same cloud, so an engine-settings change does not redo them.
  std::shared_ptr<const PointCloud> statsCloud_[2];
  CloudStats stats_[2];
  QLabel* summary_;
  QLabel* warnings_;
};

}  // namespace pare::ui::detail
