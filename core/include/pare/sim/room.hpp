#pragma once
/// @file room.hpp
/// @brief Procedural indoor rooms: floor outline, walls with doors and windows, optional ceiling,
///        furniture and wall fittings, all as analytic primitives (world z up, metres).

#include <pare/sim/furniture.hpp>
#include <pare/sim/ray_scene.hpp>
#include <pare/sim/sim_random.hpp>

#include <Eigen/Core>

#include <vector>

namespace pare::sim {

/// @brief Room generator settings. Ranges match ordinary homes and offices (and the 3DMatch /
///        7-Scenes / SUN3D rooms: single rooms a few metres across).
struct RoomConfig {
  float minSide = 2.5f;            ///< [m] shortest wall of a rectangular room
  float maxSide = 8.0f;            ///< [m] longest side of the room's bounding rectangle
  float minHeight = 2.4f;          ///< [m] floor to ceiling
  float maxHeight = 3.2f;          ///< [m]
  double lShapeProbability = 0.3;  ///< share of L-shaped rooms
  double ceilingProbability = 0.85;
  double windowsPerWall = 0.35;       ///< mean number of windows per wall
  float itemsPerSquareMetre = 0.45f;  ///< furniture density (before chairs around tables)
  int maxItems = 30;
  /// Extra small objects per m² of furniture top (tables, desks, cabinets, sideboards, low
  /// shelves), plus floor clutter, wall shelves and irregular piles in proportion. 0 (default):
  /// none, the rooms of the scenes made before it existed. The extra objects come from their own
  /// random stream and block nothing, so a seed keeps its room and camera path with or without
  /// them. Real 3DMatch fragments are rougher than ScanSim's default rooms (see pare sim --help).
  float extraClutter = 0.0f;
  /// Share of rooms with a fitted kitchen (kitchenRun(): base and wall cabinets with fronts and
  /// handles, worktop, sink, hob, appliances) along one or two walls. 0 (default): none, the
  /// rooms as before; with it the furniture and camera path change, since the kitchen takes
  /// floor space first. The edges of kitchen fronts are much of what makes real rooms rough.
  double kitchenProbability = 0.0;
  /// Share of office rooms: 2-6 workstations (workstation(), swivelChair()) against the walls or
  /// back to back with a screen between them, filing cabinets, binder shelves, a whiteboard.
  /// They take floor space after a kitchen and before the other furniture. 0 (default): none,
  /// the rooms as before. Tipped screens, backrests and leaning binders give surfaces that are
  /// neither level nor upright, which the other furniture lacks.
  double officeProbability = 0.0;
  /// Share of rooms with soft furnishings (bedrooms, living rooms, hotel rooms): curtains at the
  /// windows, a bed with a rumpled duvet and pillows, bedside tables with lamps, an upholstered
  /// sofa and armchairs, bags and heaps of clothes (softBed(), softSofa(): ellipsoids, the rounded
  /// surfaces the boxes of the other furniture lack). Placed after kitchen and office. 0 (default):
  /// none, the rooms as before.
  double softProbability = 0.0;
  float wallThickness = 0.15f;  ///< [m]
};

/// @brief A 2-D oriented rectangle on the floor.
struct Footprint {
  Eigen::Vector2f center = Eigen::Vector2f::Zero();    ///< [m]
  Eigen::Vector2f halfSize = Eigen::Vector2f::Zero();  ///< [m] along the rotated x / y
  float yaw = 0.0f;                                    ///< [rad]
};

/// @brief True when the rectangles intersect once their gap must be at least @p margin [m]
///        (each grown by margin / 2; separating axes).
[[nodiscard]] bool footprintsOverlap(const Footprint& a, const Footprint& b, float margin = 0.0f);

/// @brief A door or window: a hole in wall @p wall (outline edge i, from vertex i to i + 1).
struct WallOpening {
  int wall = 0;
  float begin = 0.0f;   ///< [m] along the wall from vertex i
  float end = 0.0f;     ///< [m]
  float bottom = 0.0f;  ///< [m] above the floor (0 for doors)
  float top = 0.0f;     ///< [m]
  bool door = false;
};

/// @brief A generated room.
struct Room {
  std::vector<Eigen::Vector2f>
      outline;          ///< [m] floor polygon, counter-clockwise, axis-aligned edges
  float height = 2.6f;  ///< [m]
  bool hasCeiling = true;
  std::vector<WallOpening> openings;
  std::vector<Primitive> primitives;         ///< everything a sensor can see
  std::vector<Footprint> obstacles;          ///< furniture and door keep-clear areas, for walking
  std::vector<Eigen::Vector3f> lookTargets;  ///< [m] points an operator would aim the camera at
  int numFurniture = 0;
  int numKitchenRuns = 0;   ///< fitted kitchens (RoomConfig::kitchenProbability), in numFurniture
  int numWorkstations = 0;  ///< office desks (RoomConfig::officeProbability), in numFurniture
  int numSoftItems = 0;  ///< beds, bedside tables, sofas, armchairs (RoomConfig::softProbability)

  /// @brief True when @p p is strictly inside the floor outline.
  [[nodiscard]] bool contains(const Eigen::Vector2f& p) const;
  /// @brief Distance [m] from @p p to the nearest wall (outline edge).
  [[nodiscard]] float wallDistance(const Eigen::Vector2f& p) const;
  /// @brief True when the whole rectangle lies inside the outline.
  [[nodiscard]] bool containsFootprint(const Footprint& f) const;
};

/// @brief Places furniture, chairs and wall fittings in a room that has its walls: appends to
///        primitives, obstacles and lookTargets.
void furnishRoom(Room& room, const RoomConfig& config, SimRng& rng);

/// @brief A random room (outline, walls, openings, then furnishRoom()), deterministic from the
///        state of @p rng.
[[nodiscard]] Room generateRoom(const RoomConfig& config, SimRng& rng);

}  // namespace pare::sim
