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
  Table,
  Desk,
  Chair,
  Shelf,
  Cabinet,
  Sideboard,
  Bed,
  Sofa,
  Column,
  Lamp,
  Plant,
  Boxes,
  Bin,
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

/// @brief A fitted kitchen along a wall, @p length [m] long: base cabinets (recessed plinth,
///        doors, drawer stacks, maybe an oven) under a worktop with an overhang, a sink rim and
///        tap, a hob with pots, appliances and small things on it, maybe a fridge at one end
///        and, with @p wallUnits, wall cabinets (open shelves now and then, a hood over the hob).
///        Fronts, handles and rims give the many small edges of real kitchens. Kind Cabinet; its
///        back (-y) goes against the wall.
[[nodiscard]] FurnitureItem kitchenRun(float length, float roomHeight, bool wallUnits, SimRng& rng);

/// @brief An office workstation (kind Desk, back at -y): a desk on a steel frame or panel ends,
///        a modesty panel, maybe a drawer pedestal on castors and a computer tower, one or two
///        monitors tipped back and turned towards the sitter, keyboard and mouse, maybe an open
///        laptop and a desk lamp, papers and mugs.
[[nodiscard]] FurnitureItem workstation(SimRng& rng);

/// @brief A swivel chair (kind Chair, front +y): five-star base on castors, gas column, seat,
///        reclined backrest, armrests now and then.
[[nodiscard]] FurnitureItem swivelChair(SimRng& rng);

/// @brief A filing cabinet (kind Cabinet): 2-4 drawers with handles and label holders, narrow
///        or lateral.
[[nodiscard]] FurnitureItem filingCabinet(SimRng& rng);

/// @brief An open shelf of ring binders (kind Shelf), some leaning on the row; @p roomHeight [m]
///        bounds its height.
[[nodiscard]] FurnitureItem binderShelf(float roomHeight, SimRng& rng);

/// @brief A bed with soft bedding (kind Bed, headboard at -y): a rumpled duvet of overlapping
///        flattened ellipsoids, pillows leaning on the headboard, maybe a padded headboard and a
///        throw at the foot.
[[nodiscard]] FurnitureItem softBed(SimRng& rng);

/// @brief A bedside table (kind Cabinet): one or two drawers, usually a lamp, small things.
[[nodiscard]] FurnitureItem nightstand(SimRng& rng);

/// @brief An upholstered sofa, or with @p armchairOnly an armchair (kind Sofa, back at -y):
///        rounded seat and reclined back cushions, rolled arms, legs, throw pillows.
[[nodiscard]] FurnitureItem softSofa(SimRng& rng, bool armchairOnly);

/// @brief True for kinds placed with their back against a wall (shelves, beds, sofas...).
[[nodiscard]] bool standsAgainstWall(FurnitureKind kind);

/// @brief Adds @p count small objects (books, boxes, cups, bottles, balls) standing on the
///        horizontal rectangle [lo, hi] (local x/y) at height @p z.
void addClutter(std::vector<Primitive>& parts, const Eigen::Vector2f& lo, const Eigen::Vector2f& hi,
                float z, int count, SimRng& rng);

}  // namespace pare::sim
