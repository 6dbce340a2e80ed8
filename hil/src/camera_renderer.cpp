#include "cinemesh/hil/camera_renderer.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace cinemesh::hil {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's polygon fill
constexpr double kScale = 1 << kShift;
constexpr int kSphereOutline = 64;  // corners of a sphere's outline polygon
constexpr int kCylinderSides = 12;
constexpr double kDrawDistance = 150.0;  // bodies farther than this are not drawn [m]
const cv::Scalar kTrunk{40, 70, 100};

cv::Scalar shade(const cv::Scalar& colour, const Vec3& normal) {
  const Vec3 light = Vec3(0.3, 0.5, 0.8).normalized();
  const double k = 0.55 + 0.45 * std::max(0.0, normal.dot(light));
  return {colour[0] * k, colour[1] * k, colour[2] * k};
}

}  // namespace

namespace {

// Fills a convex polygon given in camera coordinates.
void fill(const CameraModel& model, const std::vector<Vec3>& camera_polygon, const cv::Scalar& colour, cv::Mat& image) {
  std::vector<Vec3> clipped;
  clip_near(camera_polygon, model.near, clipped);
  if (clipped.size() < 3) return;
  std::vector<cv::Point> points;
  points.reserve(clipped.size());
  const double fx = model.fx(), fy = model.fy();
  for (const Vec3& c : clipped) {
    const double u = std::clamp(model.width / 2.0 + fx * c.x() / c.z(), -1e5, 1e5);
    const double v = std::clamp(model.height / 2.0 + fy * c.y() / c.z(), -1e5, 1e5);
    points.emplace_back(static_cast<int>(std::lround(u * kScale)), static_cast<int>(std::lround(v * kScale)));
  }
  cv::fillConvexPoly(image, points, colour, cv::LINE_8, kShift);
}

}  // namespace

PersonPose person_pose(const ActorState& state, double height, double t, int look) {
  PersonPose pose;
  pose.feet = state.position - Vec3(0, 0, height / 2.0);
  pose.heading = state.heading;
  pose.height = height;
  pose.stride_phase = 2.0 * std::numbers::pi * t;
  pose.stride_amplitude = std::clamp(state.velocity.head<2>().norm() / 1.4, 0.0, 1.0);
  pose.look = look;
  return pose;
}

CameraRenderer::Solid CameraRenderer::box_solid(const OrientedBox& box, const cv::Scalar& colour) {
  Solid solid;
  solid.centre = box.center;
  solid.colour = colour;
  const auto corner = [&](double sx, double sy, double sz) {
    return Vec3(box.center + rotate_yaw(Vec3(sx * box.half_size.x(), sy * box.half_size.y(), sz * box.half_size.z()), box.yaw));
  };
  const auto axis = [&](const Vec3& v) { return rotate_yaw(v, box.yaw); };
  // Each face's corners counter-clockwise seen from outside.
  solid.faces.push_back({{corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(1, -1, 1)}, axis(Vec3::UnitX())});
  solid.faces.push_back({{corner(-1, 1, -1), corner(-1, -1, -1), corner(-1, -1, 1), corner(-1, 1, 1)}, axis(-Vec3::UnitX())});
  solid.faces.push_back({{corner(1, 1, -1), corner(-1, 1, -1), corner(-1, 1, 1), corner(1, 1, 1)}, axis(Vec3::UnitY())});
  solid.faces.push_back({{corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1), corner(-1, -1, 1)}, axis(-Vec3::UnitY())});
  solid.faces.push_back({{corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1)}, Vec3::UnitZ()});
  solid.faces.push_back({{corner(-1, 1, -1), corner(1, 1, -1), corner(1, -1, -1), corner(-1, -1, -1)}, -Vec3::UnitZ()});
  return solid;
}

CameraRenderer::Solid CameraRenderer::cylinder_solid(const VerticalCylinder& cylinder, const cv::Scalar& colour) {
  Solid solid;
  solid.centre = cylinder.base + Vec3(0, 0, cylinder.height / 2.0);
  solid.colour = colour;
  std::vector<Vec3> top, bottom;
  for (int k = 0; k < kCylinderSides; ++k) {
    const double a0 = 2.0 * std::numbers::pi * k / kCylinderSides;
    const double a1 = 2.0 * std::numbers::pi * (k + 1) / kCylinderSides;
    const Vec3 p0 = cylinder.base + cylinder.radius * Vec3(std::cos(a0), std::sin(a0), 0.0);
    const Vec3 p1 = cylinder.base + cylinder.radius * Vec3(std::cos(a1), std::sin(a1), 0.0);
    const Vec3 up(0, 0, cylinder.height);
    const double mid = (a0 + a1) / 2.0;
    solid.faces.push_back({{p0, p1, p1 + up, p0 + up}, Vec3(std::cos(mid), std::sin(mid), 0.0)});
    top.emplace_back(p0 + up);
    bottom.insert(bottom.begin(), p0);
  }
  solid.faces.push_back({top, Vec3::UnitZ()});
  solid.faces.push_back({bottom, -Vec3::UnitZ()});
  return solid;
}

CameraRenderer::CameraRenderer(CameraModel model, const std::vector<Obstacle>& obstacles) : model_(model) {
  for (const Obstacle& obstacle : obstacles) {
    const bool tree = obstacle.kind == "tree";
    for (const ConvexPart& part : obstacle.parts) {
      if (const auto* box = std::get_if<OrientedBox>(&part)) {
        world_.push_back(box_solid(*box, palette::kObstacle));
      } else if (const auto* cylinder = std::get_if<VerticalCylinder>(&part)) {
        world_.push_back(cylinder_solid(*cylinder, tree ? kTrunk : palette::kObstacle));
      } else if (const auto* sphere = std::get_if<Sphere>(&part)) {
        Solid solid;
        solid.centre = sphere->center;
        solid.colour = tree || obstacle.occupancy < 1.0 ? palette::kFoliage : palette::kObstacle;
        solid.sphere = *sphere;
        world_.push_back(solid);
      }
    }
  }
}

void CameraRenderer::draw_ground(const CameraFrame& frame, cv::Mat& image) const {
  const Vec3& c = frame.origin;
  constexpr double kExtent = 400.0;
  const std::vector<Vec3> ground{Vec3(c.x() - kExtent, c.y() - kExtent, 0), Vec3(c.x() + kExtent, c.y() - kExtent, 0),
                                 Vec3(c.x() + kExtent, c.y() + kExtent, 0), Vec3(c.x() - kExtent, c.y() + kExtent, 0)};
  std::vector<Vec3> camera_ground;
  camera_ground.reserve(ground.size());
  for (const Vec3& p : ground) camera_ground.push_back(frame.to_camera(p));
  fill(model_, camera_ground, palette::kGround, image);
  // A 5 m grid, so that motion shows in the video.
  constexpr double kSpacing = 5.0;
  constexpr double kReach = 60.0;
  const double fx = model_.fx(), fy = model_.fy();
  const auto line = [&](const Vec3& a, const Vec3& b) {
    Vec3 ca = frame.to_camera(a), cb = frame.to_camera(b);
    if (ca.z() < model_.near && cb.z() < model_.near) return;
    if (ca.z() < model_.near) ca = ca + (model_.near - ca.z()) / (cb.z() - ca.z()) * (cb - ca);
    if (cb.z() < model_.near) cb = cb + (model_.near - cb.z()) / (ca.z() - cb.z()) * (ca - cb);
    const auto pixel = [&](const Vec3& p) {
      return cv::Point(static_cast<int>(std::lround(std::clamp(model_.width / 2.0 + fx * p.x() / p.z(), -1e5, 1e5) * kScale)),
                       static_cast<int>(std::lround(std::clamp(model_.height / 2.0 + fy * p.y() / p.z(), -1e5, 1e5) * kScale)));
    };
    cv::line(image, pixel(ca), pixel(cb), palette::kGrid, 1, cv::LINE_8, kShift);
  };
  const double x0 = std::floor((c.x() - kReach) / kSpacing) * kSpacing;
  const double y0 = std::floor((c.y() - kReach) / kSpacing) * kSpacing;
  for (double x = x0; x <= c.x() + kReach; x += kSpacing) line(Vec3(x, c.y() - kReach, 0), Vec3(x, c.y() + kReach, 0));
  for (double y = y0; y <= c.y() + kReach; y += kSpacing) line(Vec3(c.x() - kReach, y, 0), Vec3(c.x() + kReach, y, 0));
}

void CameraRenderer::draw(const Solid& solid, const CameraFrame& frame, cv::Mat& image) const {
  if (solid.person) {
    draw_person(model_, frame, *solid.person, image);
    return;
  }
  if (solid.sphere) {
    // Its outline: the circle where the lines of sight graze it, filled as a polygon. Off
    // the optical axis a sphere's image is an ellipse, and one beside the camera reaches
    // into view: a circle about its projected centre drew such a crown over the whole image.
    const Vec3 c = frame.to_camera(solid.sphere->center);
    const double d = c.norm();
    const double r = solid.sphere->radius;
    if (d <= r + model_.near) return;  // the camera is inside or right at it
    const Vec3 axis = c / d;
    const Vec3 middle = c * (1.0 - r * r / (d * d));
    const double rim = r * std::sqrt(d * d - r * r) / d;
    const Vec3 side = axis.cross(std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
    const Vec3 up = axis.cross(side);
    std::vector<Vec3> outline;
    outline.reserve(kSphereOutline);
    for (int k = 0; k < kSphereOutline; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / kSphereOutline;
      outline.emplace_back(middle + rim * (std::cos(angle) * side + std::sin(angle) * up));
    }
    fill(model_, outline, shade(solid.colour, Vec3::UnitZ() * 0.6), image);
    return;
  }
  std::vector<Vec3> camera_face;
  for (const Face& face : solid.faces) {
    const Vec3 centre = std::accumulate(face.corners.begin(), face.corners.end(), Vec3(Vec3::Zero())) /
                        static_cast<double>(face.corners.size());
    if (face.normal.dot(centre - frame.origin) >= 0.0) continue;  // a back face
    camera_face.clear();
    for (const Vec3& p : face.corners) camera_face.push_back(frame.to_camera(p));
    fill(model_, camera_face, solid.flat ? solid.colour : shade(solid.colour, face.normal), image);
  }
}

void CameraRenderer::render(const CameraPose& pose, const DynamicScene& scene, cv::Mat& image) const {
  if (image.rows != model_.height || image.cols != model_.width || image.type() != CV_8UC3) {
    image.create(model_.height, model_.width, CV_8UC3);
  }
  image.setTo(palette::kSky);
  const CameraFrame frame(pose);
  draw_ground(frame, image);

  // Painter's order: far bodies first. The static ones are kept; the moving ones are added per frame.
  std::vector<Solid> moving;
  const auto add_person = [&](const PersonPose& person) {
    Solid solid;
    solid.centre = person.feet + Vec3(0, 0, person.height / 2.0);
    solid.person = person;
    moving.push_back(std::move(solid));
  };
  add_person(scene.actor);
  for (const PersonPose& bystander : scene.bystanders) add_person(bystander);
  for (const Vec3& drone : scene.drones) {
    moving.push_back(box_solid(OrientedBox{drone, Vec3(0.18, 0.18, 0.05), 0.0}, palette::kDrone));
    moving.back().flat = true;  // one exact colour: the director measures how much of a frame drones cover
  }
  std::vector<std::pair<double, const Solid*>> order;
  order.reserve(world_.size() + moving.size());
  const auto consider = [&](const Solid& solid) {
    const Vec3 c = frame.to_camera(solid.centre);
    const double distance = c.norm();
    // Behind the camera and not large enough to reach into view: skip.
    if (distance > kDrawDistance || (c.z() < -8.0)) return;
    order.emplace_back(distance, &solid);
  };
  for (const Solid& solid : world_) consider(solid);
  for (const Solid& solid : moving) consider(solid);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [distance, solid] : order) draw(*solid, frame, image);
}

}  // namespace cinemesh::hil
