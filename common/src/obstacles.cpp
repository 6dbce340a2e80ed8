#include "cinemesh/common/obstacles.hpp"

#include <algorithm>
#include <cmath>

namespace cinemesh {
namespace {

struct ClosestPointVisitor {
  const Vec3& p;

  Vec3 operator()(const OrientedBox& box) const {
    const Vec3 local = rotate_yaw(p - box.center, -box.yaw);
    const Vec3 clamped = local.cwiseMax(-box.half_size).cwiseMin(box.half_size);
    return box.center + rotate_yaw(clamped, box.yaw);
  }
  Vec3 operator()(const VerticalCylinder& cylinder) const {
    Vec3 q = p;
    q.z() = std::clamp(p.z(), cylinder.base.z(), cylinder.base.z() + cylinder.height);
    const Vec2 radial(p.x() - cylinder.base.x(), p.y() - cylinder.base.y());
    const double r = radial.norm();
    if (r > cylinder.radius) {
      q.x() = cylinder.base.x() + radial.x() * cylinder.radius / r;
      q.y() = cylinder.base.y() + radial.y() * cylinder.radius / r;
    }
    return q;
  }
  Vec3 operator()(const Sphere& sphere) const {
    const Vec3 offset = p - sphere.center;
    const double r = offset.norm();
    return r <= sphere.radius ? p : Vec3(sphere.center + offset * (sphere.radius / r));
  }
};

struct BoundsVisitor {
  AlignedBox operator()(const OrientedBox& box) const {
    const double c = std::abs(std::cos(box.yaw));
    const double s = std::abs(std::sin(box.yaw));
    const Vec3 extent(c * box.half_size.x() + s * box.half_size.y(),
                      s * box.half_size.x() + c * box.half_size.y(), box.half_size.z());
    return {box.center - extent, box.center + extent};
  }
  AlignedBox operator()(const VerticalCylinder& cylinder) const {
    const Vec3 r(cylinder.radius, cylinder.radius, 0.0);
    return {cylinder.base - r, cylinder.base + r + Vec3(0.0, 0.0, cylinder.height)};
  }
  AlignedBox operator()(const Sphere& sphere) const {
    const Vec3 r = Vec3::Constant(sphere.radius);
    return {sphere.center - r, sphere.center + r};
  }
};

}  // namespace

Vec3 closest_point(const ConvexPart& part, const Vec3& p) { return std::visit(ClosestPointVisitor{p}, part); }

AlignedBox bounding_box(const ConvexPart& part) { return std::visit(BoundsVisitor{}, part); }

}  // namespace cinemesh
