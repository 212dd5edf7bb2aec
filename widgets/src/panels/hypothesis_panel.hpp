#pragma once
// Private: the Hypotheses dock: the sortable table, candidate poses, ambiguity warning,
// confidence, Accept / Show runner-up.

#include <QWidget>

class QLabel;
class QPushButton;
class QTableView;

namespace pare::ui {
class HypothesisSortProxy;
class HypothesisTableModel;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

class HypothesisPanel final : public QWidget {
  Q_OBJECT

public:
  HypothesisPanel(Session& session, QWidget* parent = nullptr);

  /// Selects (and so previews) hypothesis @p index; -1 clears the selection.
  void selectHypothesis(int index);
  /// The selected hypothesis, or -1.
  [[nodiscard]] int selectedHypothesis() const;
  /// Accepts the selected hypothesis; false without a selection.
  bool acceptSelected();
  /// Selects the representative of the runner-up pose; false without one.
  bool showRunnerUp();

private:
  void onResultChanged();
  void onSelectionChanged();
  void onPreviewChanged();
  void refreshSummary();

  Session& session_;
  HypothesisTableModel* model_;
  HypothesisSortProxy* proxy_;
  QLabel* confidence_;
  QLabel* warning_;
  QLabel* poses_;
  QTableView* table_;
  QPushButton* runnerUp_;
  QPushButton* accept_;
  QPushButton* clear_;
  QPushButton* toggle_;
  bool syncing_ = false;
};

}  // namespace pare::ui::detail
