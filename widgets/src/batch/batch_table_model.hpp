#pragma once
// Private: the batch view's results table (one row per pair of the open set) and its filters.

#include <QAbstractTableModel>
#include <QSortFilterProxyModel>

#include <cstddef>

namespace pare::ui {
class BatchSession;
}

namespace pare::ui::detail {

/// Rows follow the BatchSession (opened, pairDone). Sort with kSortRole (numbers). Columns:
/// pair, set, then RotationError..Registered for each engine (the second engine's block after
/// the first's, headers naming the engine), then Corrected.
class BatchTableModel final : public QAbstractTableModel {
  Q_OBJECT

public:
  enum Column {
    Pair,
    Label,
    RotationError,
    TranslationError,
    Rmse,
    InlierRatio,
    Inliers,
    Confidence,
    Seconds,
    Registered,
    Corrected,  ///< with one engine; column(Corrected) in general
  };
  static constexpr int kPerEngine = Registered - RotationError + 1;
  static constexpr int kSortRole = Qt::UserRole;
  static constexpr int kPairRole = Qt::UserRole + 1;    ///< the pair's index in the set
  static constexpr int kFailedRole = Qt::UserRole + 2;  ///< ran and not registered, or error
  /// The engine whose column block the cell is in (0 for the pair, set and Corrected columns).
  static constexpr int kEngineRole = Qt::UserRole + 3;

  explicit BatchTableModel(BatchSession& batch, QObject* parent = nullptr);

  /// @brief The column showing @p kind for engine @p engine (Pair, Label, Corrected: once).
  [[nodiscard]] int column(Column kind, int engine = 0) const;

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role) const override;

private:
  /// A column's kind (Pair .. Corrected) and the engine whose block it is in.
  struct Place {
    int kind;
    std::size_t engine;
  };
  [[nodiscard]] Place place(int column) const;

  BatchSession& batch_;
};

/// Which rows the table shows (failures and confidence: of the first engine).
enum class BatchFilter { All, Failures, LowConfidence, LowOverlap, NotRun, Disagreeing };

class BatchFilterProxy final : public QSortFilterProxyModel {
  Q_OBJECT

public:
  explicit BatchFilterProxy(BatchSession& batch, QObject* parent = nullptr);
  void setFilter(BatchFilter filter);
  [[nodiscard]] BatchFilter filter() const noexcept { return filter_; }

protected:
  [[nodiscard]] bool filterAcceptsRow(int row, const QModelIndex& parent) const override;

private:
  BatchSession& batch_;
  BatchFilter filter_ = BatchFilter::All;
};

}  // namespace pare::ui::detail
