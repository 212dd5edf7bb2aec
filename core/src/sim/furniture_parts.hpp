#pragma once
// Building blocks shared by the furniture generators (furniture*.cpp). Private to pare_core.

#include <pare/sim/furniture.hpp>

#include <vector>

namespace pare::sim::detail {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;
using Parts = std::vector<Primitive>;

inline float uni(SimRng& rng, double lo, double hi) {
  return static_cast<float>(rng.uniform(lo, hi));
}

/// Box with footprint centre (x, y), bottom at z0 and size (sx, sy, sz).
void slab(Parts& parts, float x, float y, float z0, float sx, float sy, float sz, float yaw = 0.0f);
/// The sides, top, bottom and back of a shelf w wide, d deep, h high.
void shelfCarcass(Parts& parts, float w, float d, float h);
/// Some dark or glossy surfaces (screens, lacquer, black fabric, steel) return little IR.
void darkenSome(std::vector<Primitive>& parts, SimRng& rng);

/// A handle on a front whose face is at y = @p face: a bar (vertical or horizontal, at most
/// @p maxLength long), or a knob.
void handle(Parts& parts, float x, float z, float face, bool vertical, float maxLength,
            SimRng& rng);
/// A stack of @p n drawer fronts on a front face at y = @p face, [x0, x1] wide, from z0 to z1,
/// each with a bar handle at @p handleAt of its height and, with @p labels, a label holder.
void drawerFronts(Parts& parts, float x0, float x1, float z0, float z1, float face, int n,
                  float handleAt, bool labels, SimRng& rng);

}  // namespace pare::sim::detail
