#include "cinemesh/common/obstacles.hpp"

#include <cmath>

namespace cinemesh {
namespace {

struct ContainsVisitor {
  const Vec3& p;

  bool operator()(const OrientedBox& box) const {
    const Vec3 local = rotate_yaw(p - box.center, -box.yaw);
    return (local.cwiseAbs().array() <= box.half_size.array()).all();
  }
  bool operator()(const VerticalCylinder& cylinder) const {
    if (p.z() < cylinder.base.z() || p.z() > cylinder.base.z() + cylinder.height) return false;
    const double dx = p.x() - cylinder.base.x();
    const double dy = p.y() - cylinder.base.y();
    return dx * dx + dy * dy <= cylinder.radius * cylinder.radius;
  }
  bool operator()(const Sphere& sphere) const {
    return (p - sphere.center).squaredNorm() <= sphere.radius * sphere.radius;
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

bool contains(const ConvexPart& part, const Vec3& p) { return std::visit(ContainsVisitor{p}, part); }

AlignedBox bounding_box(const ConvexPart& part) { return std::visit(BoundsVisitor{}, part); }

}  // namespace cinemesh
