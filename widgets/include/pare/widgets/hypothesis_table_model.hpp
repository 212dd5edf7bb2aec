#pragma once
/// @file hypothesis_table_model.hpp
/// @brief Every hypothesis of the session's result as a table row (sort it through a
///        QSortFilterProxyModel with sortRole() = kSortRole).

#include <QAbstractTableModel>
#include <QSortFilterProxyModel>

#include <vector>

namespace pare::ui {

class Session;

/// @brief Rows are the hypotheses of Session::result() in engine order. Columns: id (the winner
///        starred), its group (Session::poseGroups(): the same answer) and the group's support,
///        its inliers, its difference from the chosen pose (deg, m), RE / TE to the ground truth
///        (blank without one), the engine, and the point matches it came from (score and
///        residual under the hypothesis). The chosen pose's row is bold and reads "chosen"; sort
///        with HypothesisSortProxy to keep it on top.
/// @note Follows the session (result, ground truth, alignment, groups) by itself.
class HypothesisTableModel final : public QAbstractTableModel {
  Q_OBJECT

public:
  /// Engine: which engine proposed the hypothesis (the auto engine pools PARE-Net's and FPFH's).
  enum Column {
    Id,
    Pose,
    Support,
    Inliers,
    FromChosenDeg,
    FromChosenM,
    RotationError,
    TranslationError,
    Engine,
    FromMatches,
    ColumnCount
  };
  static constexpr int kSortRole = Qt::UserRole;                ///< numbers for sorting
  static constexpr int kHypothesisRole = Qt::UserRole + 1;      ///< the hypothesis index (int)
  static constexpr int kChosenRole = Qt::UserRole + 2;          ///< true on the chosen pose's row
  static constexpr int kChosenBackground[3] = {255, 228, 150};  ///< that row's background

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
  void refreshChosen();
  void refreshDistances();
  [[nodiscard]] QVariant display(int row, int column) const;
  [[nodiscard]] QVariant sortValue(int row, int column) const;

  Session& session_;
  std::vector<int> clusterOfRow_;
  std::vector<Errors> errors_;
  std::vector<Errors> fromChosen_;  ///< per row: rotation / translation from the alignment
  int chosen_ = -1;
};

/// @brief Sorts a HypothesisTableModel by its kSortRole, with the chosen pose's row first
///        whichever the column and order.
class HypothesisSortProxy final : public QSortFilterProxyModel {
  Q_OBJECT

public:
  using QSortFilterProxyModel::QSortFilterProxyModel;

protected:
  [[nodiscard]] bool lessThan(const QModelIndex& left, const QModelIndex& right) const override;
};

}  // namespace pare::ui
