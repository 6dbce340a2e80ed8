#include "cinemesh/hil/actor_perception.hpp"

#include <cmath>

namespace cinemesh::hil {
namespace {

/// Detections less sure than this are not used for a fix.
constexpr double kMinConfidence = 0.2;
/// A triangulated fix's standard deviation [m]; a fix from size grows with the range.
constexpr double kTriangulatedSigma = 0.1;
constexpr double kSizeSigmaPerMetre = 0.05;
constexpr double kForecastAhead = 2.0;  // [s]

Vec3 ground(const Vec3& p) { return Vec3(p.x(), p.y(), 0.0); }

}  // namespace

ActorPerception::ActorPerception(CameraModel camera, double actor_height) : camera_(camera), actor_height_(actor_height) {}

ActorRay ActorPerception::ray(const CameraPose& pose, const ActorDetection& detection) const {
  const CameraFrame frame(pose);
  const double cx = camera_.width / 2.0, cy = camera_.height / 2.0, fx = camera_.fx(), fy = camera_.fy();
  const Vec3 direction = frame.forward + (detection.center.x - cx) / fx * frame.right + (detection.center.y - cy) / fy * frame.down;
  const double top = std::atan((detection.box.y - cy) / fy);
  const double bottom = std::atan((detection.box.y + detection.box.height - cy) / fy);
  return ActorRay{pose.position, direction, bottom - top};
}

void ActorPerception::observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses) {
  std::vector<ActorRay> rays;
  for (std::size_t i = 0; i < frames.size() && i < poses.size(); ++i) {
    if (frames[i].empty()) continue;
    const std::optional<ActorDetection> found = detector_.detect(frames[i]);
    if (found && found->confidence >= kMinConfidence) rays.push_back(ray(poses[i], *found));
  }
  last_seen_by_ = static_cast<int>(rays.size());
  if (const std::optional<Vec3> fix = triangulate(rays)) {
    tracker_.update(*fix, kTriangulatedSigma, t);
    ++counts_.triangulated;
  } else if (rays.size() == 1) {
    if (const std::optional<Vec3> sized = range_from_size(rays.front(), actor_height_)) {
      tracker_.update(*sized, kSizeSigmaPerMetre * (*sized - rays.front().origin).norm() + kTriangulatedSigma, t);
      ++counts_.from_size;
    }
  } else if (rays.empty()) {
    ++counts_.unseen;
  }
}

std::vector<ActorState> ActorPerception::forecast(double t, double step, int count, const Vec3& fallback) const {
  std::vector<ActorState> states;
  if (!tracker_.started()) {
    states.assign(static_cast<std::size_t>(std::max(count, 0)), ActorState{fallback, Vec3::Zero(), 0.0});
    return states;
  }
  const ActorEstimate now = tracker_.estimate(t);
  for (const Vec3& p : tracker_.forecast(t, step, count)) {
    states.push_back(ActorState{p + Vec3(0.0, 0.0, actor_height_ / 2.0), now.velocity, now.heading});
  }
  return states;
}

void ActorPerception::judge(double t, const Vec3& truth) {
  if (!tracker_.started()) return;
  if (last_seen_by_ >= 2) {
    position_sq_ += (tracker_.estimate(t).position - ground(truth)).squaredNorm();
    ++position_n_;
  }
  while (!pending_forecasts_.empty() && pending_forecasts_.front().first <= t + 1e-6) {
    forecast_sq_ += (pending_forecasts_.front().second - ground(truth)).squaredNorm();
    ++forecast_n_;
    pending_forecasts_.pop_front();
  }
  pending_forecasts_.emplace_back(t + kForecastAhead, tracker_.forecast(t, kForecastAhead, 2)[1]);
}

PerceptionFigures ActorPerception::figures() const {
  PerceptionFigures f = counts_;
  f.actor_position_rms_m = position_n_ == 0 ? 0.0 : std::sqrt(position_sq_ / static_cast<double>(position_n_));
  f.forecast_2s_error_m = forecast_n_ == 0 ? 0.0 : std::sqrt(forecast_sq_ / static_cast<double>(forecast_n_));
  return f;
}

}  // namespace cinemesh::hil
