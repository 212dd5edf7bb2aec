// Fitted kitchens: base and wall units with fronts and handles, worktop, sink, hob, fridge.
#include <pare/sim/furniture.hpp>

#include <algorithm>
#include <cmath>

#include "sim/furniture_parts.hpp"

namespace pare::sim {

using namespace detail;

namespace detail {

void handle(Parts& parts, float x, float z, float face, bool vertical, float maxLength,
            SimRng& rng) {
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

void drawerFronts(Parts& parts, float x0, float x1, float z0, float z1, float face, int n,
                  float handleAt, bool labels, SimRng& rng) {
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

}  // namespace detail

namespace {

/// The fronts of one base-cabinet module [x0, x1] between heights z0 and z1: doors, a drawer
/// stack or an oven, each with its handle. Returns true for the oven.
bool baseModule(Parts& parts, float x0, float x1, float z0, float z1, float face, bool allowOven,
                SimRng& rng) {
  const float gap = 0.006f;
  const float w = x1 - x0;
  const float cx = 0.5f * (x0 + x1);
  const double pick = rng.uniform();
  if (allowOven && pick < 0.2 && w > 0.55f) {  // oven: control strip, door with a window frame, bar
    const float strip = uni(rng, 0.08, 0.12);
    slab(parts, cx, face - 0.005f, z1 - strip, w - gap, 0.01f, strip - gap);
    const float door = z1 - strip - z0 - 0.08f;
    slab(parts, cx, face, z0 + 0.08f, w - gap, 0.03f, door);
    slab(parts, cx, face + 0.005f, z0 + 0.08f + 0.12f * door, 0.7f * w, 0.03f,
         0.12f * door);                                                               // frame bar
    slab(parts, cx, face + 0.05f, z0 + 0.08f + 0.9f * door, 0.8f * w, 0.02f, 0.02f);  // handle bar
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
    const float hx =
        x + (doors == 1 ? (rng.chance(0.5) ? 0.4f : -0.4f) : (i == 0 ? 0.4f : -0.4f)) * dw;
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

}  // namespace

FurnitureItem kitchenRun(float length, float roomHeight, bool wallUnits, SimRng& rng) {
  FurnitureItem it;
  it.kind = FurnitureKind::Cabinet;
  const float d = uni(rng, 0.58, 0.64);         // carcass depth, back at the wall
  const float counterZ = uni(rng, 0.86, 0.92);  // worktop surface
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
  slab(it.parts, 0.5f * (x0 + x1), back + 0.5f * (d - 0.06f), 0.0f, x1 - x0, d - 0.06f,
       plinth);  // recessed plinth
  slab(it.parts, 0.5f * (x0 + x1), back + 0.5f * d, plinth, x1 - x0, d, counterZ - top - plinth);
  slab(it.parts, 0.5f * (x0 + x1), back + 0.5f * (d + overhang + 0.02f), counterZ - top,
       x1 - x0 + 0.02f, d + overhang + 0.02f, top);
  // Base modules of 0.3-0.9 m.
  const std::vector<float> cuts = moduleCuts(x0, x1, 0.3, rng);
  bool oven = false;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    oven = baseModule(it.parts, cuts[i], cuts[i + 1], plinth + 0.005f, counterZ - top - 0.005f,
                      face + 0.01f, !oven, rng) ||
           oven;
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
      it.parts.push_back(makeCylinder(
          V3(hobX + (k == 0 ? -0.14f : 0.14f), back + 0.5f * d + uni(rng, -0.1, 0.1), cz + 0.008f),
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
    const V3 size =
        pick < 0.35
            ? V3(uni(rng, 0.44, 0.52), uni(rng, 0.32, 0.4), uni(rng, 0.26, 0.31))  // microwave
        : pick < 0.6
            ? V3(uni(rng, 0.2, 0.3), uni(rng, 0.3, 0.38), uni(rng, 0.3, 0.4))  // coffee machine
        : pick < 0.8
            ? V3(0.18f, 0.18f, uni(rng, 0.2, 0.26))                                 // kettle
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
    if (pick >= 0.35 && pick < 0.6)
      it.parts.push_back(makeCylinder(V3(x, y + 0.5f * size.y() + 0.05f, cz), 0.04f, 0.1f));
  }
  // Small things along the back of the worktop (clutter objects reach 0.23 m from their centre).
  if (usable > 0.6f)
    addClutter(it.parts, V2(x0 + 0.25f, back + 0.24f), V2(x1 - 0.25f, back + 0.3f), cz,
               2 + rng.index(7), rng);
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
            it.parts.push_back(makeCylinder(
                V3(uni(rng, a + r + 0.01f, b - r - 0.01f), back + 0.5f * wd, wz + 0.02f), r,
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
          handle(it.parts, x + (k == 0 ? 0.4f : -0.4f) * dw, wz + 0.1f, wface, true, 0.5f * wh,
                 rng);
        }
      }
    }
  }
  darkenSome(it.parts, rng);
  it.halfSize = V2(0.5f * length, 0.5f * (d + overhang) + 0.02f);
  it.height = 1.5f;  // look at the worktop and the wall units
  return it;
}

}  // namespace pare::sim
