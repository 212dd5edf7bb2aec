#include <pare/sim/ray_scene.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace pare::sim {
namespace {

constexpr int kLeafSize = 2;
constexpr int kMaxDepth = 40;  // traversal stack holds kMaxDepth + 2 entries

/// Ray (local frame) against the box |p_i| <= h_i. On a hit sets t and the local normal.
bool hitBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h,
            float tMin, float tMax, float& t, Eigen::Vector3f& n) {
  float tNear = -std::numeric_limits<float>::infinity();
  float tFar = std::numeric_limits<float>::infinity();
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12f) {
      if (std::abs(o[i]) > h[i]) return false;
      continue;
    }
    const float inv = 1.0f / d[i];
    float t1 = (-h[i] - o[i]) * inv;
    float t2 = (h[i] - o[i]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > tNear) {
      tNear = t1;
      axis = i;
    }
    tFar = std::min(tFar, t2);
    if (tNear > tFar) return false;
  }
  if (axis < 0 || tNear <= tMin || tNear >= tMax) return false;
  t = tNear;
  n = Eigen::Vector3f::Zero();
  n[axis] = d[axis] > 0.0f ? -1.0f : 1.0f;
  return true;
}

/// Ray (local frame) against the cylinder x² + y² <= r², |z| <= hz: side first, then the cap
/// facing the ray.
bool hitCylinder(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float r, float hz, float tMin,
                 float tMax, float& t, Eigen::Vector3f& n) {
  bool found = false;
  const float a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12f) {
    const float b = o.x() * d.x() + o.y() * d.y();
    const float c = o.x() * o.x() + o.y() * o.y() - r * r;
    const float disc = b * b - a * c;
    if (disc >= 0.0f) {
      const float ts = (-b - std::sqrt(disc)) / a;
      const float z = o.z() + ts * d.z();
      if (ts > tMin && ts < tMax && std::abs(z) <= hz) {
        t = ts;
        n = Eigen::Vector3f(o.x() + ts * d.x(), o.y() + ts * d.y(), 0.0f) / r;
        found = true;
      }
    }
  }
  if (std::abs(d.z()) > 1e-12f) {
    const float capZ = d.z() > 0.0f ? -hz : hz;
    const float tc = (capZ - o.z()) / d.z();
    const float x = o.x() + tc * d.x();
    const float y = o.y() + tc * d.y();
    if (tc > tMin && tc < (found ? t : tMax) && x * x + y * y <= r * r) {
      t = tc;
      n = Eigen::Vector3f(0.0f, 0.0f, capZ > 0.0f ? 1.0f : -1.0f);
      found = true;
    }
  }
  return found;
}

bool hitSphere(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float r, float tMin, float tMax,
               float& t, Eigen::Vector3f& n) {
  const float b = o.dot(d);
  const float c = o.squaredNorm() - r * r;
  const float disc = b * b - c;
  if (disc < 0.0f) return false;
  const float ts = -b - std::sqrt(disc);
  if (ts <= tMin || ts >= tMax) return false;
  t = ts;
  n = (o + ts * d) / r;
  return true;
}

/// Ray (local frame) against the ellipsoid with semi-axes @p h: the unit sphere in coordinates
/// scaled by 1 / h, where t keeps its meaning because the direction is scaled, not renormalised.
bool hitEllipsoid(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h,
                  float tMin, float tMax, float& t, Eigen::Vector3f& n) {
  const Eigen::Vector3f os = o.cwiseQuotient(h);
  const Eigen::Vector3f ds = d.cwiseQuotient(h);
  const float a = ds.squaredNorm();
  const float b = os.dot(ds);
  const float c = os.squaredNorm() - 1.0f;
  const float disc = b * b - a * c;
  if (disc < 0.0f || a < 1e-20f) return false;
  const float ts = (-b - std::sqrt(disc)) / a;
  if (ts <= tMin || ts >= tMax) return false;
  t = ts;
  n = (o + ts * d).cwiseQuotient(h.cwiseProduct(h)).normalized();  // gradient of the implicit form
  return true;
}

/// Slab test of a ray against an AABB; true when it overlaps (tMin, tMax).
inline bool hitAabb(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& o,
                    const Eigen::Vector3f& inv, float tMin, float tMax) {
  for (int i = 0; i < 3; ++i) {
    float t1 = (lo[i] - o[i]) * inv[i];
    float t2 = (hi[i] - o[i]) * inv[i];
    if (t1 > t2) std::swap(t1, t2);
    tMin = t1 > tMin ? t1 : tMin;  // NaN-safe: a NaN bound leaves the interval unchanged
    tMax = t2 < tMax ? t2 : tMax;
    if (tMin > tMax) return false;
  }
  return true;
}

}  // namespace

Primitive makeBox(const Eigen::Vector3f& center, const Eigen::Vector3f& size, float yaw) {
  Primitive p;
  p.shape = Shape::Box;
  p.T_world_local = Eigen::Translation3f(center) * Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ());
  p.halfExtents = 0.5f * size.cwiseAbs();
  return p;
}

Primitive makeCylinder(const Eigen::Vector3f& base, float radius, float height) {
  Primitive p;
  p.shape = Shape::Cylinder;
  p.T_world_local = Eigen::Translation3f(base + Eigen::Vector3f(0.0f, 0.0f, 0.5f * height)) *
                    Eigen::AngleAxisf(0.0f, Eigen::Vector3f::UnitZ());
  p.halfExtents = Eigen::Vector3f(radius, radius, 0.5f * height);
  return p;
}

Primitive makeSphere(const Eigen::Vector3f& center, float radius) {
  Primitive p;
  p.shape = Shape::Sphere;
  p.T_world_local =
      Eigen::Translation3f(center) * Eigen::AngleAxisf(0.0f, Eigen::Vector3f::UnitZ());
  p.halfExtents = Eigen::Vector3f::Constant(radius);
  return p;
}

Primitive makeEllipsoid(const Eigen::Vector3f& center, const Eigen::Vector3f& halfAxes, float yaw) {
  Primitive p;
  p.shape = Shape::Ellipsoid;
  p.T_world_local = Eigen::Translation3f(center) * Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ());
  p.halfExtents = halfAxes.cwiseAbs();
  return p;
}

Primitive placed(const Primitive& p, const Eigen::Isometry3f& T) {
  Primitive out = p;
  out.T_world_local = T * p.T_world_local;
  return out;
}

Eigen::AlignedBox3f primitiveBounds(const Primitive& p) {
  const Eigen::Matrix3f R = p.T_world_local.linear();
  const Eigen::Vector3f c = p.T_world_local.translation();
  Eigen::Vector3f half;
  if (p.shape == Shape::Sphere) {
    half = Eigen::Vector3f::Constant(p.halfExtents.x());
  } else if (p.shape == Shape::Box) {
    half = R.cwiseAbs() * p.halfExtents;
  } else if (p.shape == Shape::Ellipsoid) {  // exact: the support of R diag(h) along each axis
    half = (R * p.halfExtents.asDiagonal()).rowwise().norm();
  } else {  // cylinder: disc of radius r spanned by local x/y plus the axis extent
    const Eigen::Vector3f axis = R.col(2);
    const float r = p.halfExtents.x();
    for (int i = 0; i < 3; ++i) {
      half[i] = r * std::sqrt(std::max(0.0f, 1.0f - axis[i] * axis[i])) +
                p.halfExtents.z() * std::abs(axis[i]);
    }
  }
  return Eigen::AlignedBox3f(c - half, c + half);
}

RayScene::RayScene(std::vector<Primitive> primitives) : primitives_(std::move(primitives)) {
  const int n = static_cast<int>(primitives_.size());
  std::vector<Eigen::AlignedBox3f> boxes;
  boxes.reserve(primitives_.size());
  for (const Primitive& p : primitives_) {
    boxes.push_back(primitiveBounds(p));
    solids_.push_back({p.T_world_local.linear().transpose(), p.T_world_local.translation(),
                       p.halfExtents, p.shape});
  }
  order_.resize(primitives_.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (n > 0) {
    nodes_.reserve(2 * primitives_.size());
    build(0, n, boxes, 0);
  }
}

namespace {

float halfArea(const Eigen::AlignedBox3f& b) {
  if (b.isEmpty()) return 0.0f;
  const Eigen::Vector3f e = b.sizes();
  return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
}

/// Binned surface-area-heuristic split of items [begin, end) of @p order: returns the axis and
/// the centroid coordinate to split at, or axis -1 when a leaf is cheaper.
std::pair<int, float> sahSplit(const std::vector<int>& order, int begin, int end,
                               const std::vector<Eigen::AlignedBox3f>& boxes,
                               const Eigen::AlignedBox3f& centers) {
  constexpr int kBins = 12;
  float bestCost = static_cast<float>(end - begin);  // leaf: one test per primitive
  std::pair<int, float> best{-1, 0.0f};
  Eigen::AlignedBox3f parent;
  for (int i = begin; i < end; ++i) parent.extend(boxes[order[i]]);
  const float invParent = 1.0f / std::max(halfArea(parent), 1e-12f);
  for (int axis = 0; axis < 3; ++axis) {
    const float lo = centers.min()[axis];
    const float extent = centers.max()[axis] - lo;
    if (extent <= 0.0f) continue;
    std::array<Eigen::AlignedBox3f, kBins> bin;
    std::array<int, kBins> count{};
    for (int i = begin; i < end; ++i) {
      const int b = std::min(
          kBins - 1, static_cast<int>(kBins * (boxes[order[i]].center()[axis] - lo) / extent));
      bin[b].extend(boxes[order[i]]);
      ++count[b];
    }
    for (int split = 1; split < kBins; ++split) {
      Eigen::AlignedBox3f left, right;
      int nl = 0, nr = 0;
      for (int b = 0; b < split; ++b) {
        if (count[b]) {
          left.extend(bin[b]);
          nl += count[b];
        }
      }
      for (int b = split; b < kBins; ++b) {
        if (count[b]) {
          right.extend(bin[b]);
          nr += count[b];
        }
      }
      if (nl == 0 || nr == 0) continue;
      const float cost = 0.5f + (halfArea(left) * nl + halfArea(right) * nr) * invParent;
      if (cost < bestCost) {
        bestCost = cost;
        best = {axis, lo + extent * static_cast<float>(split) / kBins};
      }
    }
  }
  return best;
}

}  // namespace

int RayScene::build(int begin, int end, const std::vector<Eigen::AlignedBox3f>& boxes, int depth) {
  Eigen::AlignedBox3f bounds;
  Eigen::AlignedBox3f centers;
  for (int i = begin; i < end; ++i) {
    bounds.extend(boxes[order_[i]]);
    centers.extend(boxes[order_[i]].center());
  }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({bounds.min(), bounds.max(), begin, end - begin});
  if (end - begin <= 1 || depth >= kMaxDepth) return index;
  auto [axis, at] = sahSplit(order_, begin, end, boxes, centers);
  int mid = begin;
  if (axis >= 0) {
    mid = static_cast<int>(std::partition(order_.begin() + begin, order_.begin() + end,
                                          [&](int i) { return boxes[i].center()[axis] < at; }) -
                           order_.begin());
  }
  if (axis < 0 || mid == begin || mid == end) {
    if (end - begin <= kLeafSize) return index;
    centers.sizes().maxCoeff(&axis);  // no useful SAH split: median split
    mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int a, int b) {
                       const float ca = boxes[a].center()[axis];
                       const float cb = boxes[b].center()[axis];
                       return ca < cb || (ca == cb && a < b);
                     });
  }
  build(begin, mid, boxes, depth + 1);  // the left child is always index + 1
  const int right = build(mid, end, boxes, depth + 1);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  nodes_[index].axis = axis;
  return index;
}

void RayScene::intersectLeaf(const Node& node, const Eigen::Vector3f& origin,
                             const Eigen::Vector3f& dir, float tMin, RayHit& best) const {
  for (int k = node.first; k < node.first + node.count; ++k) {
    const int id = order_[k];
    const Solid& s = solids_[id];
    const Eigen::Vector3f o = s.R_local_world * (origin - s.origin);
    const Eigen::Vector3f d = s.R_local_world * dir;
    float t = 0.0f;
    Eigen::Vector3f n;
    bool hit = false;
    switch (s.shape) {
      case Shape::Box:
        hit = hitBox(o, d, s.half, tMin, best.t, t, n);
        break;
      case Shape::Cylinder:
        hit = hitCylinder(o, d, s.half.x(), s.half.z(), tMin, best.t, t, n);
        break;
      case Shape::Sphere:
        hit = hitSphere(o, d, s.half.x(), tMin, best.t, t, n);
        break;
      case Shape::Ellipsoid:
        hit = hitEllipsoid(o, d, s.half, tMin, best.t, t, n);
        break;
    }
    if (hit && t < best.t) {
      best.t = t;
      best.normal = s.R_local_world.transpose() * n;
      best.primitive = id;
    }
  }
}

RayHit RayScene::intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tMin,
                           float tMax) const {
  RayHit best;
  best.t = tMax;
  if (nodes_.empty()) return best;
  const Eigen::Vector3f inv = dir.cwiseInverse();
  int stack[2 * kMaxDepth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int index = stack[--top];
    const Node& node = nodes_[index];
    if (!hitAabb(node.lo, node.hi, origin, inv, tMin, best.t)) continue;
    if (node.count > 0) {
      intersectLeaf(node, origin, dir, tMin, best);
      continue;
    }
    // Visit the child on the ray's side of the split first.
    const bool leftFirst = dir[node.axis] >= 0.0f;
    stack[top++] = leftFirst ? node.first : index + 1;
    stack[top++] = leftFirst ? index + 1 : node.first;
  }
  if (!best.hit()) best.t = std::numeric_limits<float>::infinity();
  return best;
}

bool RayScene::inside(const Eigen::Vector3f& point) const {
  for (const Solid& s : solids_) {
    const Eigen::Vector3f q = s.R_local_world * (point - s.origin);
    switch (s.shape) {
      case Shape::Box:
        if ((q.cwiseAbs() - s.half).maxCoeff() <= 0.0f) return true;
        break;
      case Shape::Cylinder:
        if (q.head<2>().norm() <= s.half.x() && std::abs(q.z()) <= s.half.z()) return true;
        break;
      case Shape::Sphere:
        if (q.norm() <= s.half.x()) return true;
        break;
      case Shape::Ellipsoid:
        if (q.cwiseQuotient(s.half).squaredNorm() <= 1.0f) return true;
        break;
    }
  }
  return false;
}

}  // namespace pare::sim
