#include <pare/sim/room.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace pare::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;

float uni(SimRng& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }
float cross2(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

std::array<V2, 4> corners(const Footprint& f) {
  const V2 ax(std::cos(f.yaw), std::sin(f.yaw));
  const V2 ay(-ax.y(), ax.x());
  const V2 dx = ax * f.halfSize.x();
  const V2 dy = ay * f.halfSize.y();
  return {f.center - dx - dy, f.center + dx - dy, f.center + dx + dy, f.center - dx + dy};
}

/// Geometry of outline edge i: start, unit direction, outward normal, length.
struct WallFrame {
  V2 start, dir, out;
  float length = 0.0f;
  bool convexStart = true, convexEnd = true;
};

WallFrame wallFrame(const std::vector<V2>& outline, int i) {
  const int n = static_cast<int>(outline.size());
  const V2& prev = outline[static_cast<std::size_t>((i + n - 1) % n)];
  const V2& a = outline[static_cast<std::size_t>(i)];
  const V2& b = outline[static_cast<std::size_t>((i + 1) % n)];
  const V2& next = outline[static_cast<std::size_t>((i + 2) % n)];
  WallFrame w;
  w.start = a;
  w.length = (b - a).norm();
  w.dir = (b - a) / w.length;
  w.out = V2(w.dir.y(), -w.dir.x());  // right-hand side of a counter-clockwise outline
  w.convexStart = cross2(a - prev, b - a) > 0.0f;
  w.convexEnd = cross2(b - a, next - b) > 0.0f;
  return w;
}

/// A wall box covering [s0, s1] along the wall and [z0, z1] in height, outside the room.
Primitive wallPiece(const WallFrame& w, float s0, float s1, float z0, float z1, float thickness) {
  const V2 c = w.start + w.dir * (0.5f * (s0 + s1)) + w.out * (0.5f * thickness);
  return makeBox(V3(c.x(), c.y(), 0.5f * (z0 + z1)), V3(s1 - s0, thickness, z1 - z0),
                 std::atan2(w.dir.y(), w.dir.x()));
}

std::vector<V2> makeOutline(const RoomConfig& cfg, SimRng& rng) {
  if (rng.chance(cfg.lShapeProbability)) {
    const float lo = std::max(cfg.minSide, 3.5f);
    const float w = uni(rng, lo, std::max(lo, cfg.maxSide));
    const float d = uni(rng, lo, std::max(lo, cfg.maxSide));
    const float a = w * uni(rng, 0.3, 0.55);
    const float b = d * uni(rng, 0.3, 0.55);
    return {V2(0, 0), V2(w, 0), V2(w, d - b), V2(w - a, d - b), V2(w - a, d), V2(0, d)};
  }
  const float w = uni(rng, cfg.minSide, cfg.maxSide);
  const float dMin = std::max(cfg.minSide, w / 2.5f);
  const float dMax = std::min(cfg.maxSide, w * 2.5f);
  const float d = uni(rng, dMin, std::max(dMin, dMax));
  return {V2(0, 0), V2(w, 0), V2(w, d), V2(0, d)};
}

/// Tries to add an opening of @p width on wall @p wall without touching the others.
bool addOpening(Room& room, WallOpening o, float width, SimRng& rng) {
  const WallFrame w = wallFrame(room.outline, o.wall);
  if (w.length < width + 0.6f) return false;
  o.begin = uni(rng, 0.3, w.length - 0.3 - width);
  o.end = o.begin + width;
  for (const WallOpening& other : room.openings) {
    if (other.wall == o.wall && o.begin < other.end + 0.3f && other.begin < o.end + 0.3f)
      return false;
  }
  room.openings.push_back(o);
  return true;
}

void chooseOpenings(Room& room, const RoomConfig& cfg, SimRng& rng) {
  const int walls = static_cast<int>(room.outline.size());
  const int doors = rng.chance(0.9) ? (rng.chance(0.2) ? 2 : 1) : 0;
  for (int i = 0, tries = 0; i < doors && tries < 20; ++tries) {
    WallOpening door{
        rng.index(walls), 0, 0, 0, std::min(uni(rng, 2.0, 2.15), room.height - 0.1f), true};
    if (addOpening(room, door, uni(rng, 0.8, 1.0), rng)) ++i;
  }
  for (int wall = 0; wall < walls; ++wall) {
    const int windows =
        static_cast<int>(cfg.windowsPerWall * 2.0 * rng.uniform() + 0.5 * rng.uniform());
    for (int i = 0; i < windows; ++i) {
      const float sill = uni(rng, 0.7, 1.0);
      const float top = std::min(sill + uni(rng, 1.0, 1.5), room.height - 0.2f);
      addOpening(room, WallOpening{wall, 0, 0, sill, top, false}, uni(rng, 0.8, 1.8), rng);
    }
  }
}

/// Walls split around their openings; convex corners are closed by extending the walls.
void addWalls(Room& room, float thickness) {
  const int walls = static_cast<int>(room.outline.size());
  for (int i = 0; i < walls; ++i) {
    const WallFrame w = wallFrame(room.outline, i);
    std::vector<WallOpening> holes;
    for (const WallOpening& o : room.openings) {
      if (o.wall == i) holes.push_back(o);
    }
    std::sort(holes.begin(), holes.end(),
              [](const WallOpening& a, const WallOpening& b) { return a.begin < b.begin; });
    float cursor = w.convexStart ? -thickness : 0.0f;
    for (const WallOpening& o : holes) {
      room.primitives.push_back(wallPiece(w, cursor, o.begin, 0.0f, room.height, thickness));
      if (o.bottom > 0.0f)
        room.primitives.push_back(wallPiece(w, o.begin, o.end, 0.0f, o.bottom, thickness));
      room.primitives.push_back(wallPiece(w, o.begin, o.end, o.top, room.height, thickness));
      cursor = o.end;
    }
    const float end = w.length + (w.convexEnd ? thickness : 0.0f);
    room.primitives.push_back(wallPiece(w, cursor, end, 0.0f, room.height, thickness));
  }
}

/// Behind a door: a corridor floor, far wall and ceiling. In the doorway: an open door leaf and a
/// keep-clear area.
void addDoorSurroundings(Room& room, const WallOpening& o, float thickness, SimRng& rng) {
  const WallFrame w = wallFrame(room.outline, o.wall);
  const float mid = 0.5f * (o.begin + o.end);
  const float width = o.end - o.begin;
  const float depth = uni(rng, 1.2, 2.2);
  const float yaw = std::atan2(w.dir.y(), w.dir.x());
  const V2 base = w.start + w.dir * mid;
  const V2 floorC = base + w.out * (thickness + 0.5f * depth);
  room.primitives.push_back(
      makeBox(V3(floorC.x(), floorC.y(), -0.05f), V3(width + 3.0f, depth + 0.2f, 0.1f), yaw));
  if (room.hasCeiling) {
    room.primitives.push_back(makeBox(V3(floorC.x(), floorC.y(), room.height + 0.05f),
                                      V3(width + 3.0f, depth + 0.2f, 0.1f), yaw));
  }
  const V2 farC = base + w.out * (2.0f * thickness + depth);
  room.primitives.push_back(makeBox(V3(farC.x(), farC.y(), 0.5f * room.height),
                                    V3(width + 3.0f, 0.1f, room.height), yaw));
  // Door leaf hinged at the opening's start, swung into the room.
  const float angle = uni(rng, 1.0, 1.75);
  const V2 leafDir = w.dir * std::cos(angle) - w.out * std::sin(angle);
  const V2 leafC = w.start + w.dir * o.begin + leafDir * (0.5f * width - 0.02f);
  if (rng.chance(0.7)) {
    room.primitives.push_back(makeBox(V3(leafC.x(), leafC.y(), 0.5f * o.top),
                                      V3(width - 0.04f, 0.04f, o.top - 0.01f),
                                      std::atan2(leafDir.y(), leafDir.x())));
  }
  Footprint keepClear{base - w.out * 0.6f, V2(0.5f * width + 0.3f, 0.6f), yaw};
  room.obstacles.push_back(keepClear);
}

}  // namespace

bool footprintsOverlap(const Footprint& a, const Footprint& b, float margin) {
  Footprint ga = a;
  Footprint gb = b;
  ga.halfSize.array() += 0.5f * margin;
  gb.halfSize.array() += 0.5f * margin;
  const auto ca = corners(ga);
  const auto cb = corners(gb);
  for (const Footprint* f : {&ga, &gb}) {
    const V2 ax(std::cos(f->yaw), std::sin(f->yaw));
    for (const V2& axis : {ax, V2(-ax.y(), ax.x())}) {
      float minA = 1e30f, maxA = -1e30f, minB = 1e30f, maxB = -1e30f;
      for (int k = 0; k < 4; ++k) {
        minA = std::min(minA, ca[k].dot(axis));
        maxA = std::max(maxA, ca[k].dot(axis));
        minB = std::min(minB, cb[k].dot(axis));
        maxB = std::max(maxB, cb[k].dot(axis));
      }
      if (maxA < minB || maxB < minA) return false;
    }
  }
  return true;
}

bool Room::contains(const Eigen::Vector2f& p) const {
  bool in = false;
  const std::size_t n = outline.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const V2& a = outline[i];
    const V2& b = outline[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

float Room::wallDistance(const Eigen::Vector2f& p) const {
  float best = 1e30f;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const V2& a = outline[i];
    const V2& b = outline[(i + 1) % outline.size()];
    const V2 ab = b - a;
    const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

bool Room::containsFootprint(const Footprint& f) const {
  for (const V2& c : corners(f)) {
    if (!contains(c)) return false;
  }
  // A reflex corner of the outline inside the rectangle means it crosses a wall.
  const V2 ax(std::cos(f.yaw), std::sin(f.yaw));
  const V2 ay(-ax.y(), ax.x());
  for (const V2& v : outline) {
    const V2 d = v - f.center;
    if (std::abs(d.dot(ax)) < f.halfSize.x() && std::abs(d.dot(ay)) < f.halfSize.y()) return false;
  }
  return true;
}

Room generateRoom(const RoomConfig& config, SimRng& rng) {
  Room room;
  room.outline = makeOutline(config, rng);
  room.height = uni(rng, config.minHeight, config.maxHeight);
  room.hasCeiling = rng.chance(config.ceilingProbability);
  chooseOpenings(room, config, rng);
  addWalls(room, config.wallThickness);
  V2 lo = V2::Constant(1e30f), hi = V2::Constant(-1e30f);
  for (const V2& v : room.outline) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const V2 c = 0.5f * (lo + hi);
  const V2 size = hi - lo + V2::Constant(2.0f * config.wallThickness + 0.2f);
  room.primitives.push_back(makeBox(V3(c.x(), c.y(), -0.05f), V3(size.x(), size.y(), 0.1f)));
  if (room.hasCeiling) {
    room.primitives.push_back(
        makeBox(V3(c.x(), c.y(), room.height + 0.05f), V3(size.x(), size.y(), 0.1f)));
  }
  for (const WallOpening& o : std::vector<WallOpening>(room.openings)) {
    if (o.door) addDoorSurroundings(room, o, config.wallThickness, rng);
  }
  furnishRoom(room, config, rng);
  return room;
}

}  // namespace pare::sim
