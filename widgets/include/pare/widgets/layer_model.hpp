#pragma once
/// @file layer_model.hpp
/// @brief The legend of the 3D view: one checkable row per non-empty layer.

#include <pare/widgets/view_config.hpp>

#include <QAbstractListModel>
#include <QString>

#include <array>
#include <cstddef>
#include <vector>

namespace pare::ui {

class Session;

/// @brief Lists the layers that have something to draw (an engine without superpoints shows
///        no superpoint rows). The check state is the layer's visibility in the session's
///        ViewConfig; the decoration is its legend colour; kLegendRole explains the colours.
/// @note Follows the session by itself (clouds, result, preview, ground truth, view config).
class LayerModel final : public QAbstractListModel {
  Q_OBJECT

public:
  static constexpr int kLayerRole = Qt::UserRole;       ///< LayerId as int
  static constexpr int kLegendRole = Qt::UserRole + 1;  ///< one-line colour legend
  static constexpr int kCountRole = Qt::UserRole + 2;   ///< number of items drawn

  explicit LayerModel(Session& session, QObject* parent = nullptr);

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  [[nodiscard]] Qt::ItemFlags flags(const QModelIndex& index) const override;

  /// @brief Items in a layer (points, lines); 0 means the layer is hidden from the list.
  [[nodiscard]] std::size_t itemCount(LayerId id) const noexcept;
  [[nodiscard]] bool isListed(LayerId id) const noexcept { return itemCount(id) > 0; }
  /// @brief Row of @p id, or -1 when it is not listed.
  [[nodiscard]] int rowOf(LayerId id) const noexcept;
  /// @brief Sets the wanted visibility in the session's ViewConfig.
  void setLayerVisible(LayerId id, bool visible);
  /// @brief The legend line of @p id (also for unlisted layers).
  [[nodiscard]] QString legend(LayerId id) const;
  [[nodiscard]] static QString name(LayerId id);

private:
  void refresh();

  Session& session_;
  std::array<std::size_t, kLayerCount> counts_{};
  std::size_t shownPointMatches_ = 0;  ///< point matches drawn (ViewConfig's filter and limit)
  std::vector<LayerId> rows_;
};

}  // namespace pare::ui
