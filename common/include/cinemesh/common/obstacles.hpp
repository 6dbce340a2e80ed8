#pragma once
/// @file
/// Static obstacles of a scenario, as unions of convex parts.
///
/// Every obstacle kind of the scenario format (box, cylinder, tree, wall) is stored
/// as one or more convex parts, so that rasterization here and exact collision
/// checks in the HIL bench (libccd support functions) need to know only three shapes.

#include "cinemesh/common/geometry.hpp"

#include <string>
#include <variant>
#include <vector>

namespace cinemesh {

/// Box with its own yaw about the vertical axis.
struct OrientedBox {
  Vec3 center = Vec3::Zero();    ///< Centre of the box [m].
  Vec3 half_size = Vec3::Zero(); ///< Half extents along the box's own axes [m].
  double yaw = 0.0;              ///< Rotation about z [rad].
};

/// Upright cylinder standing on z = base.z().
struct VerticalCylinder {
  Vec3 base = Vec3::Zero();  ///< Centre of the bottom face [m].
  double radius = 0.0;       ///< [m]
  double height = 0.0;       ///< [m]
};

/// Sphere, e.g. a tree crown.
struct Sphere {
  Vec3 center = Vec3::Zero();  ///< [m]
  double radius = 0.0;         ///< [m]
};

/// One convex piece of an obstacle.
using ConvexPart = std::variant<OrientedBox, VerticalCylinder, Sphere>;

/// The point of @p part nearest to @p p (@p p itself when inside).
Vec3 closest_point(const ConvexPart& part, const Vec3& p);

/// Smallest axis-aligned box enclosing @p part.
AlignedBox bounding_box(const ConvexPart& part);

/// A static obstacle: a union of convex parts sharing one occupancy probability.
struct Obstacle {
  std::string kind;                ///< Scenario kind it came from: box, cylinder, tree or wall.
  std::vector<ConvexPart> parts;   ///< The convex pieces.
  double occupancy = 1.0;          ///< Probability in (0, 1] that the inside is occupied (foliage < 1).
};

}  // namespace cinemesh
