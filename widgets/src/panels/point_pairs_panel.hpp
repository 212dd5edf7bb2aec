#pragma once
// Private: the Point pairs dock: manual alignment from picked point pairs. With "Pick point
// pairs" on, a click on the view picks the nearest drawn point (source or target); pairs form
// as source/target picks alternate; three or more give the alignment (one undoable step), which
// ICP can refine right away.

#include <pare/widgets/model/point_pairs.hpp>

#include <QWidget>

class QCheckBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace pare::ui {
class CloudView;
class MainWindow;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

class PointPairsPanel final : public QWidget {
  Q_OBJECT

public:
  PointPairsPanel(MainWindow& window, QWidget* parent = nullptr);

  [[nodiscard]] const PointPairs& pairs() const noexcept { return pairs_; }
  /// Adds a pick as a click would (tests and scripts).
  void addPick(const PickedPoint& pick);
  /// Pushes the pairs' alignment; with @p refine, then runs ICP from it. False (reason in the
  /// panel) without a valid alignment.
  bool align(bool refine);
  void setPicking(bool on);
  /// True while clicks in the view pick points.
  [[nodiscard]] bool isPicking() const;

private:
  void onClicked(const QPoint& position);
  void refresh();

  MainWindow& window_;
  Session& session_;
  CloudView& view_;
  PointPairs pairs_;
  QCheckBox* picking_;
  QTableWidget* table_;
  QLabel* status_;
  QPushButton* align_;
  QPushButton* alignIcp_;
};

}  // namespace pare::ui::detail
