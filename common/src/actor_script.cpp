#include "cinemesh/common/actor_script.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include <algorithm>
#include <cmath>

namespace cinemesh {

ActorScript::ActorScript(const ActorSpec& spec, double duration)
    : center_height_(spec.height / 2.0), start_(spec.start), start_heading_(spec.start_heading) {
  double t = 0.0;
  Vec2 at = spec.start;
  double heading = spec.start_heading;
  auto walk = [&](const Vec2& to, double speed) {
    const double length = (to - at).norm();
    if (length <= 1e-9) return;
    heading = std::atan2(to.y() - at.y(), to.x() - at.x());
    segments_.push_back({t, t + length / speed, at, to, heading});
    t += length / speed;
    at = to;
  };
  auto stand = [&](double seconds) {
    if (seconds <= 0.0) return;
    segments_.push_back({t, t + seconds, at, at, heading});
    t += seconds;
  };

  if (spec.mode == ActorSpec::Mode::Script) {
    for (const ActorLeg& leg : spec.path) {
      walk(leg.to, leg.speed);
      stand(leg.pause);
    }
    return;
  }

  const ErraticSpec& e = spec.erratic;
  SeededRandom random(e.seed);
  const Vec2 region_center = (e.region_min + e.region_max) / 2.0;
  while (t < duration) {
    const double interval = random.uniform(e.min_interval, e.max_interval);
    const double speed = random.uniform(e.min_speed, e.max_speed);
    // An abrupt turn of 45 to 180 degrees either way; head back inside when the leg would leave.
    double turn = random.uniform(std::numbers::pi / 4.0, std::numbers::pi);
    if (random.uniform(0.0, 1.0) < 0.5) turn = -turn;
    double next_heading = heading + turn;
    Vec2 to = at + speed * interval * Vec2(std::cos(next_heading), std::sin(next_heading));
    const bool outside = (to.array() < e.region_min.array()).any() || (to.array() > e.region_max.array()).any();
    if (outside) {
      const Vec2 inward = region_center - at;
      next_heading = std::atan2(inward.y(), inward.x()) + random.uniform(-0.5, 0.5);
      to = at + speed * interval * Vec2(std::cos(next_heading), std::sin(next_heading));
      to = to.cwiseMax(e.region_min).cwiseMin(e.region_max);
    }
    const double before = t;
    walk(to, speed);
    if (t == before) stand(interval);  // a clamped leg of zero length: stand for the interval
  }
}

double ActorScript::end_time() const { return segments_.empty() ? 0.0 : segments_.back().t1; }

ActorState ActorScript::state_at(double t) const {
  ActorState state;
  if (segments_.empty() || t < segments_.front().t0) {
    state.position = Vec3(start_.x(), start_.y(), center_height_);
    state.heading = start_heading_;
    return state;
  }
  auto segment = std::upper_bound(segments_.begin(), segments_.end(), t,
                                  [](double time, const Segment& s) { return time < s.t1; });
  if (segment == segments_.end()) {
    const Segment& last = segments_.back();
    state.position = Vec3(last.to.x(), last.to.y(), center_height_);
    state.heading = last.heading;
    return state;
  }
  const double span = segment->t1 - segment->t0;
  const double fraction = span > 0.0 ? (t - segment->t0) / span : 1.0;
  const Vec2 p = segment->from + fraction * (segment->to - segment->from);
  const Vec2 v = span > 0.0 ? Vec2((segment->to - segment->from) / span) : Vec2::Zero();
  state.position = Vec3(p.x(), p.y(), center_height_);
  state.velocity = Vec3(v.x(), v.y(), 0.0);
  state.heading = segment->heading;
  return state;
}

}  // namespace cinemesh
