#pragma once
// Private: the Batch dock: the open set's summary, the results table with its filters, Run and
// Cancel with progress; opening a row loads that pair with its stored result.

#include <QWidget>

class QComboBox;
class QLabel;
class QPushButton;
class QTableView;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

class BatchFilterProxy;
class BatchPlot;
class BatchTableModel;

class BatchPanel final : public QWidget {
  Q_OBJECT

public:
  explicit BatchPanel(MainWindow& window, QWidget* parent = nullptr);

  /// @brief Selects and opens the next (@p step 1) or previous (-1) failure after the current
  ///        row, in table order. False when there is none.
  bool openNextFailure(int step);
  [[nodiscard]] QTableView& table() noexcept { return *table_; }

private:
  void refreshSummary();
  void openRow(const QModelIndex& index);

  MainWindow& window_;
  BatchTableModel* model_;
  BatchFilterProxy* proxy_;
  QLabel* summary_;
  QLabel* progress_;
  QComboBox* filter_;
  QComboBox* compare_;
  QTableView* table_;
  QPushButton* run_;
  QPushButton* cancel_;
  BatchPlot* plot_ = nullptr;
};

}  // namespace pare::ui::detail
