#include "cinemesh/hil/actor_perception.hpp"

#include <cmath>

namespace cinemesh::hil {
ActorPerception::ActorPerception(CameraModel camera, double actor_height) : camera_(camera), fusion_(actor_height) {}

void ActorPerception::observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses) {
  std::vector<ActorRay> rays;
  for (std::size_t i = 0; i < frames.size() && i < poses.size(); ++i) {
    if (frames[i].empty()) continue;
    if (const auto sighting = sight_actor(detector_, camera_, poses[i], frames[i])) rays.push_back(*sighting);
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
