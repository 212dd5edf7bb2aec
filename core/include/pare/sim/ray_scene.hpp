#pragma once
/// @file ray_scene.hpp
/// @brief Analytic solids (oriented boxes, cylinders, spheres, ellipsoids) and a BVH ray caster
/// over them:
///        the geometry the scan simulator renders depth images from.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <vector>

namespace pare::sim {

enum class Shape : unsigned char {
  Box,        ///< local |x| <= h.x, |y| <= h.y, |z| <= h.z
  Cylinder,   ///< local x² + y² <= h.x², |z| <= h.z (axis = local z)
  Sphere,     ///< local |p| <= h.x
  Ellipsoid,  ///< local (x/h.x)² + (y/h.y)² + (z/h.z)² <= 1
};

/// @brief One solid of a scene. The world units are metres, world z points up.
struct Primitive {
  Shape shape = Shape::Box;
  Eigen::Isometry3f T_world_local = Eigen::Isometry3f::Identity();
  Eigen::Vector3f halfExtents = Eigen::Vector3f::Constant(0.5f);  ///< [m] see Shape
  float dropout = 0.0f;  ///< probability that a depth sensor gets no return from this surface
                         ///< (dark or specular material)
};

/// @brief Axis-aligned box of @p size [m] centred at @p center, turned by @p yaw [rad] about z.
[[nodiscard]] Primitive makeBox(const Eigen::Vector3f& center, const Eigen::Vector3f& size,
                                float yaw = 0.0f);
/// @brief Upright cylinder standing on z = @p base.z(), axis through @p base.
[[nodiscard]] Primitive makeCylinder(const Eigen::Vector3f& base, float radius, float height);
/// @brief Sphere.
[[nodiscard]] Primitive makeSphere(const Eigen::Vector3f& center, float radius);
/// @brief Ellipsoid with semi-axes @p halfAxes [m] centred at @p center, turned by @p yaw [rad]
///        about z (cushions, pillows, duvets, bags: soft rounded shapes).
[[nodiscard]] Primitive makeEllipsoid(const Eigen::Vector3f& center,
                                      const Eigen::Vector3f& halfAxes, float yaw = 0.0f);
/// @brief @p p moved by @p T (T_world_local := T * T_world_local).
[[nodiscard]] Primitive placed(const Primitive& p, const Eigen::Isometry3f& T);

/// @brief Nearest intersection of a ray with a scene.
struct RayHit {
  float t = std::numeric_limits<float>::infinity();  ///< [m] distance along the unit direction
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit outward world normal at the hit
  int primitive = -1;  ///< index into RayScene::primitives(), -1 = miss
  [[nodiscard]] bool hit() const noexcept { return primitive >= 0; }
};

/// @brief Immutable set of primitives with a bounding-volume hierarchy (median split, built once).
/// @note intersect() is const and thread-safe. Hits from inside a solid are ignored (a ray
///       starting inside a box sees nothing of that box).
class RayScene {
public:
  RayScene() = default;
  explicit RayScene(std::vector<Primitive> primitives);

  [[nodiscard]] const std::vector<Primitive>& primitives() const noexcept { return primitives_; }
  /// @brief Nearest hit along origin + t * dir with t in (tMin, tMax); @p dir must be unit length.
  [[nodiscard]] RayHit intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                 float tMin = 1e-4f,
                                 float tMax = std::numeric_limits<float>::infinity()) const;
  /// @brief True when @p point lies inside (or on) any primitive.
  [[nodiscard]] bool inside(const Eigen::Vector3f& point) const;

private:
  struct Solid {  // a primitive prepared for intersection
    Eigen::Matrix3f R_local_world;
    Eigen::Vector3f origin;  // world position of the local origin
    Eigen::Vector3f half;
    Shape shape;
  };
  struct Node {
    Eigen::Vector3f lo, hi;
    int first = 0;  // leaf: first index into order_; inner: right child (left = own index + 1)
    int count = 0;  // leaf: number of primitives; inner: 0
    int axis = 0;   // inner: split axis
  };
  int build(int begin, int end, const std::vector<Eigen::AlignedBox3f>& boxes, int depth);
  void intersectLeaf(const Node& node, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                     float tMin, RayHit& best) const;

  std::vector<Primitive> primitives_;
  std::vector<Solid> solids_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

/// @brief World-space bounding box of a primitive.
[[nodiscard]] Eigen::AlignedBox3f primitiveBounds(const Primitive& p);

}  // namespace pare::sim
