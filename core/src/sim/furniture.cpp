#include <pare/sim/furniture.hpp>

#include <algorithm>
#include <cmath>

#include "sim/furniture_parts.hpp"

namespace pare::sim {

using namespace detail;

namespace detail {

void slab(Parts& parts, float x, float y, float z0, float sx, float sy, float sz, float yaw) {
  parts.push_back(makeBox(V3(x, y, z0 + 0.5f * sz), V3(sx, sy, sz), yaw));
}

void shelfCarcass(Parts& parts, float w, float d, float h) {
  const float t = 0.02f;
  slab(parts, -0.5f * w + 0.5f * t, 0, 0, t, d, h);
  slab(parts, 0.5f * w - 0.5f * t, 0, 0, t, d, h);
  slab(parts, 0, -0.5f * d + 0.005f, 0, w, 0.01f, h);  // back panel
  slab(parts, 0, 0, h - t, w, d, t);
}

void darkenSome(std::vector<Primitive>& parts, SimRng& rng) {
  for (Primitive& p : parts) {
    if (rng.chance(0.05)) p.dropout = uni(rng, 0.2, 0.6);
  }
}

}  // namespace detail

namespace {

/// Four legs under a w x d top, inset by @p inset; round or square.
void legs(Parts& parts, float w, float d, float h, float thick, float inset, bool round) {
  for (const float sx : {-1.0f, 1.0f}) {
    for (const float sy : {-1.0f, 1.0f}) {
      const float x = sx * (0.5f * w - inset);
      const float y = sy * (0.5f * d - inset);
      if (round)
        parts.push_back(makeCylinder(V3(x, y, 0.0f), 0.5f * thick, h));
      else
        slab(parts, x, y, 0.0f, thick, thick, h);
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
  if (h < 1.3f)
    addClutter(it.parts, V2(-0.45f * w, -0.4f * d), V2(0.45f * w, 0.4f * d), h, rng.index(5), rng);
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
    if (rng.chance(0.5))
      it.parts.push_back(makeCylinder(V3(0, 0, 0), r, roomHeight));
    else
      slab(it.parts, 0, 0, 0, 2 * r, 2 * r, roomHeight);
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
    if (rng.chance(0.5))
      it.parts.push_back(makeSphere(V3(0.3f * leaves, 0.1f, pot + 1.6f * leaves), 0.6f * leaves));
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
      slab(it.parts, uni(rng, -0.03, 0.03), uni(rng, -0.03, 0.03), z, w, w * uni(rng, 0.7, 1.0), h,
           uni(rng, -0.3, 0.3));
      z += h;
      w *= uni(rng, 0.7, 0.95);
    }
    it.halfSize = V2(0.4f, 0.4f);
    it.height = z;
  }
  return it;
}

}  // namespace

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
    case FurnitureKind::Table:
      it = table(rng);
      break;
    case FurnitureKind::Desk:
      it = desk(rng);
      break;
    case FurnitureKind::Chair:
      it = chair(rng);
      break;
    case FurnitureKind::Shelf:
      it = shelf(roomHeight, rng);
      break;
    case FurnitureKind::Cabinet:
      it = cabinet(rng, false);
      break;
    case FurnitureKind::Sideboard:
      it = cabinet(rng, true);
      break;
    case FurnitureKind::Bed:
      it = bed(rng);
      break;
    case FurnitureKind::Sofa:
      it = sofa(rng);
      break;
    default:
      it = smallItem(kind, roomHeight, rng);
      break;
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
      slab(parts, x, y, z, uni(rng, 0.08, 0.35), uni(rng, 0.08, 0.3), uni(rng, 0.02, 0.25),
           uni(rng, -1.6, 1.6));
    } else if (pick < 0.85) {  // cup, bottle, vase
      parts.push_back(makeCylinder(V3(x, y, z), uni(rng, 0.03, 0.08), uni(rng, 0.08, 0.3)));
    } else {  // ball, fruit
      const float r = uni(rng, 0.04, 0.12);
      parts.push_back(makeSphere(V3(x, y, z + r), r));
    }
  }
}

}  // namespace pare::sim
