#include "cinemesh/common/camera.hpp"

#include <cmath>

namespace cinemesh {

double CameraModel::fx() const { return width / 2.0 / std::tan(horizontal_fov / 2.0); }
double CameraModel::fy() const { return height / 2.0 / std::tan(vertical_fov / 2.0); }

CameraFrame::CameraFrame(const CameraPose& pose) : origin(pose.position) {
  const double heading = pose.yaw - pose.pan;  // pan right turns clockwise
  forward = Vec3(std::cos(pose.tilt) * std::cos(heading), std::cos(pose.tilt) * std::sin(heading), std::sin(pose.tilt));
  right = Vec3(std::sin(heading), -std::cos(heading), 0.0);
  down = forward.cross(right);
}

Vec3 CameraFrame::to_camera(const Vec3& world) const {
  const Vec3 d = world - origin;
  return {d.dot(right), d.dot(down), d.dot(forward)};
}

std::optional<cv::Point2d> project(const CameraModel& model, const CameraPose& pose, const Vec3& world) {
  const Vec3 c = CameraFrame(pose).to_camera(world);
  if (c.z() < model.near) return std::nullopt;
  return cv::Point2d(model.width / 2.0 + model.fx() * c.x() / c.z(), model.height / 2.0 + model.fy() * c.y() / c.z());
}

CameraPose aimed_at(const Vec3& position, const Vec3& target) {
  const Vec3 to = target - position;
  return CameraPose{position, std::atan2(to.y(), to.x()), std::atan2(to.z(), std::hypot(to.x(), to.y())), 0.0};
}

bool in_view(const CameraModel& model, const CameraPose& pose, const Vec3& world) {
  const auto pixel = project(model, pose, world);
  return pixel && pixel->x >= 0.0 && pixel->x < model.width && pixel->y >= 0.0 && pixel->y < model.height;
}

ActorRay ray_through(const CameraModel& model, const CameraPose& pose, const cv::Rect2d& box) {
  const CameraFrame frame(pose);
  const double cx = model.width / 2.0, cy = model.height / 2.0, fx = model.fx(), fy = model.fy();
  const double u = box.x + box.width / 2.0, v = box.y + box.height / 2.0;
  const Vec3 direction = frame.forward + (u - cx) / fx * frame.right + (v - cy) / fy * frame.down;
  const double top = std::atan((box.y - cy) / fy);
  const double bottom = std::atan((box.y + box.height - cy) / fy);
  return ActorRay{pose.position, direction, bottom - top};
}

void clip_near(const std::vector<Vec3>& polygon, double near, std::vector<Vec3>& out) {
  out.clear();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    const bool a_in = a.z() >= near;
    const bool b_in = b.z() >= near;
    if (a_in) out.push_back(a);
    if (a_in != b_in) out.emplace_back(a + (near - a.z()) / (b.z() - a.z()) * (b - a));
  }
}

}  // namespace cinemesh
