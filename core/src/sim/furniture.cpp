#include <pare/sim/furniture.hpp>

#include <algorithm>
#include <cmath>

namespace pare::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;
using Parts = std::vector<Primitive>;

float uni(SimRng& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }

/// Box with footprint centre (x, y), bottom at z0 and size (sx, sy, sz).
void slab(Parts& parts, float x, float y, float z0, float sx, float sy, float sz, float yaw = 0.0f) {
  parts.push_back(makeBox(V3(x, y, z0 + 0.5f * sz), V3(sx, sy, sz), yaw));
}

/// Four legs under a w x d top, inset by @p inset; round or square.
void legs(Parts& parts, float w, float d, float h, float thick, float inset, bool round) {
  for (const float sx : {-1.0f, 1.0f}) {
    for (const float sy : {-1.0f, 1.0f}) {
      const float x = sx * (0.5f * w - inset);
      const float y = sy * (0.5f * d - inset);
      if (round) parts.push_back(makeCylinder(V3(x, y, 0.0f), 0.5f * thick, h));
      else slab(parts, x, y, 0.0f, thick, thick, h);
    }
  }
}

FurnitureItem table(SimRng& rng) {
  FurnitureItem it;
  const float h = uni(rng, 0.72, 0.78);
  const float top = uni(rng, 0.025, 0.05);
  if (rng.chance(0.25)) {  // round pedestal table
    const float r = uni(rng, 0.4, 0.6);
    it.parts.push_back(makeCylinder(V3(0, 0, h - top), r, top));
    it.parts.push_back(makeCylinder(V3(0, 0, 0.02f), uni(rng, 0.04, 0.07), h - top - 0.02f));
    it.parts.push_back(makeCylinder(V3(0, 0, 0), uni(rng, 0.22, 0.3), 0.02f));
    it.halfSize = V2(r, r);
    addClutter(it.parts, V2(-0.6f * r, -0.6f * r), V2(0.6f * r, 0.6f * r), h, rng.index(4), rng);
  } else {
    const float w = uni(rng, 0.8, 1.8);
    const float d = uni(rng, 0.6, 1.0);
    slab(it.parts, 0, 0, h - top, w, d, top);
    legs(it.parts, w, d, h - top, uni(rng, 0.04, 0.07), uni(rng, 0.04, 0.1), rng.chance(0.4));
    it.halfSize = V2(0.5f * w, 0.5f * d);
    addClutter(it.parts, V2(-0.4f * w, -0.4f * d), V2(0.4f * w, 0.4f * d), h, rng.index(5), rng);
  }
  it.height = h;
  return it;
}

FurnitureItem desk(SimRng& rng) {
  FurnitureItem it;
  const float w = uni(rng, 1.0, 1.6);
  const float d = uni(rng, 0.6, 0.8);
  const float h = uni(rng, 0.72, 0.76);
  slab(it.parts, 0, 0, h - 0.03f, w, d, 0.03f);
  const float drawers = uni(rng, 0.35, 0.45);
  slab(it.parts, 0.5f * w - 0.5f * drawers - 0.02f, 0, 0, drawers, d - 0.06f, h - 0.03f);
  slab(it.parts, -0.5f * w + 0.03f, 0, 0, 0.03f, d - 0.04f, h - 0.03f);  // side panel
  // Monitor on a stand near the back, keyboard in front of it.
  const float mw = uni(rng, 0.45, 0.65);
  const float mx = uni(rng, -0.2, 0.2) * w;
  slab(it.parts, mx, -0.3f * d, h, 0.2f, 0.16f, 0.015f);
  slab(it.parts, mx, -0.32f * d, h, 0.04f, 0.03f, 0.12f);
  slab(it.parts, mx, -0.3f * d, h + 0.1f, mw, 0.03f, mw * 0.6f);
  slab(it.parts, mx, 0.15f * d, h, 0.44f, 0.14f, 0.02f);
  addClutter(it.parts, V2(-0.45f * w, -0.4f * d), V2(-0.1f * w, 0.35f * d), h, rng.index(4), rng);
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = h + 0.1f + mw * 0.6f;
  return it;
}

FurnitureItem chair(SimRng& rng) {
  FurnitureItem it;
  const float s = uni(rng, 0.42, 0.5);
  const float seat = uni(rng, 0.43, 0.48);
  const float back = uni(rng, 0.35, 0.5);
  if (rng.chance(0.35)) {  // office chair: base disc, column, seat, back
    it.parts.push_back(makeCylinder(V3(0, 0, 0.02f), 0.3f, 0.04f));
    it.parts.push_back(makeCylinder(V3(0, 0, 0.06f), 0.025f, seat - 0.14f));
    slab(it.parts, 0, 0, seat - 0.08f, s, s, 0.08f);
    slab(it.parts, 0, -0.5f * s + 0.03f, seat + 0.08f, s * 0.9f, 0.05f, back);
    it.halfSize = V2(0.3f, 0.3f);
  } else {
    slab(it.parts, 0, 0, seat - 0.04f, s, s, 0.04f);
    legs(it.parts, s, s, seat - 0.04f, 0.03f, 0.03f, rng.chance(0.5));
    slab(it.parts, 0, -0.5f * s + 0.015f, seat, s, 0.03f, back);
    it.halfSize = V2(0.5f * s, 0.5f * s);
  }
  it.height = seat + back;
  return it;
}

/// The sides, back panel and top (2 cm boards) of a w x d x h open shelf.
void shelfCarcass(Parts& parts, float w, float d, float h) {
  const float t = 0.02f;
  slab(parts, -0.5f * w + 0.5f * t, 0, 0, t, d, h);
  slab(parts, 0.5f * w - 0.5f * t, 0, 0, t, d, h);
  slab(parts, 0, -0.5f * d + 0.005f, 0, w, 0.01f, h);  // back panel
  slab(parts, 0, 0, h - t, w, d, t);
}

FurnitureItem shelf(float roomHeight, SimRng& rng) {
  FurnitureItem it;
  const float w = uni(rng, 0.6, 1.6);
  const float d = uni(rng, 0.25, 0.4);
  const float h = std::min(uni(rng, 1.2, 2.2), roomHeight - 0.15f);
  const float t = 0.02f;
  shelfCarcass(it.parts, w, d, h);
  const int boards = std::max(2, static_cast<int>(h / uni(rng, 0.3, 0.42)));
  const float step = h / static_cast<float>(boards);
  for (int b = 0; b < boards; ++b) {
    const float z = 0.05f + static_cast<float>(b) * step;
    slab(it.parts, 0, 0, z - t, w - 2 * t, d - 0.01f, t);
    if (!rng.chance(0.8)) continue;
    // A row of books, then maybe a small object.
    float x = -0.5f * w + t + 0.01f;
    const float end = x + uni(rng, 0.3, 0.95) * (w - 2 * t);
    while (x < end) {
      const float bw = uni(rng, 0.02, 0.06);
      const float bh = std::min(uni(rng, 0.15, 0.3), step - t - 0.03f);
      slab(it.parts, x + 0.5f * bw, 0.02f, z, bw, d * uni(rng, 0.6, 0.85), bh);
      x += bw + (rng.chance(0.1) ? uni(rng, 0.02, 0.1) : 0.002f);
    }
  }
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = h;
  return it;
}

FurnitureItem cabinet(SimRng& rng, bool low) {
  FurnitureItem it;
  const float w = low ? uni(rng, 1.0, 2.0) : uni(rng, 0.5, 1.2);
  const float d = uni(rng, 0.4, 0.6);
  const float h = low ? uni(rng, 0.5, 0.9) : uni(rng, 0.8, 2.0);
  slab(it.parts, 0, -0.03f, 0, w - 0.04f, d - 0.06f, 0.08f);  // recessed plinth
  slab(it.parts, 0, -0.01f, 0.08f, w, d - 0.02f, h - 0.1f);
  slab(it.parts, 0, 0.01f, h - 0.02f, w + 0.02f, d + 0.02f, 0.02f);  // top with overhang
  const int doors = w > 0.8f ? 2 + static_cast<int>(w > 1.5f) : 1;
  const float dw = (w - 0.02f) / static_cast<float>(doors);
  for (int i = 0; i < doors; ++i) {
    const float x = -0.5f * w + 0.01f + dw * (static_cast<float>(i) + 0.5f);
    slab(it.parts, x, 0.5f * d - 0.01f, 0.1f, dw - 0.006f, 0.02f, h - 0.14f);
    const float hx = x + (i % 2 == 0 ? 0.35f : -0.35f) * dw;
    slab(it.parts, hx, 0.5f * d + 0.015f, 0.08f + 0.6f * (h - 0.1f), 0.02f, 0.03f, 0.12f);
  }
  if (h < 1.3f) addClutter(it.parts, V2(-0.45f * w, -0.4f * d), V2(0.45f * w, 0.4f * d), h, rng.index(5), rng);
  if (low && rng.chance(0.6)) {  // sideboard with a television
    const float tw = std::min(w * 0.8f, uni(rng, 0.8, 1.4));
    slab(it.parts, 0, -0.1f * d, h, 0.3f, 0.2f, 0.03f);
    slab(it.parts, 0, -0.1f * d, h + 0.03f, tw, 0.05f, tw * 0.58f);
  }
  it.halfSize = V2(0.5f * w + 0.01f, 0.5f * d + 0.03f);
  it.height = h;
  return it;
}

FurnitureItem bed(SimRng& rng) {
  FurnitureItem it;
  const float w = rng.chance(0.4) ? uni(rng, 0.9, 1.2) : uni(rng, 1.4, 1.8);
  const float l = uni(rng, 1.95, 2.1);
  const float frame = uni(rng, 0.25, 0.35);
  slab(it.parts, 0, 0, 0, w, l, frame);
  slab(it.parts, 0, 0.02f, frame, w - 0.04f, l - 0.06f, uni(rng, 0.15, 0.22));
  const float mattressTop = frame + 0.18f;
  slab(it.parts, 0, -0.5f * l + 0.03f, 0, w + 0.04f, 0.06f, uni(rng, 0.8, 1.2));  // headboard
  const int pillows = w > 1.3f ? 2 : 1;
  for (int i = 0; i < pillows; ++i) {
    const float x = pillows == 1 ? 0.0f : (i == 0 ? -0.25f : 0.25f) * w;
    slab(it.parts, x, -0.5f * l + 0.3f, mattressTop, 0.55f, 0.35f, 0.12f, uni(rng, -0.1, 0.1));
  }
  slab(it.parts, 0, 0.5f * l - uni(rng, 0.3, 0.6), mattressTop, w + 0.02f, 0.4f, 0.06f);  // duvet
  it.halfSize = V2(0.5f * w + 0.02f, 0.5f * l);
  it.height = 1.2f;
  return it;
}

FurnitureItem sofa(SimRng& rng) {
  FurnitureItem it;
  const float w = uni(rng, 1.5, 2.4);
  const float d = uni(rng, 0.8, 1.0);
  const float arm = uni(rng, 0.12, 0.25);
  const float base = uni(rng, 0.35, 0.42);
  slab(it.parts, 0, 0, 0.06f, w, d, base - 0.06f);
  for (const float s : {-1.0f, 1.0f}) {
    slab(it.parts, s * (0.5f * w - 0.5f * arm), 0, 0.06f, arm, d, uni(rng, 0.55, 0.68) - 0.06f);
    for (const float t : {-1.0f, 1.0f}) {
      slab(it.parts, s * (0.5f * w - 0.08f), t * (0.5f * d - 0.08f), 0, 0.05f, 0.05f, 0.06f);
    }
  }
  slab(it.parts, 0, -0.5f * d + 0.1f, base, w - 2 * arm, 0.2f, uni(rng, 0.4, 0.5));
  const int cushions = w > 1.9f ? 3 : 2;
  const float cw = (w - 2 * arm) / static_cast<float>(cushions);
  for (int i = 0; i < cushions; ++i) {
    const float x = -0.5f * w + arm + cw * (static_cast<float>(i) + 0.5f);
    slab(it.parts, x, 0.1f, base, cw - 0.01f, d - 0.25f, 0.12f);
  }
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = 0.9f;
  return it;
}

FurnitureItem smallItem(FurnitureKind kind, float roomHeight, SimRng& rng) {
  FurnitureItem it;
  if (kind == FurnitureKind::Column) {
    const float r = uni(rng, 0.15, 0.3);
    if (rng.chance(0.5)) it.parts.push_back(makeCylinder(V3(0, 0, 0), r, roomHeight));
    else slab(it.parts, 0, 0, 0, 2 * r, 2 * r, roomHeight);
    it.halfSize = V2(r, r);
    it.height = roomHeight;
  } else if (kind == FurnitureKind::Lamp) {
    const float h = uni(rng, 1.4, 1.75);
    const float shade = uni(rng, 0.15, 0.25);
    it.parts.push_back(makeCylinder(V3(0, 0, 0), uni(rng, 0.12, 0.16), 0.03f));
    it.parts.push_back(makeCylinder(V3(0, 0, 0.03f), 0.015f, h - 0.3f));
    it.parts.push_back(makeCylinder(V3(0, 0, h - 0.3f), shade, uni(rng, 0.2, 0.3)));
    it.halfSize = V2(shade, shade);
    it.height = h;
  } else if (kind == FurnitureKind::Plant) {
    const float r = uni(rng, 0.12, 0.25);
    const float pot = uni(rng, 0.25, 0.45);
    const float leaves = uni(rng, 0.22, 0.4);
    it.parts.push_back(makeCylinder(V3(0, 0, 0), r, pot));
    it.parts.push_back(makeSphere(V3(0, 0, pot + 0.8f * leaves), leaves));
    if (rng.chance(0.5)) it.parts.push_back(makeSphere(V3(0.3f * leaves, 0.1f, pot + 1.6f * leaves), 0.6f * leaves));
    it.halfSize = V2(leaves, leaves);
    it.height = pot + 2.0f * leaves;
  } else if (kind == FurnitureKind::Bin) {
    const float r = uni(rng, 0.12, 0.2);
    it.parts.push_back(makeCylinder(V3(0, 0, 0), r, uni(rng, 0.3, 0.5)));
    it.halfSize = V2(r, r);
    it.height = 0.5f;
  } else {  // a stack of cardboard boxes
    float z = 0.0f;
    float w = uni(rng, 0.35, 0.65);
    const int n = 1 + rng.index(3);
    for (int i = 0; i < n; ++i) {
      const float h = uni(rng, 0.2, 0.45);
      slab(it.parts, uni(rng, -0.03, 0.03), uni(rng, -0.03, 0.03), z, w, w * uni(rng, 0.7, 1.0), h, uni(rng, -0.3, 0.3));
      z += h;
      w *= uni(rng, 0.7, 0.95);
    }
    it.halfSize = V2(0.4f, 0.4f);
    it.height = z;
  }
  return it;
}

/// Some dark or glossy surfaces (screens, lacquer, black fabric, steel) return little IR.
void darkenSome(std::vector<Primitive>& parts, SimRng& rng) {
  for (Primitive& p : parts) {
    if (rng.chance(0.05)) p.dropout = uni(rng, 0.2, 0.6);
  }
}

/// A handle on a front whose face is at y = @p face: a bar (vertical or horizontal, at most
/// @p maxLength long), or a knob.
void handle(Parts& parts, float x, float z, float face, bool vertical, float maxLength, SimRng& rng) {
  const double pick = rng.uniform();
  if (pick < 0.15) {
    parts.push_back(makeSphere(V3(x, face + 0.025f, z), uni(rng, 0.012, 0.02)));
    return;
  }
  const float len = std::min(maxLength, vertical ? uni(rng, 0.12, 0.35) : uni(rng, 0.1, 0.45));
  const float out = uni(rng, 0.025, 0.04);
  if (vertical) {
    slab(parts, x, face + out, z - 0.5f * len, 0.015f, 0.015f, len);
  } else {
    slab(parts, x, face + out, z - 0.0075f, len, 0.015f, 0.015f);
  }
}

/// A stack of @p n drawer fronts on a front face at y = @p face, [x0, x1] wide, from z0 to z1,
/// each with a bar handle at @p handleAt of its height and, with @p labels, a label holder.
void drawerFronts(Parts& parts, float x0, float x1, float z0, float z1, float face, int n, float handleAt,
                  bool labels, SimRng& rng) {
  const float gap = 0.006f;
  const float w = x1 - x0;
  const float cx = 0.5f * (x0 + x1);
  const float h = (z1 - z0) / static_cast<float>(n);
  for (int i = 0; i < n; ++i) {
    const float z = z0 + h * static_cast<float>(i);
    slab(parts, cx, face, z + 0.5f * gap, w - gap, 0.02f, h - gap);
    handle(parts, cx, z + handleAt * h, face + 0.01f, false, 0.7f * w, rng);
    if (labels) slab(parts, cx, face + 0.012f, z + 0.85f * h, 0.08f, 0.006f, 0.03f);
  }
}

/// The fronts of one base-cabinet module [x0, x1] between heights z0 and z1: doors, a drawer
/// stack or an oven, each with its handle. Returns true for the oven.
bool baseModule(Parts& parts, float x0, float x1, float z0, float z1, float face, bool allowOven, SimRng& rng) {
  const float gap = 0.006f;
  const float w = x1 - x0;
  const float cx = 0.5f * (x0 + x1);
  const double pick = rng.uniform();
  if (allowOven && pick < 0.2 && w > 0.55f) {  // oven: control strip, door with a window frame, bar
    const float strip = uni(rng, 0.08, 0.12);
    slab(parts, cx, face - 0.005f, z1 - strip, w - gap, 0.01f, strip - gap);
    const float door = z1 - strip - z0 - 0.08f;
    slab(parts, cx, face, z0 + 0.08f, w - gap, 0.03f, door);
    slab(parts, cx, face + 0.005f, z0 + 0.08f + 0.12f * door, 0.7f * w, 0.03f, 0.12f * door);  // frame bar
    slab(parts, cx, face + 0.05f, z0 + 0.08f + 0.9f * door, 0.8f * w, 0.02f, 0.02f);             // handle bar
    slab(parts, cx, face, z0, w - gap, 0.02f, 0.08f - gap);  // drawer under it
    return true;
  }
  if (pick < 0.45) {  // drawer stack
    drawerFronts(parts, x0, x1, z0, z1, face, 2 + rng.index(3), 0.75f, false, rng);
    return false;
  }
  const int doors = w > 0.65f ? 2 : 1;
  const float dw = w / static_cast<float>(doors);
  const bool topDrawer = rng.chance(0.5);
  const float dz = topDrawer ? uni(rng, 0.12, 0.18) : 0.0f;
  if (topDrawer) {
    slab(parts, cx, face, z1 - dz + 0.5f * gap, w - gap, 0.02f, dz - gap);
    handle(parts, cx, z1 - 0.5f * dz, face + 0.01f, false, 0.7f * w, rng);
  }
  for (int i = 0; i < doors; ++i) {
    const float x = x0 + dw * (static_cast<float>(i) + 0.5f);
    slab(parts, x, face, z0 + 0.5f * gap, dw - gap, 0.02f, z1 - z0 - dz - gap);
    const float hx = x + (doors == 1 ? (rng.chance(0.5) ? 0.4f : -0.4f) : (i == 0 ? 0.4f : -0.4f)) * dw;
    handle(parts, hx, z1 - dz - 0.12f, face + 0.01f, true, 0.5f * (z1 - z0 - dz), rng);
  }
  return false;
}

/// Module borders from @p x0 to @p x1: modules of minWidth-0.9 m, the last one what is left
/// (at most 0.95 m).
std::vector<float> moduleCuts(float x0, float x1, double minWidth, SimRng& rng) {
  std::vector<float> cuts{x0};
  while (x1 - cuts.back() > 0.95f) cuts.push_back(cuts.back() + uni(rng, minWidth, 0.9));
  cuts.push_back(x1);
  return cuts;
}

/// A tall fridge at [x0, x1] against the back y = @p back, with a freezer door and handles.
void fridge(Parts& parts, float x0, float x1, float back, float depth, float h, SimRng& rng) {
  const float w = x1 - x0;
  const float cx = 0.5f * (x0 + x1);
  slab(parts, cx, back + 0.5f * (depth - 0.03f), 0.0f, w - 0.01f, depth - 0.03f, h);
  const float face = back + depth - 0.03f;
  const float split = uni(rng, 0.55, 0.7) * h;
  slab(parts, cx, face + 0.015f, 0.02f, w - 0.02f, 0.03f, split - 0.03f);
  slab(parts, cx, face + 0.015f, split + 0.01f, w - 0.02f, 0.03f, h - split - 0.02f);
  const float hx = cx + (rng.chance(0.5) ? 0.42f : -0.42f) * w;
  slab(parts, hx, face + 0.06f, split - 0.45f, 0.02f, 0.02f, 0.4f);
  slab(parts, hx, face + 0.06f, split + 0.06f, 0.02f, 0.02f, std::min(0.3f, h - split - 0.1f));
}

/// @p local (centred at the origin) moved to @p c, turned by @p yaw about z, then tipped by
/// @p pitch about its own x axis (positive pitch leans its top towards -y).
Primitive tilted(const Primitive& local, const V3& c, float yaw, float pitch) {
  const Eigen::Isometry3f T(Eigen::Translation3f(c) * Eigen::AngleAxisf(yaw, V3::UnitZ()) *
                            Eigen::AngleAxisf(pitch, V3::UnitX()));
  return placed(local, T);
}
/// A box of @p size so placed: screens, backrests, leaning binders.
Primitive tiltedBox(const V3& c, const V3& size, float yaw, float pitch) {
  return tilted(makeBox(V3::Zero(), size), c, yaw, pitch);
}
/// The same for an ellipsoid with semi-axes @p half.
Primitive tiltedEllipsoid(const V3& c, const V3& half, float yaw, float pitch) {
  return tilted(makeEllipsoid(V3::Zero(), half), c, yaw, pitch);
}

/// A computer monitor at (x, y) on a surface at z: foot, neck and a screen (at most @p maxWidth
/// wide) turned by @p yaw and tipped back a little.
void monitor(Parts& parts, float x, float y, float z, float yaw, float maxWidth, SimRng& rng) {
  const float w = std::min(uni(rng, 0.45, 0.62), maxWidth);
  const float h = w * uni(rng, 0.56, 0.64);
  const float lift = uni(rng, 0.06, 0.16);
  if (rng.chance(0.5)) {
    parts.push_back(makeCylinder(V3(x, y, z), uni(rng, 0.08, 0.12), 0.015f));
  } else {
    const float fw = uni(rng, 0.18, 0.26);
    slab(parts, x, y, z, fw, uni(rng, 0.14, 0.2), 0.015f, yaw);
  }
  slab(parts, x, y - 0.03f, z, 0.05f, 0.03f, lift + 0.5f * h, yaw);
  const float thick = uni(rng, 0.015, 0.05);
  Primitive screen = tiltedBox(V3(x, y, z + lift + 0.5f * h), V3(w, thick, h), yaw, uni(rng, 0.0, 0.2));
  if (rng.chance(0.4)) screen.dropout = uni(rng, 0.3, 0.8);  // glossy black panels return little
  parts.push_back(screen);
}

}  // namespace

FurnitureItem workstation(SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Desk;
  const float w = uni(rng, 1.2, 1.8);
  const float d = uni(rng, 0.7, 0.85);
  const float h = uni(rng, 0.72, 0.76);
  const float top = uni(rng, 0.02, 0.035);
  slab(it.parts, 0, 0, h - top, w, d, top);
  if (rng.chance(0.55)) {  // steel frame: a foot bar, a post and a top rail at each end, a beam
    for (const float s : {-1.0f, 1.0f}) {
      const float x = s * (0.5f * w - 0.06f);
      slab(it.parts, x, 0, 0, 0.06f, d - 0.08f, 0.04f);
      slab(it.parts, x, 0, 0.04f, 0.07f, 0.05f, h - top - 0.07f);
      slab(it.parts, x, 0, h - top - 0.04f, 0.05f, d - 0.12f, 0.04f);
    }
    slab(it.parts, 0, -0.2f * d, h - top - 0.1f, w - 0.2f, 0.05f, 0.06f);
  } else {  // panel ends
    for (const float s : {-1.0f, 1.0f}) slab(it.parts, s * (0.5f * w - 0.015f), 0, 0, 0.03f, d - 0.04f, h - top);
  }
  if (rng.chance(0.6)) slab(it.parts, 0, -0.5f * d + 0.05f, h - top - uni(rng, 0.3, 0.45), w - 0.12f, 0.02f, 0.3f);  // modesty panel
  const float side = rng.chance(0.5) ? 1.0f : -1.0f;  // where the pedestal and the tower go
  if (rng.chance(0.6)) {  // drawer pedestal on castors under one end
    const float pw = uni(rng, 0.38, 0.43), pd = uni(rng, 0.5, 0.6), ph = uni(rng, 0.55, 0.62);
    const float px = side * (0.5f * w - 0.5f * pw - 0.1f), py = 0.5f * d - 0.5f * pd - 0.05f;
    slab(it.parts, px, py, 0.04f, pw, pd, ph - 0.04f);
    for (const float sx : {-1.0f, 1.0f}) {
      for (const float sy : {-1.0f, 1.0f}) it.parts.push_back(makeSphere(V3(px + sx * 0.4f * pw, py + sy * 0.4f * pd, 0.02f), 0.02f));
    }
    const int n = 2 + rng.index(2);
    const bool labels = rng.chance(0.3);
    drawerFronts(it.parts, px - 0.5f * pw, px + 0.5f * pw, 0.05f, ph, py + 0.5f * pd + 0.01f, n, 0.7f, labels, rng);
  }
  if (rng.chance(0.6)) {  // computer tower on the floor beside the desk's middle
    const float ty = uni(rng, -0.1, 0.1) * d, tw = uni(rng, 0.18, 0.22), td = uni(rng, 0.4, 0.48);
    slab(it.parts, -side * (0.5f * w - 0.25f), ty, 0, tw, td, uni(rng, 0.36, 0.46));
  }
  // Screens near the back, turned a little towards the sitter; keyboard, mouse, maybe a laptop.
  const int screens = rng.chance(0.45) ? 2 : 1;
  const float mx = screens == 1 ? uni(rng, -0.12, 0.12) * w : 0.0f;
  const float spread = std::min(0.33f, 0.25f * w);  // two screens side by side stay on the desk
  for (int k = 0; k < screens; ++k) {
    const float off = screens == 1 ? 0.0f : (k == 0 ? -spread : spread);
    const float my = -0.5f * d + uni(rng, 0.12, 0.2);
    monitor(it.parts, mx + off, my, h, -off * uni(rng, 0.5, 1.0), screens == 1 ? 0.62f : 2.0f * spread - 0.02f, rng);
  }
  {
    const float ky = uni(rng, 0.05, 0.2) * d, kw = uni(rng, 0.36, 0.46), kd = uni(rng, 0.12, 0.16);
    slab(it.parts, mx, ky, h, kw, kd, 0.025f, uni(rng, -0.1, 0.1));
    const float ox = uni(rng, 0.28, 0.36), oy = uni(rng, 0.05, 0.2) * d;
    slab(it.parts, mx + ox, oy, h, 0.065f, 0.11f, 0.035f, uni(rng, -0.3, 0.3));  // mouse
  }
  if (rng.chance(0.3)) {  // an open laptop at the other end
    const float lx = -side * (0.5f * w - 0.25f), ly = uni(rng, -0.1, 0.1) * d;
    slab(it.parts, lx, ly, h, 0.33f, 0.23f, 0.02f);
    it.parts.push_back(tiltedBox(V3(lx, ly - 0.115f - 0.04f, h + 0.02f + 0.1f), V3(0.33f, 0.01f, 0.22f), 0.0f, uni(rng, 0.15, 0.4)));
  }
  if (rng.chance(0.4)) {  // desk lamp: foot, two arm segments, head
    const float lx = side * (0.5f * w - 0.12f), ly = -0.5f * d + 0.12f;
    it.parts.push_back(makeCylinder(V3(lx, ly, h), 0.08f, 0.025f));
    it.parts.push_back(tiltedBox(V3(lx, ly + 0.08f, h + 0.2f), V3(0.025f, 0.025f, 0.42f), 0.0f, -0.4f));
    it.parts.push_back(tiltedBox(V3(lx, ly + 0.27f, h + 0.38f), V3(0.025f, 0.3f, 0.025f), 0.0f, -0.3f));
    it.parts.push_back(makeCylinder(V3(lx, ly + 0.4f, h + 0.26f), 0.07f, 0.1f));
  }
  // Papers and mugs at the other end (clutter objects reach 0.23 m from their centre).
  addClutter(it.parts, V2(0.25f - 0.5f * w, 0.25f - 0.5f * d), V2(-0.15f * w, 0.5f * d - 0.25f), h, rng.index(5), rng);
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = h + 0.45f;
  return it;
}

FurnitureItem swivelChair(SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Chair;
  const float seat = uni(rng, 0.44, 0.52);
  const float s = uni(rng, 0.44, 0.52);
  const float spin = uni(rng, 0.0, 1.2566);  // the five-star base, turned at random
  for (int k = 0; k < 5; ++k) {
    const float a = spin + 1.2566371f * static_cast<float>(k);
    const V2 dir(std::cos(a), std::sin(a));
    it.parts.push_back(makeBox(V3(0.15f * dir.x(), 0.15f * dir.y(), 0.07f), V3(0.3f, 0.04f, 0.035f), a));
    it.parts.push_back(makeSphere(V3(0.29f * dir.x(), 0.29f * dir.y(), 0.025f), 0.025f));
  }
  it.parts.push_back(makeCylinder(V3(0, 0, 0.06f), 0.03f, seat - 0.15f));
  it.parts.push_back(makeCylinder(V3(0, 0, seat - 0.25f), 0.04f, 0.14f));
  slab(it.parts, 0, 0, seat - 0.11f, 0.5f * s, 0.5f * s, 0.03f);  // mechanism plate
  it.parts.push_back(tiltedBox(V3(0, 0, seat - 0.04f), V3(s, s, 0.08f), 0.0f, uni(rng, -0.08, 0.02)));
  const float recline = uni(rng, 0.08, 0.3);
  const float bh = uni(rng, 0.4, 0.62);
  slab(it.parts, 0, -0.5f * s + 0.02f, seat - 0.1f, 0.06f, 0.03f, 0.22f);  // back support bar
  const float by = -0.5f * s - 0.02f - 0.5f * bh * std::sin(recline);
  it.parts.push_back(tiltedBox(V3(0, by, seat + 0.1f + 0.5f * bh * std::cos(recline)), V3(0.9f * s, 0.06f, bh), 0.0f, recline));
  if (rng.chance(0.6)) {  // armrests: post and pad
    for (const float sx : {-1.0f, 1.0f}) {
      slab(it.parts, sx * (0.5f * s + 0.02f), -0.05f, seat - 0.06f, 0.03f, 0.05f, 0.24f);
      slab(it.parts, sx * (0.5f * s + 0.02f), -0.02f, seat + 0.18f, 0.07f, 0.26f, 0.03f);
    }
  }
  it.halfSize = V2(0.32f, std::max(0.32f, 0.5f * s + 0.06f + bh * std::sin(recline)));
  it.height = seat + 0.1f + bh;
  return it;
}

FurnitureItem filingCabinet(SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Cabinet;
  const bool lateral = rng.chance(0.35);
  const float w = lateral ? uni(rng, 0.8, 1.0) : uni(rng, 0.4, 0.5);
  const float d = lateral ? uni(rng, 0.42, 0.5) : uni(rng, 0.55, 0.65);
  const int n = 2 + rng.index(3);
  const float h = 0.33f * static_cast<float>(n) + uni(rng, 0.0, 0.05);
  slab(it.parts, 0, -0.01f, 0, w, d - 0.02f, h);
  const bool labels = rng.chance(0.5);
  drawerFronts(it.parts, -0.5f * w, 0.5f * w, 0.01f, h - 0.01f, 0.5f * d - 0.01f, n, 0.7f, labels, rng);
  if (h < 1.2f) {
    const V2 room = (V2(0.5f * w, 0.5f * d) - V2::Constant(0.23f)).cwiseMax(0.0f);
    addClutter(it.parts, -room, room, h, rng.index(4), rng);
  }
  it.halfSize = V2(0.5f * w, 0.5f * d + 0.03f);
  it.height = h;
  return it;
}

FurnitureItem binderShelf(float roomHeight, SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Shelf;
  const float w = uni(rng, 0.8, 1.8);
  const float d = uni(rng, 0.32, 0.42);
  const float h = std::min(uni(rng, 0.75, 2.1), roomHeight - 0.15f);
  const int boards = std::max(2, static_cast<int>(h / 0.38f));
  const float step = h / static_cast<float>(boards);
  shelfCarcass(it.parts, w, d, h);
  for (int b = 0; b < boards; ++b) {
    const float z = 0.05f + static_cast<float>(b) * step;
    slab(it.parts, 0, 0, z - 0.02f, w - 0.04f, d - 0.01f, 0.02f);
    if (!rng.chance(0.85)) continue;
    // A row of binders, the last few leaning on the row.
    float x = -0.5f * w + 0.03f;
    const float end = x + uni(rng, 0.4, 0.95) * (w - 0.06f);
    const float bh = std::min(uni(rng, 0.28, 0.32), step - 0.04f);
    const float bd = std::min(d - 0.04f, uni(rng, 0.26, 0.3));
    while (x < end) {
      const float bw = rng.chance(0.7) ? uni(rng, 0.05, 0.085) : uni(rng, 0.02, 0.04);
      slab(it.parts, x + 0.5f * bw, 0.0f, z, bw, bd, bh);
      x += bw + 0.002f;
    }
    if (rng.chance(0.4)) {
      const float lean = uni(rng, 0.2, 0.45);
      const float reach = bh * std::sin(lean) + 0.1f;  // how far right of x a leaning binder stands
      for (int k = 0, m = 1 + rng.index(3); k < m && x + reach < 0.5f * w - 0.03f; ++k) {
        const float bw = uni(rng, 0.04, 0.08);
        // Tipped about y towards the row: the binder's top rests against the last one standing.
        const Eigen::Isometry3f T(Eigen::Translation3f(x + 0.5f * bw + 0.5f * bh * std::sin(lean), 0.0f, z + 0.5f * bh * std::cos(lean)) *
                                  Eigen::AngleAxisf(-lean, V3::UnitY()));
        it.parts.push_back(placed(makeBox(V3::Zero(), V3(bw, bd, bh)), T));
        x += bw / std::cos(lean) + 0.01f;
      }
    }
  }
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = h;
  return it;
}

FurnitureItem softBed(SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Bed;
  const bool twin = rng.chance(0.35);
  const float w = twin ? uni(rng, 0.9, 1.2) : uni(rng, 1.4, 1.8);
  const float l = uni(rng, 1.95, 2.1);
  const float frame = uni(rng, 0.22, 0.35);
  const float mattress = uni(rng, 0.18, 0.26);
  const float top = frame + mattress;
  slab(it.parts, 0, 0, 0, w, l, frame);
  slab(it.parts, 0, 0.02f, frame, w - 0.04f, l - 0.06f, mattress);
  const float hb = uni(rng, 0.9, 1.25);
  slab(it.parts, 0, -0.5f * l + 0.03f, 0, w + 0.04f, 0.06f, hb);  // headboard
  if (rng.chance(0.5)) it.parts.push_back(makeEllipsoid(V3(0, -0.5f * l + 0.07f, top + 0.5f * (hb - top)), V3(0.5f * w, 0.05f, 0.3f * (hb - top))));
  // A rumpled duvet: a sheet over the mattress and overlapping flattened lumps on it.
  const float y0 = -0.5f * l + uni(rng, 0.4, 0.6);
  slab(it.parts, 0, 0.5f * (y0 + 0.5f * l), top - 0.1f, w + 0.05f, 0.5f * l - y0 + 0.02f, 0.12f);
  const int lumps = 4 + rng.index(4);
  const float seg = (0.5f * l - y0) / static_cast<float>(lumps);
  for (int k = 0; k < lumps; ++k) {
    const float y = y0 + seg * (static_cast<float>(k) + 0.5f);
    const float x = uni(rng, -0.15, 0.15) * w;
    float hx = uni(rng, 0.35, 0.52) * w, hy = uni(rng, 0.8, 1.4) * seg;
    const float hz = uni(rng, 0.03, 0.08);
    // No lump hangs in the air beside or beyond the bed, turned by up to 0.12 rad as it is.
    hx = std::min(hx, 0.5f * w + 0.02f - std::abs(x) - 0.12f * hy);
    hy = std::min(hy, 0.5f * l + 0.02f - y - 0.12f * hx);
    it.parts.push_back(makeEllipsoid(V3(x, y, top + 0.02f), V3(hx, hy, hz), uni(rng, -0.12, 0.12)));
  }
  // Pillows against the headboard, leaning back.
  const int pillows = twin ? 1 + rng.index(2) : 2 + rng.index(3);
  for (int k = 0; k < pillows; ++k) {
    const float x = (static_cast<float>(k % 2) - 0.5f) * (twin ? 0.1f : 0.5f) * w + uni(rng, -0.05, 0.05);
    const float hx = std::min(uni(rng, 0.25, 0.35), 0.45f * w), hy = uni(rng, 0.06, 0.1), hz = uni(rng, 0.15, 0.22);
    const float y = -0.5f * l + 0.09f + hy + 0.06f * static_cast<float>(k / 2);
    const float yaw = uni(rng, -0.15, 0.15);
    it.parts.push_back(tiltedEllipsoid(V3(x, y, top + hz * 0.8f), V3(hx, hy, hz), yaw, uni(rng, 0.2, 0.7)));
  }
  if (rng.chance(0.4)) {  // a folded throw across the foot
    it.parts.push_back(makeEllipsoid(V3(0, 0.5f * l - 0.3f, top + 0.06f), V3(0.5f * w + 0.02f, 0.2f, 0.05f)));
  }
  it.halfSize = V2(0.5f * w + 0.03f, 0.5f * l);
  it.height = std::max(1.0f, hb);
  return it;
}

FurnitureItem nightstand(SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Cabinet;
  const float w = uni(rng, 0.4, 0.55), d = uni(rng, 0.35, 0.45), h = uni(rng, 0.45, 0.62);
  slab(it.parts, 0, -0.01f, 0, w, d - 0.02f, h);
  const int n = 1 + rng.index(2);
  drawerFronts(it.parts, -0.5f * w, 0.5f * w, 0.05f, h - 0.02f, 0.5f * d - 0.01f, n, 0.6f, false, rng);
  if (rng.chance(0.75)) {  // a bedside lamp: foot, stem, shade
    const float x = uni(rng, -0.1, 0.1) * w, y = -0.1f * d;
    const float stem = uni(rng, 0.2, 0.35), shade = uni(rng, 0.1, 0.16);
    it.parts.push_back(makeCylinder(V3(x, y, h), uni(rng, 0.05, 0.08), 0.03f));
    it.parts.push_back(makeCylinder(V3(x, y, h + 0.03f), 0.012f, stem));
    if (rng.chance(0.6)) it.parts.push_back(makeCylinder(V3(x, y, h + stem), shade, uni(rng, 0.15, 0.24)));
    else it.parts.push_back(makeEllipsoid(V3(x, y, h + stem + 0.08f), V3(shade, shade, uni(rng, 0.08, 0.14))));
  }
  const V2 free = (V2(0.5f * w, 0.5f * d) - V2::Constant(0.23f)).cwiseMax(0.0f);
  addClutter(it.parts, -free, free, h, rng.index(3), rng);
  it.halfSize = V2(0.5f * w, 0.5f * d + 0.03f);
  it.height = h;
  return it;
}

FurnitureItem softSofa(SimRng& rng, bool armchairOnly) {
  FurnitureItem it;
  it.kind = FurnitureKind::Sofa;
  const float w = armchairOnly ? uni(rng, 0.75, 0.95) : uni(rng, 1.5, 2.4);
  const float d = uni(rng, 0.8, 0.98);
  const float arm = uni(rng, 0.12, 0.22);
  const float base = uni(rng, 0.3, 0.4);
  const float legs = uni(rng, 0.04, 0.12);
  for (const float sx : {-1.0f, 1.0f}) {
    for (const float sy : {-1.0f, 1.0f}) {
      it.parts.push_back(makeCylinder(V3(sx * (0.5f * w - 0.06f), sy * (0.5f * d - 0.06f), 0.0f), 0.025f, legs));
    }
  }
  slab(it.parts, 0, 0, legs, w, d, base - legs);
  const float armTop = uni(rng, 0.55, 0.68);
  for (const float sx : {-1.0f, 1.0f}) {  // arms with a rolled top
    slab(it.parts, sx * (0.5f * w - 0.5f * arm), 0, legs, arm, d, armTop - legs - 0.06f);
    it.parts.push_back(makeEllipsoid(V3(sx * (0.5f * w - 0.5f * arm), 0.0f, armTop - 0.06f), V3(0.5f * arm + 0.01f, 0.5f * d, 0.07f)));
  }
  const float backH = uni(rng, 0.4, 0.5);
  slab(it.parts, 0, -0.5f * d + 0.08f, base, w - 2 * arm, 0.16f, backH * 0.8f);  // back frame
  const int seats = armchairOnly ? 1 : (w > 1.9f ? 3 : 2);
  const float cw = (w - 2 * arm) / static_cast<float>(seats);
  const float recline = uni(rng, 0.15, 0.35);
  for (int i = 0; i < seats; ++i) {
    const float x = -0.5f * w + arm + cw * (static_cast<float>(i) + 0.5f);
    const float sh = uni(rng, 0.07, 0.11);
    it.parts.push_back(makeEllipsoid(V3(x, 0.08f, base + 0.5f * sh), V3(0.5f * cw, 0.5f * (d - 0.22f), sh)));
    const float bt = uni(rng, 0.09, 0.14);
    it.parts.push_back(tiltedEllipsoid(V3(x, -0.5f * d + 0.16f + bt, base + 0.1f + 0.5f * backH), V3(0.48f * cw, bt, 0.5f * backH),
                                       0.0f, recline));
  }
  for (int k = 0, n = rng.index(armchairOnly ? 2 : 4); k < n; ++k) {  // throw pillows in the corners
    const float sx = k % 2 == 0 ? -1.0f : 1.0f;
    const float x = sx * (0.5f * w - arm - 0.17f) * (k < 2 ? 1.0f : 0.4f);
    const float yaw = -sx * uni(rng, 0.2, 0.6);
    it.parts.push_back(tiltedEllipsoid(V3(x, -0.5f * d + 0.33f, base + 0.24f), V3(0.18f, 0.06f, 0.18f), yaw, uni(rng, 0.3, 0.6)));
  }
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = base + 0.1f + backH;
  return it;
}

FurnitureItem kitchenRun(float length, float roomHeight, bool wallUnits, SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Cabinet;
  const float d = uni(rng, 0.58, 0.64);            // carcass depth, back at the wall
  const float counterZ = uni(rng, 0.86, 0.92);     // worktop surface
  const float plinth = uni(rng, 0.08, 0.15);
  const float overhang = uni(rng, 0.02, 0.04);
  const float top = uni(rng, 0.03, 0.05);
  const float back = -0.5f * d - 0.5f * overhang;  // the wall side of the footprint
  float x0 = -0.5f * length;
  float x1 = 0.5f * length;
  // A fridge at one end, standing a few cm prouder than the units.
  if (length > 1.6f && rng.chance(0.5)) {
    const float fw = uni(rng, 0.6, 0.8);
    const float fh = std::min(uni(rng, 1.75, 2.05), roomHeight - 0.08f);
    if (rng.chance(0.5)) {
      fridge(it.parts, x1 - fw, x1, back, d + overhang, fh, rng);
      x1 -= fw + 0.01f;
    } else {
      fridge(it.parts, x0, x0 + fw, back, d + overhang, fh, rng);
      x0 += fw + 0.01f;
    }
  }
  const float face = back + d;  // front face of the carcass; fronts stand proud of it
  slab(it.parts, 0.5f * (x0 + x1), back + 0.5f * (d - 0.06f), 0.0f, x1 - x0, d - 0.06f, plinth);  // recessed plinth
  slab(it.parts, 0.5f * (x0 + x1), back + 0.5f * d, plinth, x1 - x0, d, counterZ - top - plinth);
  slab(it.parts, 0.5f * (x0 + x1), back + 0.5f * (d + overhang + 0.02f), counterZ - top, x1 - x0 + 0.02f,
       d + overhang + 0.02f, top);
  // Base modules of 0.3-0.9 m.
  const std::vector<float> cuts = moduleCuts(x0, x1, 0.3, rng);
  bool oven = false;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    oven = baseModule(it.parts, cuts[i], cuts[i + 1], plinth + 0.005f, counterZ - top - 0.005f, face + 0.01f, !oven, rng) || oven;
  }
  // On the worktop: sink rim and tap, hob, appliances, small things along the back.
  const float cz = counterZ;
  const float usable = x1 - x0;
  float hobX = 0.0f;
  const bool hob = usable > 1.2f && rng.chance(0.8);
  if (hob) {
    hobX = uni(rng, x0 + 0.35f, x1 - 0.35f);
    slab(it.parts, hobX, back + 0.5f * d, cz, 0.58f, 0.5f, 0.008f);
    for (int k = 0, pots = rng.index(3); k < pots; ++k) {
      it.parts.push_back(makeCylinder(V3(hobX + (k == 0 ? -0.14f : 0.14f), back + 0.5f * d + uni(rng, -0.1, 0.1), cz + 0.008f),
                                      uni(rng, 0.08, 0.13), uni(rng, 0.06, 0.2)));
    }
  }
  if (usable > 1.0f && rng.chance(0.85)) {
    const float sw = uni(rng, 0.4, 0.6), sd = 0.42f, y = back + 0.5f * d + 0.02f;
    float sx = uni(rng, x0 + 0.5f * sw + 0.03f, x1 - 0.5f * sw - 0.03f);
    if (hob && std::abs(sx - hobX) < 0.7f) sx = hobX + (hobX > 0.5f * (x0 + x1) ? -0.75f : 0.75f);
    if (sx > x0 + 0.5f * sw + 0.02f && sx < x1 - 0.5f * sw - 0.02f) {
      for (const float s : {-1.0f, 1.0f}) {  // a raised steel rim
        slab(it.parts, sx + s * 0.5f * sw, y, cz, 0.02f, sd, 0.012f);
        slab(it.parts, sx, y + s * 0.5f * sd, cz, sw, 0.02f, 0.012f);
      }
      const float ty = back + 0.06f;
      it.parts.push_back(makeCylinder(V3(sx, ty, cz), 0.018f, uni(rng, 0.22, 0.35)));
      slab(it.parts, sx, ty + 0.1f, cz + 0.22f, 0.025f, 0.2f, 0.025f);
    }
  }
  const int appliances = rng.index(4);
  for (int k = 0; k < appliances; ++k) {
    const double pick = rng.uniform();
    const V3 size = pick < 0.35  ? V3(uni(rng, 0.44, 0.52), uni(rng, 0.32, 0.4), uni(rng, 0.26, 0.31))  // microwave
                    : pick < 0.6 ? V3(uni(rng, 0.2, 0.3), uni(rng, 0.3, 0.38), uni(rng, 0.3, 0.4))    // coffee machine
                    : pick < 0.8 ? V3(0.18f, 0.18f, uni(rng, 0.2, 0.26))                             // kettle
                                 : V3(uni(rng, 0.25, 0.4), uni(rng, 0.15, 0.25), uni(rng, 0.18, 0.22));  // toaster
    const float margin = 0.5f * size.x() + 0.02f;
    if (usable < 2.0f * margin) continue;
    const float x = uni(rng, x0 + margin, x1 - margin);
    if (hob && std::abs(x - hobX) < 0.3f + margin) continue;
    const float y = back + 0.03f + 0.5f * size.y();
    if (pick >= 0.6 && pick < 0.8) {  // kettle on its base
      it.parts.push_back(makeCylinder(V3(x, y, cz), 0.09f, 0.02f));
      it.parts.push_back(makeCylinder(V3(x, y, cz + 0.02f), 0.075f, size.z() - 0.02f));
    } else {
      slab(it.parts, x, y, cz, size.x(), size.y(), size.z());
    }
    if (pick >= 0.35 && pick < 0.6) it.parts.push_back(makeCylinder(V3(x, y + 0.5f * size.y() + 0.05f, cz), 0.04f, 0.1f));
  }
  // Small things along the back of the worktop (clutter objects reach 0.23 m from their centre).
  if (usable > 0.6f) addClutter(it.parts, V2(x0 + 0.25f, back + 0.24f), V2(x1 - 0.25f, back + 0.3f), cz, 2 + rng.index(7), rng);
  // Wall units with doors and handles, an open shelf now and then; a hood over the hob.
  if (wallUnits) {
    const float wz = cz + uni(rng, 0.5, 0.62);
    const float wh = std::min(uni(rng, 0.55, 0.9), roomHeight - wz - 0.02f);
    const float wd = uni(rng, 0.3, 0.36);
    const float wface = back + wd;
    if (wh > 0.3f) {
      const std::vector<float> wc = moduleCuts(x0, x1, 0.4, rng);
      for (std::size_t i = 0; i + 1 < wc.size(); ++i) {
        const float a = wc[i], b = wc[i + 1], cx = 0.5f * (a + b);
        if (hob && std::abs(cx - hobX) < 0.35f) {  // the hood
          slab(it.parts, hobX, back + 0.25f, wz - 0.05f, 0.6f, 0.5f, 0.08f);
          slab(it.parts, hobX, back + 0.14f, wz + 0.03f, 0.28f, 0.26f, roomHeight - wz - 0.03f);
          continue;
        }
        if (rng.chance(0.15)) {  // open shelf with things on it
          slab(it.parts, cx, back + 0.5f * wd, wz, b - a, wd, 0.02f);
          slab(it.parts, cx, back + 0.5f * wd, wz + 0.5f * wh, b - a, wd, 0.02f);
          for (int j = 0, n = 1 + rng.index(5); j < n; ++j) {  // jars, tins, mugs
            const float r = uni(rng, 0.03, 0.06);
            it.parts.push_back(makeCylinder(V3(uni(rng, a + r + 0.01f, b - r - 0.01f), back + 0.5f * wd, wz + 0.02f), r,
                                            uni(rng, 0.06, std::min(0.2f, 0.5f * wh - 0.05f))));
          }
          continue;
        }
        slab(it.parts, cx, back + 0.5f * (wd - 0.02f), wz, b - a, wd - 0.02f, wh);
        const int doors = b - a > 0.65f ? 2 : 1;
        const float dw = (b - a) / static_cast<float>(doors);
        for (int k = 0; k < doors; ++k) {
          const float x = a + dw * (static_cast<float>(k) + 0.5f);
          slab(it.parts, x, wface - 0.01f, wz + 0.003f, dw - 0.006f, 0.02f, wh - 0.006f);
          handle(it.parts, x + (k == 0 ? 0.4f : -0.4f) * dw, wz + 0.1f, wface, true, 0.5f * wh, rng);
        }
      }
    }
  }
  darkenSome(it.parts, rng);
  it.halfSize = V2(0.5f * length, 0.5f * (d + overhang) + 0.02f);
  it.height = 1.5f;  // look at the worktop and the wall units
  return it;
}

bool standsAgainstWall(FurnitureKind kind) {
  switch (kind) {
    case FurnitureKind::Desk:
    case FurnitureKind::Shelf:
    case FurnitureKind::Cabinet:
    case FurnitureKind::Sideboard:
    case FurnitureKind::Bed:
    case FurnitureKind::Sofa:
      return true;
    default:
      return false;
  }
}

FurnitureItem makeFurniture(FurnitureKind kind, float roomHeight, SimRng& rng) {
  FurnitureItem it;
  switch (kind) {
    case FurnitureKind::Table: it = table(rng); break;
    case FurnitureKind::Desk: it = desk(rng); break;
    case FurnitureKind::Chair: it = chair(rng); break;
    case FurnitureKind::Shelf: it = shelf(roomHeight, rng); break;
    case FurnitureKind::Cabinet: it = cabinet(rng, false); break;
    case FurnitureKind::Sideboard: it = cabinet(rng, true); break;
    case FurnitureKind::Bed: it = bed(rng); break;
    case FurnitureKind::Sofa: it = sofa(rng); break;
    default: it = smallItem(kind, roomHeight, rng); break;
  }
  it.kind = kind;
  darkenSome(it.parts, rng);
  return it;
}

void addClutter(Parts& parts, const V2& lo, const V2& hi, float z, int count, SimRng& rng) {
  for (int i = 0; i < count; ++i) {
    const float x = uni(rng, lo.x(), hi.x());
    const float y = uni(rng, lo.y(), hi.y());
    const double pick = rng.uniform();
    if (pick < 0.45) {  // book, box, laptop
      slab(parts, x, y, z, uni(rng, 0.08, 0.35), uni(rng, 0.08, 0.3), uni(rng, 0.02, 0.25), uni(rng, -1.6, 1.6));
    } else if (pick < 0.85) {  // cup, bottle, vase
      parts.push_back(makeCylinder(V3(x, y, z), uni(rng, 0.03, 0.08), uni(rng, 0.08, 0.3)));
    } else {  // ball, fruit
      const float r = uni(rng, 0.04, 0.12);
      parts.push_back(makeSphere(V3(x, y, z + r), r));
    }
  }
}

}  // namespace pare::sim
