// Offices and soft furnishings: workstations, swivel chairs, filing cabinets, binder shelves,
// beds with duvets, nightstands, upholstered sofas (tilted boxes and ellipsoids).
#include <pare/sim/furniture.hpp>

#include <algorithm>
#include <cmath>

#include "sim/furniture_parts.hpp"

namespace pare::sim {

using namespace detail;

namespace {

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
  Primitive screen =
      tiltedBox(V3(x, y, z + lift + 0.5f * h), V3(w, thick, h), yaw, uni(rng, 0.0, 0.2));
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
    for (const float s : {-1.0f, 1.0f})
      slab(it.parts, s * (0.5f * w - 0.015f), 0, 0, 0.03f, d - 0.04f, h - top);
  }
  if (rng.chance(0.6))
    slab(it.parts, 0, -0.5f * d + 0.05f, h - top - uni(rng, 0.3, 0.45), w - 0.12f, 0.02f,
         0.3f);                                       // modesty panel
  const float side = rng.chance(0.5) ? 1.0f : -1.0f;  // where the pedestal and the tower go
  if (rng.chance(0.6)) {                              // drawer pedestal on castors under one end
    const float pw = uni(rng, 0.38, 0.43), pd = uni(rng, 0.5, 0.6), ph = uni(rng, 0.55, 0.62);
    const float px = side * (0.5f * w - 0.5f * pw - 0.1f), py = 0.5f * d - 0.5f * pd - 0.05f;
    slab(it.parts, px, py, 0.04f, pw, pd, ph - 0.04f);
    for (const float sx : {-1.0f, 1.0f}) {
      for (const float sy : {-1.0f, 1.0f})
        it.parts.push_back(makeSphere(V3(px + sx * 0.4f * pw, py + sy * 0.4f * pd, 0.02f), 0.02f));
    }
    const int n = 2 + rng.index(2);
    const bool labels = rng.chance(0.3);
    drawerFronts(it.parts, px - 0.5f * pw, px + 0.5f * pw, 0.05f, ph, py + 0.5f * pd + 0.01f, n,
                 0.7f, labels, rng);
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
    monitor(it.parts, mx + off, my, h, -off * uni(rng, 0.5, 1.0),
            screens == 1 ? 0.62f : 2.0f * spread - 0.02f, rng);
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
    it.parts.push_back(tiltedBox(V3(lx, ly - 0.115f - 0.04f, h + 0.02f + 0.1f),
                                 V3(0.33f, 0.01f, 0.22f), 0.0f, uni(rng, 0.15, 0.4)));
  }
  if (rng.chance(0.4)) {  // desk lamp: foot, two arm segments, head
    const float lx = side * (0.5f * w - 0.12f), ly = -0.5f * d + 0.12f;
    it.parts.push_back(makeCylinder(V3(lx, ly, h), 0.08f, 0.025f));
    it.parts.push_back(
        tiltedBox(V3(lx, ly + 0.08f, h + 0.2f), V3(0.025f, 0.025f, 0.42f), 0.0f, -0.4f));
    it.parts.push_back(
        tiltedBox(V3(lx, ly + 0.27f, h + 0.38f), V3(0.025f, 0.3f, 0.025f), 0.0f, -0.3f));
    it.parts.push_back(makeCylinder(V3(lx, ly + 0.4f, h + 0.26f), 0.07f, 0.1f));
  }
  // Papers and mugs at the other end (clutter objects reach 0.23 m from their centre).
  addClutter(it.parts, V2(0.25f - 0.5f * w, 0.25f - 0.5f * d), V2(-0.15f * w, 0.5f * d - 0.25f), h,
             rng.index(5), rng);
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
    it.parts.push_back(
        makeBox(V3(0.15f * dir.x(), 0.15f * dir.y(), 0.07f), V3(0.3f, 0.04f, 0.035f), a));
    it.parts.push_back(makeSphere(V3(0.29f * dir.x(), 0.29f * dir.y(), 0.025f), 0.025f));
  }
  it.parts.push_back(makeCylinder(V3(0, 0, 0.06f), 0.03f, seat - 0.15f));
  it.parts.push_back(makeCylinder(V3(0, 0, seat - 0.25f), 0.04f, 0.14f));
  slab(it.parts, 0, 0, seat - 0.11f, 0.5f * s, 0.5f * s, 0.03f);  // mechanism plate
  it.parts.push_back(
      tiltedBox(V3(0, 0, seat - 0.04f), V3(s, s, 0.08f), 0.0f, uni(rng, -0.08, 0.02)));
  const float recline = uni(rng, 0.08, 0.3);
  const float bh = uni(rng, 0.4, 0.62);
  slab(it.parts, 0, -0.5f * s + 0.02f, seat - 0.1f, 0.06f, 0.03f, 0.22f);  // back support bar
  const float by = -0.5f * s - 0.02f - 0.5f * bh * std::sin(recline);
  it.parts.push_back(tiltedBox(V3(0, by, seat + 0.1f + 0.5f * bh * std::cos(recline)),
                               V3(0.9f * s, 0.06f, bh), 0.0f, recline));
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
  drawerFronts(it.parts, -0.5f * w, 0.5f * w, 0.01f, h - 0.01f, 0.5f * d - 0.01f, n, 0.7f, labels,
               rng);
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
        const Eigen::Isometry3f T(Eigen::Translation3f(x + 0.5f * bw + 0.5f * bh * std::sin(lean),
                                                       0.0f, z + 0.5f * bh * std::cos(lean)) *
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
  if (rng.chance(0.5))
    it.parts.push_back(makeEllipsoid(V3(0, -0.5f * l + 0.07f, top + 0.5f * (hb - top)),
                                     V3(0.5f * w, 0.05f, 0.3f * (hb - top))));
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
    const float x =
        (static_cast<float>(k % 2) - 0.5f) * (twin ? 0.1f : 0.5f) * w + uni(rng, -0.05, 0.05);
    const float hx = std::min(uni(rng, 0.25, 0.35), 0.45f * w), hy = uni(rng, 0.06, 0.1),
                hz = uni(rng, 0.15, 0.22);
    const float y = -0.5f * l + 0.09f + hy + 0.06f * static_cast<float>(k / 2);
    const float yaw = uni(rng, -0.15, 0.15);
    it.parts.push_back(
        tiltedEllipsoid(V3(x, y, top + hz * 0.8f), V3(hx, hy, hz), yaw, uni(rng, 0.2, 0.7)));
  }
  if (rng.chance(0.4)) {  // a folded throw across the foot
    it.parts.push_back(
        makeEllipsoid(V3(0, 0.5f * l - 0.3f, top + 0.06f), V3(0.5f * w + 0.02f, 0.2f, 0.05f)));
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
  drawerFronts(it.parts, -0.5f * w, 0.5f * w, 0.05f, h - 0.02f, 0.5f * d - 0.01f, n, 0.6f, false,
               rng);
  if (rng.chance(0.75)) {  // a bedside lamp: foot, stem, shade
    const float x = uni(rng, -0.1, 0.1) * w, y = -0.1f * d;
    const float stem = uni(rng, 0.2, 0.35), shade = uni(rng, 0.1, 0.16);
    it.parts.push_back(makeCylinder(V3(x, y, h), uni(rng, 0.05, 0.08), 0.03f));
    it.parts.push_back(makeCylinder(V3(x, y, h + 0.03f), 0.012f, stem));
    if (rng.chance(0.6))
      it.parts.push_back(makeCylinder(V3(x, y, h + stem), shade, uni(rng, 0.15, 0.24)));
    else
      it.parts.push_back(
          makeEllipsoid(V3(x, y, h + stem + 0.08f), V3(shade, shade, uni(rng, 0.08, 0.14))));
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
      it.parts.push_back(
          makeCylinder(V3(sx * (0.5f * w - 0.06f), sy * (0.5f * d - 0.06f), 0.0f), 0.025f, legs));
    }
  }
  slab(it.parts, 0, 0, legs, w, d, base - legs);
  const float armTop = uni(rng, 0.55, 0.68);
  for (const float sx : {-1.0f, 1.0f}) {  // arms with a rolled top
    slab(it.parts, sx * (0.5f * w - 0.5f * arm), 0, legs, arm, d, armTop - legs - 0.06f);
    it.parts.push_back(makeEllipsoid(V3(sx * (0.5f * w - 0.5f * arm), 0.0f, armTop - 0.06f),
                                     V3(0.5f * arm + 0.01f, 0.5f * d, 0.07f)));
  }
  const float backH = uni(rng, 0.4, 0.5);
  slab(it.parts, 0, -0.5f * d + 0.08f, base, w - 2 * arm, 0.16f, backH * 0.8f);  // back frame
  const int seats = armchairOnly ? 1 : (w > 1.9f ? 3 : 2);
  const float cw = (w - 2 * arm) / static_cast<float>(seats);
  const float recline = uni(rng, 0.15, 0.35);
  for (int i = 0; i < seats; ++i) {
    const float x = -0.5f * w + arm + cw * (static_cast<float>(i) + 0.5f);
    const float sh = uni(rng, 0.07, 0.11);
    it.parts.push_back(
        makeEllipsoid(V3(x, 0.08f, base + 0.5f * sh), V3(0.5f * cw, 0.5f * (d - 0.22f), sh)));
    const float bt = uni(rng, 0.09, 0.14);
    it.parts.push_back(tiltedEllipsoid(V3(x, -0.5f * d + 0.16f + bt, base + 0.1f + 0.5f * backH),
                                       V3(0.48f * cw, bt, 0.5f * backH), 0.0f, recline));
  }
  for (int k = 0, n = rng.index(armchairOnly ? 2 : 4); k < n;
       ++k) {  // throw pillows in the corners
    const float sx = k % 2 == 0 ? -1.0f : 1.0f;
    const float x = sx * (0.5f * w - arm - 0.17f) * (k < 2 ? 1.0f : 0.4f);
    const float yaw = -sx * uni(rng, 0.2, 0.6);
    it.parts.push_back(tiltedEllipsoid(V3(x, -0.5f * d + 0.33f, base + 0.24f),
                                       V3(0.18f, 0.06f, 0.18f), yaw, uni(rng, 0.3, 0.6)));
  }
  it.halfSize = V2(0.5f * w, 0.5f * d);
  it.height = base + 0.1f + backH;
  return it;
}

}  // namespace pare::sim
