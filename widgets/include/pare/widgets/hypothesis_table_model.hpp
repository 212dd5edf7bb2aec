#pragma once
/// @file hypothesis_table_model.hpp
/// @brief Every hypothesis of the session's result as a table row (sort it through a
///        QSortFilterProxyModel with sortRole() = kSortRole).

#include <QAbstractTableModel>

#include <vector>

namespace pare::ui {

class Session;

/// @brief Rows are the hypotheses of Session::result() in engine order. Columns: id, candidate
///        pose (cluster), the point matches it came from, inlier count, and RE / TE to the
///        ground truth (blank without one). The winner is bold, the accepted one checked.
/// @note Follows the session (result, ground truth, accepted hypothesis) by itself.
class HypothesisTableModel final : public QAbstractTableModel {
  Q_OBJECT

public:
  /// Engine: which engine proposed the hypothesis (the auto engine pools PARE-Net's and FPFH's).
  enum Column {
    Id,
    Pose,
    FromMatches,
    Inliers,
    RotationError,
    TranslationError,
    Engine,
    ColumnCount
  };
  static constexpr int kSortRole = Qt::UserRole;            ///< numbers for sorting
  static constexpr int kHypothesisRole = Qt::UserRole + 1;  ///< the hypothesis index (int)

  explicit HypothesisTableModel(Session& session, QObject* parent = nullptr);

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role) const override;

  /// @brief True when the RE / TE columns have values (ground truth loaded).
  [[nodiscard]] bool hasErrors() const noexcept { return !errors_.empty(); }

private:
  struct Errors {
    double re = 0.0;
    double te = 0.0;
  };

  void reset();
  void refreshAccepted();
  [[nodiscard]] QVariant display(int row, int column) const;
  [[nodiscard]] QVariant sortValue(int row, int column) const;

  Session& session_;
  std::vector<int> clusterOfRow_;
  std::vector<Errors> errors_;
  int accepted_ = -1;
};

}  // namespace pare::ui
