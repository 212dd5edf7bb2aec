#pragma once
/// @file furniture.hpp
/// @brief Procedural furniture built from analytic primitives, for the indoor scan simulator.
///
/// Sizes follow common European furniture dimensions (tables 72-78 cm high, seats 43-48 cm,
/// beds 90-180 x 190-210 cm, bookcases 25-40 cm deep...): plausible, not measured from a data set.

#include <pare/sim/ray_scene.hpp>
#include <pare/sim/sim_random.hpp>

#include <Eigen/Core>

#include <vector>

namespace pare::sim {

enum class FurnitureKind {
  Table, Desk, Chair, Shelf, Cabinet, Sideboard, Bed, Sofa, Column, Lamp, Plant, Boxes, Bin,
};

/// @brief A piece of furniture in its own frame: origin at the floor centre of its footprint,
///        x along its width, +y towards its front (the side used by a person), z up; metres.
struct FurnitureItem {
  FurnitureKind kind = FurnitureKind::Table;
  std::vector<Primitive> parts;
  Eigen::Vector2f halfSize = Eigen::Vector2f::Zero();  ///< [m] footprint half width, half depth
  float height = 0.0f;                                 ///< [m] top of the item
};

/// @brief A random item of @p kind. @p roomHeight [m] bounds tall items (columns reach it).
[[nodiscard]] FurnitureItem makeFurniture(FurnitureKind kind, float roomHeight, SimRng& rng);

/// @brief True for kinds placed with their back against a wall (shelves, beds, sofas...).
[[nodiscard]] bool standsAgainstWall(FurnitureKind kind);

/// @brief Adds @p count small objects (books, boxes, cups, bottles, balls) standing on the
///        horizontal rectangle [lo, hi] (local x/y) at height @p z.
void addClutter(std::vector<Primitive>& parts, const Eigen::Vector2f& lo, const Eigen::Vector2f& hi,
                float z, int count, SimRng& rng);

}  // namespace pare::sim
