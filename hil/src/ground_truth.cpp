#include "cinemesh/hil/ground_truth.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>

namespace cinemesh::hil {
namespace {

Vec3 to_vec(const ccd_vec3_t* v) { return {v->v[0], v->v[1], v->v[2]}; }
void from_vec(const Vec3& p, ccd_vec3_t* out) {
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
}

// The point of each body farthest along a direction (GJK's support mapping).
struct Support {
  Vec3 operator()(const OrientedBox& b, const Vec3& d) const {
    const Vec3 local = rotate_yaw(d, -b.yaw);
    const Vec3 corner(std::copysign(b.half_size.x(), local.x()), std::copysign(b.half_size.y(), local.y()),
                      std::copysign(b.half_size.z(), local.z()));
    return b.center + rotate_yaw(corner, b.yaw);
  }
  Vec3 operator()(const VerticalCylinder& c, const Vec3& d) const {
    const double horizontal = std::hypot(d.x(), d.y());
    Vec3 p = c.base;
    if (horizontal > 1e-12) p.head<2>() += c.radius * d.head<2>() / horizontal;
    if (d.z() > 0.0) p.z() += c.height;
    return p;
  }
  Vec3 operator()(const Sphere& s, const Vec3& d) const {
    const double n = d.norm();
    return n > 1e-12 ? Vec3(s.center + s.radius * d / n) : s.center;
  }
  Vec3 operator()(const Segment& s, const Vec3& d) const { return d.dot(s.b - s.a) > 0.0 ? s.b : s.a; }
};

struct Centre {
  Vec3 operator()(const OrientedBox& b) const { return b.center; }
  Vec3 operator()(const VerticalCylinder& c) const { return c.base + Vec3(0, 0, c.height / 2.0); }
  Vec3 operator()(const Sphere& s) const { return s.center; }
  Vec3 operator()(const Segment& s) const { return (s.a + s.b) / 2.0; }
};

void support(const void* object, const ccd_vec3_t* direction, ccd_vec3_t* out) {
  const Vec3 d = to_vec(direction);
  from_vec(std::visit([&](const auto& body) { return Support{}(body, d); }, *static_cast<const Body*>(object)), out);
}

void centre(const void* object, ccd_vec3_t* out) {
  from_vec(std::visit(Centre{}, *static_cast<const Body*>(object)), out);
}

Body as_body(const ConvexPart& part) {
  return std::visit([](const auto& shape) -> Body { return shape; }, part);
}

bool boxes_overlap(const AlignedBox& a, const AlignedBox& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

AlignedBox box_of(const Sphere& ball) {
  return {ball.center - Vec3::Constant(ball.radius), ball.center + Vec3::Constant(ball.radius)};
}

}  // namespace

bool intersects(const Body& first, const Body& second) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = support;
  ccd.support2 = support;
  ccd.center1 = centre;
  ccd.center2 = centre;
  ccd.max_iterations = 100;
  ccd.mpr_tolerance = 1e-6;
  // MPR: robust for touching and deep cases alike.
  return ccdMPRIntersect(&first, &second, &ccd) != 0;
}

GroundTruth::GroundTruth(const std::vector<Obstacle>& obstacles) {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    names_.push_back(obstacles[i].kind + " #" + std::to_string(i));
    for (const ConvexPart& part : obstacles[i].parts) parts_.push_back(Part{part, bounding_box(part), i});
  }
}

GroundTruth::Nearest GroundTruth::nearest_obstacle(const Sphere& ball) const {
  Nearest nearest;
  for (const Part& part : parts_) {
    const Vec3 closest = closest_point(part.shape, ball.center);
    double distance = (closest - ball.center).norm();
    if (distance == 0.0) distance = -ball.radius;  // the centre is inside: deeply overlapping
    distance -= ball.radius;
    if (distance < nearest.distance) nearest = Nearest{distance, names_[part.obstacle]};
  }
  return nearest;
}

std::vector<std::string> GroundTruth::collisions(const Sphere& ball) const {
  std::vector<std::string> hit;
  const AlignedBox box = box_of(ball);
  for (const Part& part : parts_) {
    if (!boxes_overlap(box, part.box) || !intersects(as_body(part.shape), ball)) continue;
    if (std::find(hit.begin(), hit.end(), names_[part.obstacle]) == hit.end()) hit.push_back(names_[part.obstacle]);
  }
  return hit;
}

bool GroundTruth::occluded(const Vec3& camera, const Vec3& target) const {
  const AlignedBox box{camera.cwiseMin(target), camera.cwiseMax(target)};
  const Body segment = Segment{camera, target};
  for (const Part& part : parts_) {
    if (boxes_overlap(box, part.box) && intersects(as_body(part.shape), segment)) return true;
  }
  return false;
}

}  // namespace cinemesh::hil
