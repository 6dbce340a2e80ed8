#include "cinemesh/hil/actor_perception.hpp"

#include <cmath>

namespace cinemesh::hil {
namespace {

Vec3 ground(const Vec3& p) { return Vec3(p.x(), p.y(), 0.0); }

}  // namespace

void ForecastJudge::add(double t, const Vec3& estimate, int seen_by, const Vec3& ahead, const Vec3& truth) {
  ++judged_;
  if (seen_by >= 2) {
    position_sq_ += (ground(estimate) - ground(truth)).squaredNorm();
    ++position_n_;
  }
  while (!pending_.empty() && pending_.front().first <= t + 1e-6) {
    forecast_sq_ += (pending_.front().second - ground(truth)).squaredNorm();
    ++forecast_n_;
    pending_.pop_front();
  }
  pending_.emplace_back(t + kJudgedForecastAhead, ground(ahead));
}

PerceptionFigures ForecastJudge::figures() const {
  PerceptionFigures f;
  f.actor_position_rms_m = position_n_ == 0 ? 0.0 : std::sqrt(position_sq_ / static_cast<double>(position_n_));
  f.forecast_2s_error_m = forecast_n_ == 0 ? 0.0 : std::sqrt(forecast_sq_ / static_cast<double>(forecast_n_));
  f.judged = judged_;
  return f;
}

ActorPerception::ActorPerception(CameraModel camera, double actor_height) : camera_(camera), fusion_(actor_height) {}

void ActorPerception::observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses) {
  std::vector<ActorRay> rays;
  for (std::size_t i = 0; i < frames.size() && i < poses.size(); ++i) {
    if (frames[i].empty()) continue;
    if (const auto sighting = sight_actor(detector_, camera_, poses[i], frames[i])) rays.push_back(sighting->ray);
  }
  fusion_.add(t, rays);
}

void ActorPerception::judge(double t, const Vec3& truth) {
  if (!fusion_.tracking()) return;
  const ActorTracker& tracker = fusion_.tracker();
  judge_.add(t, tracker.estimate(t).position, fusion_.seen_by(), tracker.forecast(t, kJudgedForecastAhead, 2)[1], truth);
}

PerceptionFigures ActorPerception::figures() const {
  PerceptionFigures f = judge_.figures();
  f.fusion = fusion_.counts();
  return f;
}

}  // namespace cinemesh::hil
