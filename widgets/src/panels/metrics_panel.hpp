#pragma once
// Private: the Metrics dock: RE, TE, RMSE, inlier ratio with ground truth; inliers,
// confidence and timings always. Follows the displayed pose (the preview when there is one).

#include <QWidget>

class QLabel;

namespace pare::ui {
class Session;
}

namespace pare::ui::detail {

class MetricsPanel final : public QWidget {
  Q_OBJECT

public:
  MetricsPanel(Session& session, QWidget* parent = nullptr);

  /// The text of one value label ("re", "te", "rmse", "inlierRatio", "inliers", "confidence",
  /// "timings", "pose").
  [[nodiscard]] QString valueText(const QString& key) const;

private:
  void refresh();
  QLabel* addRow(const QString& title, const char* key);

  Session& session_;
  QLabel* pose_ = nullptr;
  QLabel* re_ = nullptr;
  QLabel* te_ = nullptr;
  QLabel* rmse_ = nullptr;
  QLabel* inlierRatio_ = nullptr;
  QLabel* within_ = nullptr;
  QLabel* inliers_ = nullptr;
  QLabel* confidence_ = nullptr;
  QLabel* timings_ = nullptr;
};

}  // namespace pare::ui::detail
