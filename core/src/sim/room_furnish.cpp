// Furniture placement and wall fittings for generated rooms.
#include <pare/sim/room.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace pare::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;

float uni(SimRng& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }

struct Wall {
  V2 start, dir, in;  // in = unit normal pointing into the room
  float length = 0.0f;
  float yaw = 0.0f;  // yaw that turns an item's +y (front) to `in`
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
    if (static_cast<int>(i) != ignore && footprintsOverlap(f, room.obstacles[i], margin))
      return false;
  }
  return true;
}

/// The world pose of an item standing on footprint @p f (its local frame: floor centre, z up).
Eigen::Isometry3f standingPose(const Footprint& f) {
  return Eigen::Isometry3f(Eigen::Translation3f(f.center.x(), f.center.y(), 0.0f) *
                           Eigen::AngleAxisf(f.yaw, V3::UnitZ()));
}

/// Adds @p parts (in the frame of an item standing on @p f) to the room.
void addStanding(Room& room, const std::vector<Primitive>& parts, const Footprint& f) {
  const Eigen::Isometry3f T = standingPose(f);
  for (const Primitive& p : parts) room.primitives.push_back(placed(p, T));
}

/// The bounding rectangle of the floor outline.
Eigen::AlignedBox2f floorBox(const Room& room) {
  Eigen::AlignedBox2f box;
  for (const V2& v : room.outline) box.extend(v);
  return box;
}

void commit(Room& room, const FurnitureItem& item, const Footprint& f) {
  addStanding(room, item.parts, f);
  room.obstacles.push_back(f);
  room.lookTargets.emplace_back(f.center.x(), f.center.y(),
                                std::clamp(0.6f * item.height, 0.3f, 1.4f));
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

/// The footprint of an item of @p halfSize with its back against wall @p w, centred @p s along it.
Footprint wallFootprint(const Wall& w, float s, const V2& halfSize) {
  return Footprint{w.start + w.dir * s + w.in * (halfSize.y() + 0.01f), halfSize, w.yaw};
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
    const Footprint f = wallFootprint(w, s, item.halfSize);
    if (!fits(room, f, 0.05f)) continue;
    out = f;
    commit(room, item, f);
    return true;
  }
  return false;
}

bool placeFreeStanding(Room& room, const FurnitureItem& item, SimRng& rng, float margin,
                       Footprint& out) {
  const Eigen::AlignedBox2f box = floorBox(room);
  const V2 lo = box.min(), hi = box.max();
  for (int attempt = 0; attempt < 20; ++attempt) {
    const V2 c(uni(rng, lo.x(), hi.x()), uni(rng, lo.y(), hi.y()));
    const float yaw = rng.chance(0.7)
                          ? static_cast<float>(rng.index(4)) * 1.5707963f + uni(rng, -0.08, 0.08)
                          : uni(rng, -3.14159, 3.14159);
    const Footprint f{c, item.halfSize, yaw};
    if (!fits(room, f, margin)) continue;
    out = f;
    commit(room, item, f);
    return true;
  }
  return false;
}

/// Chairs around a table (or in front of a desk), facing it, partly pushed under it; with
/// @p swivel a swivel chair (office desks).
void addChairs(Room& room, const Footprint& table, bool desk, SimRng& rng, bool swivel = false) {
  const int tableIndex = static_cast<int>(room.obstacles.size()) - 1;
  const V2 ax(std::cos(table.yaw), std::sin(table.yaw));
  const V2 ay(-ax.y(), ax.x());
  std::array<V2, 4> sides = {ay, -ay, ax, -ax};
  std::array<float, 4> reach = {table.halfSize.y(), table.halfSize.y(), table.halfSize.x(),
                                table.halfSize.x()};
  const double p = desk ? 0.9 : 0.6;
  for (int k = 0; k < (desk ? 1 : 4); ++k) {
    if (!rng.chance(p)) continue;
    FurnitureItem chair =
        swivel ? swivelChair(rng) : makeFurniture(FurnitureKind::Chair, room.height, rng);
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

/// A stretch of wall for a flat fitting: a random wall, a width in [lo, hi] and a centre at least
/// @p margin from the corners; false when that wall is too short.
struct WallSpot {
  int wall = 0;
  Wall w;
  float width = 0.0f, s = 0.0f;
};
bool drawWallSpot(const Room& room, double lo, double hi, double margin, SimRng& rng,
                  WallSpot& out) {
  out.wall = rng.index(static_cast<int>(room.outline.size()));
  out.w = wall(room, out.wall);
  out.width = uni(rng, lo, hi);
  if (out.w.length < out.width + static_cast<float>(2.0 * margin)) return false;
  out.s = uni(rng, margin + 0.5 * out.width, out.w.length - margin - 0.5 * out.width);
  return true;
}

/// Pictures, radiators under windows, baseboards are skipped (a 1 cm step is below the voxel
/// size); ceiling lamps when there is a ceiling.
void addFittings(Room& room, SimRng& rng) {
  const int pictures = rng.index(5);
  for (int k = 0; k < pictures; ++k) {
    WallSpot p;
    if (!drawWallSpot(room, 0.3, 1.2, 0.2, rng, p)) continue;
    const float z = uni(rng, 1.2, 1.7);
    const float ph = uni(rng, 0.3, 0.9);
    if (blockedByOpening(room, p.wall, p.s - 0.5f * p.width, p.s + 0.5f * p.width, 3.0f)) continue;
    const V2 c = p.w.start + p.w.dir * p.s + p.w.in * 0.015f;
    room.primitives.push_back(makeBox(V3(c.x(), c.y(), z), V3(p.width, 0.03f, ph), p.w.yaw));
  }
  for (const WallOpening& o : room.openings) {
    if (o.door || o.bottom < 0.45f || !rng.chance(0.6)) continue;
    const Wall w = wall(room, o.wall);
    const float s = 0.5f * (o.begin + o.end);
    const float rw = 0.8f * (o.end - o.begin);
    const V2 c = w.start + w.dir * s + w.in * 0.07f;
    room.primitives.push_back(makeBox(V3(c.x(), c.y(), 0.12f + 0.5f * (o.bottom - 0.25f)),
                                      V3(rw, 0.08f, o.bottom - 0.25f), w.yaw));
    room.obstacles.push_back(Footprint{c, V2(0.5f * rw, 0.06f), w.yaw});
  }
  if (!room.hasCeiling || room.obstacles.empty()) return;
  const int lamps = 1 + rng.index(3);
  for (int k = 0; k < lamps; ++k) {
    const Footprint& anchor = room.obstacles[static_cast<std::size_t>(
        rng.index(static_cast<int>(room.obstacles.size())))];
    const float r = uni(rng, 0.12, 0.3);
    const float h = uni(rng, 0.05, 0.12);
    room.primitives.push_back(
        makeCylinder(V3(anchor.center.x(), anchor.center.y(), room.height - h), r, h));
  }
}

/// A flat furniture top that small objects can stand on.
struct Top {
  Footprint f;
  float z = 0.0f;  // [m] above the floor
};

bool hasUsableTop(FurnitureKind kind, float height) {
  switch (kind) {
    case FurnitureKind::Table:
    case FurnitureKind::Desk:
    case FurnitureKind::Cabinet:
    case FurnitureKind::Sideboard:
      return true;
    case FurnitureKind::Shelf:
      return height < 1.6f;
    default:
      return false;
  }
}

/// An irregular soft mass (plant foliage, cushions, a bag, a pile of clothes): overlapping
/// spheres around @p c within @p spread, resting near z = @p z.
void addPile(std::vector<Primitive>& out, const V2& c, float z, float spread, SimRng& rng) {
  const int n = 3 + rng.index(6);
  for (int i = 0; i < n; ++i) {
    const float r = uni(rng, 0.25, 0.6) * spread;
    const V2 d(uni(rng, -spread, spread), uni(rng, -spread, spread));
    out.push_back(
        makeSphere(V3(c.x() + 0.6f * d.x(), c.y() + 0.6f * d.y(), z + r * uni(rng, 0.6, 1.6)), r));
  }
}

/// RoomConfig::extraClutter: objects on furniture tops, on the floor and on wall shelves.
void addExtraClutter(Room& room, const std::vector<Top>& tops, float density, SimRng& rng) {
  for (const Top& t : tops) {
    const V2 h = t.f.halfSize;
    const int n =
        static_cast<int>(std::lround(density * 4.0f * h.x() * h.y() * uni(rng, 0.5, 1.5)));
    std::vector<Primitive> parts;
    addClutter(parts, -0.9f * h, 0.9f * h, t.z, n, rng);
    if (rng.chance(0.3))
      addPile(parts, V2(uni(rng, -0.5, 0.5) * h.x(), uni(rng, -0.5, 0.5) * h.y()), t.z, 0.1f, rng);
    addStanding(room, parts, t.f);
  }
  const Eigen::AlignedBox2f box = floorBox(room);
  const V2 lo = box.min(), hi = box.max();
  // Floor: boxes and stacks, bins and buckets, piles; wherever no furniture stands.
  const float floorArea = (hi - lo).prod();
  const int floorItems =
      static_cast<int>(std::lround(0.12f * density * floorArea * uni(rng, 0.5, 1.5)));
  for (int k = 0; k < floorItems; ++k) {
    const float r = uni(rng, 0.08, 0.3);
    V2 c(uni(rng, lo.x(), hi.x()), uni(rng, lo.y(), hi.y()));
    if (rng.chance(0.6)) {  // most things stand against a wall, where the camera looks
      const Wall w = wall(room, rng.index(static_cast<int>(room.outline.size())));
      c = w.start + w.dir * uni(rng, 0.0, w.length) + w.in * (r + 0.02f);
    }
    const float yaw = uni(rng, -3.14159, 3.14159);
    if (!fits(room, Footprint{c, V2(r, r), yaw}, 0.02f)) continue;
    const double pick = rng.uniform();
    if (pick < 0.45) {
      float z = 0.0f;
      for (int level = 0, levels = 1 + rng.index(3); level < levels; ++level) {
        const float sz = uni(rng, 0.08, 0.3);  // stacks stay below 0.9 m, under the camera
        room.primitives.push_back(makeBox(V3(c.x(), c.y(), z + 0.5f * sz),
                                          V3(uni(rng, 1.0, 1.8) * r, uni(rng, 0.8, 1.5) * r, sz),
                                          yaw + uni(rng, -0.4, 0.4)));
        z += sz;
      }
    } else if (pick < 0.75) {
      room.primitives.push_back(
          makeCylinder(V3(c.x(), c.y(), 0.0f), r * uni(rng, 0.5, 0.9), uni(rng, 0.15, 0.6)));
    } else {
      addPile(room.primitives, c, 0.0f, r, rng);
    }
  }
  // Wall shelves and wall cabinets (kitchens, offices) with objects on them.
  const int walls = static_cast<int>(room.outline.size());
  for (int k = 0, units = rng.index(1 + static_cast<int>(std::ceil(0.5f * density))); k < units;
       ++k) {
    const int i = rng.index(walls);
    const Wall w = wall(room, i);
    const float width = uni(rng, 0.5, std::min(2.4f, 0.8f * w.length));
    if (w.length < width + 0.2f) continue;
    const float s = uni(rng, 0.1 + 0.5 * width, w.length - 0.1 - 0.5 * width);
    if (blockedByOpening(room, i, s - 0.5f * width, s + 0.5f * width, 3.0f)) continue;
    const float depth = uni(rng, 0.2, 0.4);
    const bool cabinet = rng.chance(0.5);
    const float height = cabinet ? uni(rng, 0.5, 0.8) : 0.03f;
    const float bottom = cabinet ? uni(rng, 1.3, 1.7) : uni(rng, 0.8, 1.7);
    const Footprint f{w.start + w.dir * s + w.in * (0.5f * depth + 0.01f),
                      V2(0.5f * width, 0.5f * depth), w.yaw};
    addStanding(room, {makeBox(V3(0, 0, bottom + 0.5f * height), V3(width, depth, height))}, f);
    if (rng.chance(0.3)) {  // something hanging below it: coats, towels, a bag
      const V2 c = f.center + w.dir * uni(rng, -0.4, 0.4) * width - w.in * (0.5f * depth - 0.12f);
      addPile(room.primitives, c, bottom - uni(rng, 0.35, 0.7), 0.12f, rng);
    }
    if (bottom + height < 1.9f) {
      std::vector<Primitive> parts;
      addClutter(parts, -0.9f * f.halfSize, 0.9f * f.halfSize, bottom + height,
                 static_cast<int>(std::lround(density * width * depth * uni(rng, 0.5, 1.5))), rng);
      addStanding(room, parts, f);
    }
  }
}

/// RoomConfig::kitchenProbability: a fitted kitchen along one wall, now and then a second run
/// on another wall (an L or a galley). Wall units only where no window is above the worktop.
void addKitchen(Room& room, SimRng& rng) {
  const int walls = static_cast<int>(room.outline.size());
  const int runs = rng.chance(0.35) ? 2 : 1;
  int placed = 0;
  for (int attempt = 0; attempt < 16 && placed < runs; ++attempt) {
    const int i = rng.index(walls);
    const Wall w = wall(room, i);
    if (w.length < 1.4f) continue;
    const float length = uni(rng, 1.2, std::min(4.5f, w.length - 0.1f));
    const float s = uni(rng, 0.05 + 0.5 * length, w.length - 0.05 - 0.5 * length);
    if (blockedByOpening(room, i, s - 0.5f * length, s + 0.5f * length, 0.95f)) continue;
    const bool wallUnits =
        !blockedByOpening(room, i, s - 0.5f * length, s + 0.5f * length, 3.0f) && rng.chance(0.8);
    const FurnitureItem item = kitchenRun(length, room.height, wallUnits, rng);
    const Footprint f = wallFootprint(w, s, item.halfSize);
    if (!fits(room, f, 0.05f)) continue;
    commit(room, item, f);
    ++placed;
    ++room.numKitchenRuns;
  }
}

/// A whiteboard on a free stretch of wall: board, frame and pen tray.
void addWhiteboard(Room& room, SimRng& rng) {
  for (int attempt = 0; attempt < 6; ++attempt) {
    WallSpot p;
    if (!drawWallSpot(room, 1.0, 2.4, 0.15, rng, p)) continue;
    const float bw = p.width;
    const float bottom = uni(rng, 0.85, 1.0);
    const float bh = uni(rng, 0.9, 1.2);
    if (blockedByOpening(room, p.wall, p.s - 0.5f * bw, p.s + 0.5f * bw, 3.0f)) continue;
    const Footprint f = wallFootprint(p.w, p.s, V2(0.5f * bw, 0.04f));
    std::vector<Primitive> parts;
    parts.push_back(makeBox(V3(0, -0.03f, bottom + 0.5f * bh), V3(bw, 0.015f, bh)));
    for (const float z : {bottom, bottom + bh})
      parts.push_back(makeBox(V3(0, -0.025f, z), V3(bw + 0.03f, 0.03f, 0.03f)));
    for (const float x : {-0.5f * bw, 0.5f * bw})
      parts.push_back(makeBox(V3(x, -0.025f, bottom + 0.5f * bh), V3(0.03f, 0.03f, bh)));
    parts.push_back(makeBox(V3(0, 0.0f, bottom - 0.02f), V3(0.6f * bw, 0.07f, 0.02f)));  // pen tray
    addStanding(room, parts, f);
    room.lookTargets.emplace_back(f.center.x(), f.center.y(), bottom + 0.5f * bh);
    return;
  }
}

/// RoomConfig::officeProbability: workstations with swivel chairs, along the walls or back to back
/// in the room with a screen between them; filing cabinets, binder shelves, a whiteboard.
void addOffice(Room& room, SimRng& rng) {
  const int desks = 2 + rng.index(5);
  for (int k = 0, misses = 0; k < desks && misses < 12;) {
    FurnitureItem desk = workstation(rng);
    Footprint f;
    bool ok = false;
    if (rng.chance(0.55)) {
      ok = placeAgainstWall(room, desk, rng, f);
    } else {                   // free-standing, with a screen along its back edge
      const float zb = 0.45f;  // [m] screen bottom
      const float zt = desk.height - 0.45f + uni(rng, 0.3, 0.5);  // desk top + 30-50 cm
      desk.parts.push_back(makeBox(V3(0, 0.02f - desk.halfSize.y(), 0.5f * (zb + zt)),
                                   V3(2.0f * desk.halfSize.x(), 0.04f, zt - zb)));
      ok = placeFreeStanding(room, desk, rng, 0.6f, f);
    }
    if (!ok) {
      ++misses;
      continue;
    }
    ++k;
    ++room.numWorkstations;
    addChairs(room, f, true, rng, true);
  }
  for (int k = 0, n = 1 + rng.index(4); k < n; ++k) {
    Footprint f;
    const FurnitureItem item =
        rng.chance(0.55) ? filingCabinet(rng) : binderShelf(room.height, rng);
    (void)placeAgainstWall(room, item, rng, f);
  }
  if (rng.chance(0.6)) addWhiteboard(room, rng);
}

/// Curtains at a window: vertical folds (overlapping upright cylinders) hanging from a rod,
/// drawn to both sides or across part of the window, to the floor or to the sill.
void addCurtains(Room& room, const WallOpening& o, SimRng& rng) {
  const Wall w = wall(room, o.wall);
  const float width = o.end - o.begin;
  const float r = uni(rng, 0.03, 0.055);
  const float off = uni(rng, 0.08, 0.14);
  const float top = std::min(room.height - 0.03f, o.top + uni(rng, 0.08, 0.25));
  const float bottom = rng.chance(0.6) ? 0.02f : std::max(0.02f, o.bottom - 0.05f);
  std::vector<std::pair<float, float>> panels;  // [s0, s1] along the wall
  const float beyond = uni(rng, 0.05, 0.25);
  if (rng.chance(0.6)) {
    const float pw = uni(rng, 0.15, 0.4) * width + 0.1f;
    panels = {{o.begin - beyond, o.begin - beyond + pw}, {o.end + beyond - pw, o.end + beyond}};
  } else {
    const float s0 = o.begin - beyond;
    panels = {{s0, s0 + uni(rng, 0.4, 1.0) * (width + 2.0f * beyond)}};
  }
  const float step = uni(rng, 1.3, 1.8) * r;
  for (const auto& [a0, a1] : panels) {
    const float s0 = std::max(a0, 0.05f + r), s1 = std::min(a1, w.length - 0.05f - r);
    if (s1 - s0 < 2.0f * r) continue;
    for (float s = s0; s <= s1; s += step) {
      const V2 c = w.start + w.dir * s + w.in * (off + uni(rng, -0.3, 0.3) * r);
      room.primitives.push_back(makeCylinder(V3(c.x(), c.y(), bottom), r, top - bottom));
    }
    const V2 m = w.start + w.dir * (0.5f * (s0 + s1)) + w.in * off;
    room.primitives.push_back(
        makeBox(V3(m.x(), m.y(), top + 0.02f), V3(s1 - s0 + 0.1f, 0.025f, 0.025f), w.yaw));  // rod
    room.obstacles.push_back(
        Footprint{w.start + w.dir * (0.5f * (s0 + s1)) + w.in * (0.5f * (off + 2.0f * r)),
                  V2(0.5f * (s1 - s0) + r, 0.5f * (off + 2.0f * r)), w.yaw});
  }
}

/// RoomConfig::softProbability: a bedroom or living room with soft furnishings: curtains at the
/// windows, a bed with bedding and bedside tables, an upholstered sofa and armchairs, bags and
/// heaps of clothes on the floor.
void addSoftFurnishings(Room& room, SimRng& rng) {
  for (const WallOpening& o : room.openings) {
    if (!o.door && rng.chance(0.85)) addCurtains(room, o, rng);
  }
  Footprint f;
  if (rng.chance(0.6)) {
    const FurnitureItem bed = softBed(rng);
    if (placeAgainstWall(room, bed, rng, f)) {
      ++room.numSoftItems;
      // Bedside tables beside the headboard (the bed's -y end is at the wall).
      const V2 ax(std::cos(f.yaw), std::sin(f.yaw));
      const V2 ay(-ax.y(), ax.x());
      for (const float side : {-1.0f, 1.0f}) {
        if (!rng.chance(0.7)) continue;
        const FurnitureItem stand = nightstand(rng);
        const V2 c = f.center + ax * side * (f.halfSize.x() + stand.halfSize.x() + 0.05f) -
                     ay * (f.halfSize.y() - stand.halfSize.y() - 0.01f);
        const Footprint g{c, stand.halfSize, f.yaw};
        if (fits(room, g, 0.02f)) {
          commit(room, stand, g);
          ++room.numSoftItems;
        }
      }
    }
  }
  if (rng.chance(0.7) && placeAgainstWall(room, softSofa(rng, false), rng, f)) ++room.numSoftItems;
  for (int k = 0, n = rng.index(3); k < n; ++k) {
    if (placeFreeStanding(room, softSofa(rng, true), rng, 0.3f, f)) ++room.numSoftItems;
  }
  // Bags, backpacks and heaps of clothes on the floor, mostly by the walls.
  const Eigen::AlignedBox2f box = floorBox(room);
  for (int k = 0, n = rng.index(5); k < n; ++k) {
    const Wall w = wall(room, rng.index(static_cast<int>(room.outline.size())));
    const float rx = uni(rng, 0.12, 0.3), ry = uni(rng, 0.08, 0.2), rz = uni(rng, 0.08, 0.25);
    V2 c = w.start + w.dir * uni(rng, 0.0, w.length) + w.in * (ry + 0.03f);
    if (rng.chance(0.3)) {  // or anywhere
      const float x = uni(rng, box.min().x(), box.max().x());
      c = V2(x, uni(rng, box.min().y(), box.max().y()));
    }
    const Footprint g{c, V2(rx, ry), w.yaw};
    if (!fits(room, g, 0.02f)) continue;
    if (rng.chance(0.5)) {
      room.primitives.push_back(
          makeEllipsoid(V3(c.x(), c.y(), rz), V3(rx, ry, rz), w.yaw + uni(rng, -0.5, 0.5)));
    } else {  // a heap: flattened lumps
      for (int j = 0, m = 3 + rng.index(4); j < m; ++j) {
        const float dx = uni(rng, -0.6, 0.6) * rx, dy = uni(rng, -0.6, 0.6) * ry,
                    hz = uni(rng, 0.03, 0.08);
        room.primitives.push_back(makeEllipsoid(V3(c.x() + dx, c.y() + dy, hz),
                                                V3(0.6f * rx, 0.6f * ry, hz), uni(rng, -3.1, 3.1)));
      }
    }
    room.obstacles.push_back(g);
  }
}

/// A random stream of its own for an optional part of the room, seeded from a copy of @p rng: @p
/// rng (and the furniture and camera path drawn from it) is the same with or without that part.
SimRng sideStream(const SimRng& rng, std::uint64_t salt) {
  SimRng peek = rng;
  return SimRng(mixSeed(peek.next(), salt));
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
  std::array<float, 13> weights = {2.0f, 1.5f,  0.7f, 2.5f, 1.5f, 1.0f, 0.6f,
                                   0.8f, 0.25f, 0.6f, 0.9f, 1.0f, 0.6f};
  for (float& w : weights) w *= uni(rng, 0.2, 1.8);
  const int target = std::min(
      config.maxItems,
      std::max(3, static_cast<int>(area * config.itemsPerSquareMetre * uni(rng, 0.6, 1.3))));
  // Kitchen, office and soft furnishings each draw from their own stream, so rooms without them
  // are as before.
  if (config.kitchenProbability > 0.0) {
    SimRng kitchen = sideStream(rng, 0x6b69746368656eull);
    if (kitchen.chance(config.kitchenProbability)) addKitchen(room, kitchen);
  }
  if (config.officeProbability > 0.0) {
    SimRng office = sideStream(rng, 0x6f6666696365ull);
    if (office.chance(config.officeProbability)) addOffice(room, office);
  }
  if (config.softProbability > 0.0) {
    SimRng soft = sideStream(rng, 0x736f6674ull);
    if (soft.chance(config.softProbability)) addSoftFurnishings(room, soft);
  }
  int beds = 0;
  int sofas = 0;
  std::vector<Top> tops;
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
    const bool ok = wallItem ? placeAgainstWall(room, item, rng, f)
                             : placeFreeStanding(room, item, rng, margin, f);
    if (!ok) {
      ++misses;
      continue;
    }
    if (hasUsableTop(kind, item.height)) tops.push_back(Top{f, item.height});
    beds += kind == FurnitureKind::Bed;
    sofas += kind == FurnitureKind::Sofa;
    if (kind == FurnitureKind::Table || kind == FurnitureKind::Desk)
      addChairs(room, f, kind == FurnitureKind::Desk, rng);
  }
  addFittings(room, rng);
  for (int i = 0; i < static_cast<int>(room.outline.size()); ++i) {
    const Wall w = wall(room, i);
    const V2 p = w.start + w.dir * (0.5f * w.length);
    room.lookTargets.emplace_back(p.x(), p.y(), uni(rng, 0.6, 1.6));
  }
  if (config.extraClutter > 0.0f) {
    SimRng extra = sideStream(rng, 0x636c7574746572ull);  // the room and camera path as without it
    addExtraClutter(room, tops, config.extraClutter, extra);
  }
}

}  // namespace pare::sim
