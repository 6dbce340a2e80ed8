#include "cinemesh/hil/actor_perception.hpp"

#include <cmath>
#include <utility>

namespace cinemesh::hil {
ActorPerception::ActorPerception(CameraModel camera, double actor_height, const Vec3& call_sheet, DetectorSpec detector)
    : camera_(camera), actor_height_(actor_height), call_sheet_(call_sheet), detector_(std::move(detector)), fusion_(actor_height) {}

void ActorPerception::observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses) {
  std::vector<ActorRay> rays;
  const Vec3 middle = fusion_.tracking() ? fusion_.tracker().estimate(t).position : call_sheet_;
  for (std::size_t i = 0; i < frames.size() && i < poses.size(); ++i) {
    if (frames[i].empty()) continue;
    while (people_.size() <= i) people_.push_back(std::make_unique<PersonTracker>(detector_));
    seen_.resize(people_.size());
    people_[i]->update(frames[i], expected_person_box(camera_, poses[i], middle, actor_height_));
    std::optional<ActorRay> sighting = actor_ray(*people_[i], camera_, poses[i]);
    if (sighting) sighting->camera = static_cast<int>(i);
    const std::optional<TrackedPerson> she = people_[i]->target();
    seen_[i] = sighting && she ? std::optional<double>(she->score) : std::nullopt;
    if (sighting) rays.push_back(*sighting);
  }
  fusion_.add(t, rays);
}

void ActorPerception::judge(double t, const Vec3& truth, const std::vector<Vec3>& bystanders) {
  if (!fusion_.tracking()) return;
  const ActorTracker& tracker = fusion_.tracker();
  judge_.add(t, tracker.estimate(t).position, fusion_.seen_by(), tracker.forecast(t, kJudgedForecastAhead, 2)[1], truth, bystanders);
}

PerceptionFigures ActorPerception::figures() const {
  PerceptionFigures f = judge_.figures();
  f.fusion = fusion_.counts();
  return f;
}

}  // namespace cinemesh::hil
