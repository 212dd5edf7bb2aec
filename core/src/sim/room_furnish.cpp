// Furniture placement and wall fittings for generated rooms.
#include <pare/sim/room.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace pare::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;

float uni(SimRng& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }

struct Wall {
  V2 start, dir, in;  // in = unit normal pointing into the room
  float length = 0.0f;
  float yaw = 0.0f;   // yaw that turns an item's +y (front) to `in`
};

Wall wall(const Room& room, int i) {
  const V2& a = room.outline[static_cast<std::size_t>(i)];
  const V2& b = room.outline[(static_cast<std::size_t>(i) + 1) % room.outline.size()];
  Wall w;
  w.start = a;
  w.length = (b - a).norm();
  w.dir = (b - a) / w.length;
  w.in = V2(-w.dir.y(), w.dir.x());
  w.yaw = std::atan2(-w.in.x(), w.in.y());
  return w;
}

/// Free of obstacles (grown by @p margin) and inside the room.
bool fits(const Room& room, const Footprint& f, float margin, int ignore = -1) {
  if (!room.containsFootprint(f)) return false;
  for (std::size_t i = 0; i < room.obstacles.size(); ++i) {
    if (static_cast<int>(i) != ignore && footprintsOverlap(f, room.obstacles[i], margin)) return false;
  }
  return true;
}

void commit(Room& room, const FurnitureItem& item, const Footprint& f) {
  const Eigen::Isometry3f T(Eigen::Translation3f(f.center.x(), f.center.y(), 0.0f) *
                            Eigen::AngleAxisf(f.yaw, V3::UnitZ()));
  for (const Primitive& p : item.parts) room.primitives.push_back(placed(p, T));
  room.obstacles.push_back(f);
  room.lookTargets.emplace_back(f.center.x(), f.center.y(), std::clamp(0.6f * item.height, 0.3f, 1.4f));
  ++room.numFurniture;
}

/// Blocked by an opening for an item of height @p h spanning [s0, s1] of wall @p wallIndex.
bool blockedByOpening(const Room& room, int wallIndex, float s0, float s1, float h) {
  for (const WallOpening& o : room.openings) {
    if (o.wall != wallIndex || s1 < o.begin - 0.05f || o.end + 0.05f < s0) continue;
    if (o.door || h > o.bottom - 0.05f) return true;
  }
  return false;
}

bool placeAgainstWall(Room& room, const FurnitureItem& item, SimRng& rng, Footprint& out) {
  const int walls = static_cast<int>(room.outline.size());
  for (int attempt = 0; attempt < 12; ++attempt) {
    const int i = rng.index(walls);
    const Wall w = wall(room, i);
    const float hw = item.halfSize.x();
    if (w.length < 2.0f * hw + 0.1f) continue;
    const float s = uni(rng, hw + 0.02, w.length - hw - 0.02);
    if (blockedByOpening(room, i, s - hw, s + hw, item.height)) continue;
    const V2 c = w.start + w.dir * s + w.in * (item.halfSize.y() + 0.01f);
    const Footprint f{c, item.halfSize, w.yaw};
    if (!fits(room, f, 0.05f)) continue;
    out = f;
    commit(room, item, f);
    return true;
  }
  return false;
}

bool placeFreeStanding(Room& room, const FurnitureItem& item, SimRng& rng, float margin, Footprint& out) {
  V2 lo = V2::Constant(1e30f), hi = V2::Constant(-1e30f);
  for (const V2& v : room.outline) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  for (int attempt = 0; attempt < 20; ++attempt) {
    const V2 c(uni(rng, lo.x(), hi.x()), uni(rng, lo.y(), hi.y()));
    const float yaw = rng.chance(0.7) ? static_cast<float>(rng.index(4)) * 1.5707963f + uni(rng, -0.08, 0.08)
                                      : uni(rng, -3.14159, 3.14159);
    const Footprint f{c, item.halfSize, yaw};
    if (!fits(room, f, margin)) continue;
    out = f;
    commit(room, item, f);
    return true;
  }
  return false;
}

/// Chairs around a table (or in front of a desk), facing it, partly pushed under it.
void addChairs(Room& room, const Footprint& table, bool desk, SimRng& rng) {
  const int tableIndex = static_cast<int>(room.obstacles.size()) - 1;
  const V2 ax(std::cos(table.yaw), std::sin(table.yaw));
  const V2 ay(-ax.y(), ax.x());
  std::array<V2, 4> sides = {ay, -ay, ax, -ax};
  std::array<float, 4> reach = {table.halfSize.y(), table.halfSize.y(), table.halfSize.x(), table.halfSize.x()};
  const double p = desk ? 0.9 : 0.6;
  for (int k = 0; k < (desk ? 1 : 4); ++k) {
    if (!rng.chance(p)) continue;
    FurnitureItem chair = makeFurniture(FurnitureKind::Chair, room.height, rng);
    const V2 n = sides[static_cast<std::size_t>(k)];
    const V2 c = table.center + n * (reach[static_cast<std::size_t>(k)] + uni(rng, 0.05, 0.3)) +
                 V2(-n.y(), n.x()) * uni(rng, -0.15, 0.15);
    // The chair's front (+y) faces the table: +y = -n.
    const float yaw = std::atan2(n.x(), -n.y()) + uni(rng, -0.3, 0.3);
    const Footprint f{c, chair.halfSize, yaw};
    if (fits(room, f, 0.02f, tableIndex)) commit(room, chair, f);
  }
}

FurnitureKind pickKind(const std::array<float, 13>& weights, SimRng& rng) {
  float total = 0.0f;
  for (const float w : weights) total += w;
  float r = uni(rng, 0.0, total);
  for (std::size_t i = 0; i < weights.size(); ++i) {
    r -= weights[i];
    if (r <= 0.0f) return static_cast<FurnitureKind>(i);
  }
  return FurnitureKind::Boxes;
}

/// Pictures, radiators under windows, baseboards are skipped (a 1 cm step is below the voxel
/// size); ceiling lamps when there is a ceiling.
void addFittings(Room& room, SimRng& rng) {
  const int walls = static_cast<int>(room.outline.size());
  const int pictures = rng.index(5);
  for (int k = 0; k < pictures; ++k) {
    const int i = rng.index(walls);
    const Wall w = wall(room, i);
    const float pw = uni(rng, 0.3, 1.2);
    if (w.length < pw + 0.4f) continue;
    const float s = uni(rng, 0.2 + 0.5 * pw, w.length - 0.2 - 0.5 * pw);
    const float z = uni(rng, 1.2, 1.7);
    const float ph = uni(rng, 0.3, 0.9);
    if (blockedByOpening(room, i, s - 0.5f * pw, s + 0.5f * pw, 3.0f)) continue;
    const V2 c = w.start + w.dir * s + w.in * 0.015f;
    room.primitives.push_back(makeBox(V3(c.x(), c.y(), z), V3(pw, 0.03f, ph), w.yaw));
  }
  for (const WallOpening& o : room.openings) {
    if (o.door || o.bottom < 0.45f || !rng.chance(0.6)) continue;
    const Wall w = wall(room, o.wall);
    const float s = 0.5f * (o.begin + o.end);
    const float rw = 0.8f * (o.end - o.begin);
    const V2 c = w.start + w.dir * s + w.in * 0.07f;
    room.primitives.push_back(makeBox(V3(c.x(), c.y(), 0.12f + 0.5f * (o.bottom - 0.25f)), V3(rw, 0.08f, o.bottom - 0.25f), w.yaw));
    room.obstacles.push_back(Footprint{c, V2(0.5f * rw, 0.06f), w.yaw});
  }
  if (!room.hasCeiling || room.obstacles.empty()) return;
  const int lamps = 1 + rng.index(3);
  for (int k = 0; k < lamps; ++k) {
    const Footprint& anchor = room.obstacles[static_cast<std::size_t>(rng.index(static_cast<int>(room.obstacles.size())))];
    const float r = uni(rng, 0.12, 0.3);
    const float h = uni(rng, 0.05, 0.12);
    room.primitives.push_back(makeCylinder(V3(anchor.center.x(), anchor.center.y(), room.height - h), r, h));
  }
}

}  // namespace

void furnishRoom(Room& room, const RoomConfig& config, SimRng& rng) {
  float area = 0.0f;
  for (std::size_t i = 0; i < room.outline.size(); ++i) {
    const V2& a = room.outline[i];
    const V2& b = room.outline[(i + 1) % room.outline.size()];
    area += 0.5f * (a.x() * b.y() - b.x() * a.y());
  }
  // Per-room weights (Table, Desk, Chair, Shelf, Cabinet, Sideboard, Bed, Sofa, Column, Lamp,
  // Plant, Boxes, Bin): a random mix, so rooms differ in character.
  std::array<float, 13> weights = {2.0f, 1.5f, 0.7f, 2.5f, 1.5f, 1.0f, 0.6f, 0.8f, 0.25f, 0.6f, 0.9f, 1.0f, 0.6f};
  for (float& w : weights) w *= uni(rng, 0.2, 1.8);
  const int target = std::min(config.maxItems, std::max(3, static_cast<int>(area * config.itemsPerSquareMetre * uni(rng, 0.6, 1.3))));
  int beds = 0;
  int sofas = 0;
  for (int k = 0, misses = 0; k < target && misses < 3 * target; ++k) {
    const FurnitureKind kind = pickKind(weights, rng);
    if ((kind == FurnitureKind::Bed && beds >= 1) || (kind == FurnitureKind::Sofa && sofas >= 2)) {
      --k;
      ++misses;
      continue;
    }
    const FurnitureItem item = makeFurniture(kind, room.height, rng);
    Footprint f;
    const bool wallItem = standsAgainstWall(kind);
    const float margin = kind == FurnitureKind::Table ? 0.7f : 0.15f;
    const bool ok = wallItem ? placeAgainstWall(room, item, rng, f) : placeFreeStanding(room, item, rng, margin, f);
    if (!ok) {
      ++misses;
      continue;
    }
    beds += kind == FurnitureKind::Bed;
    sofas += kind == FurnitureKind::Sofa;
    if (kind == FurnitureKind::Table || kind == FurnitureKind::Desk) addChairs(room, f, kind == FurnitureKind::Desk, rng);
  }
  addFittings(room, rng);
  for (int i = 0; i < static_cast<int>(room.outline.size()); ++i) {
    const Wall w = wall(room, i);
    const V2 p = w.start + w.dir * (0.5f * w.length);
    room.lookTargets.emplace_back(p.x(), p.y(), uni(rng, 0.6, 1.6));
  }
}

}  // namespace pare::sim
