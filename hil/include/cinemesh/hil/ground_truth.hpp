#pragma once
/// @file
/// The bench's judge: exact collision and occlusion checks with libccd (GJK on
/// support functions of the convex parts), and exact distances from the parts'
/// closest points. Drones are spheres, the actor an upright cylinder.

#include "cinemesh/common/obstacles.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cinemesh::hil {

/// A line segment (a camera's line of sight).
struct Segment {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
};

/// Any convex body libccd is asked about.
using Body = std::variant<OrientedBox, VerticalCylinder, Sphere, Segment>;

/// Whether two convex bodies intersect (libccd GJK).
bool intersects(const Body& first, const Body& second);

/// Static obstacles, with a broad phase of bounding boxes.
class GroundTruth {
 public:
  explicit GroundTruth(const std::vector<Obstacle>& obstacles);

  /// The nearest obstacle to a sphere's surface (a drone): distance (negative when they overlap,
  /// as deep as the closest point says) and which obstacle ("tree #3").
  struct Nearest {
    double distance = 1e9;
    std::string obstacle;
  };
  Nearest nearest_obstacle(const Sphere& ball) const;

  /// The obstacles the sphere intersects (libccd), by name.
  std::vector<std::string> collisions(const Sphere& ball) const;

  /// Whether a fully occupied obstacle crosses the segment from @p camera to @p target
  /// (foliage with occupancy < 1 counts as occluding too: it hides the actor).
  bool occluded(const Vec3& camera, const Vec3& target) const;

  std::size_t part_count() const { return parts_.size(); }

 private:
  struct Part {
    ConvexPart shape;
    AlignedBox box;
    std::size_t obstacle = 0;
  };
  std::vector<Part> parts_;
  std::vector<std::string> names_;
};

}  // namespace cinemesh::hil
