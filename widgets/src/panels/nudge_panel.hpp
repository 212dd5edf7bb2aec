#pragma once
// Private: the Nudge tab: move the source by hand in steps (CloudCompare's translate / rotate
// tool), then refine with ICP.

#include <QWidget>

#include <Eigen/Geometry>

class QDoubleSpinBox;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

/// Buttons that translate the source along the target frame's axes and turn it about them
/// (through the centre of the source as shown), one step per click; consecutive nudges are one
/// history entry. The translation step follows the data (the inlier radius) until the user sets
/// it.
class NudgePanel final : public QWidget {
  Q_OBJECT

public:
  explicit NudgePanel(MainWindow& window, QWidget* parent = nullptr);

  /// @brief One step: @p axis 0-2, @p sign +1 / -1; rotate or translate.
  void nudge(int axis, int sign, bool rotate);

private:
  MainWindow& window_;
  QDoubleSpinBox* step_;
  QDoubleSpinBox* angle_;
  bool stepByUser_ = false;
};

}  // namespace pare::ui::detail
