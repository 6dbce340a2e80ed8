#include "cinemesh/master/director.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace cinemesh {

double shot_quality(double actor_visible, double other_drones, double prior_cost) {
  const auto unit = [](double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0; };
  // Another drone in the shot spoils it: even a speck costs 70 % of the score, and a
  // big one more (one covering 1.5 % of the frame, a Bebop 1.5 m away, leaves 7.5 %).
  // The prior only halves it at worst: a visible actor comes first.
  const double share = unit(other_drones);
  const double clear = (share > 0.0 ? 0.3 : 1.0) / (1.0 + 200.0 * share);
  return unit(actor_visible) * clear * (1.0 - 0.5 * unit(prior_cost));
}

const char* to_string(CutReason reason) {
  switch (reason) {
    case CutReason::None: return "first";
    case CutReason::LostActor: return "lost-actor";
    case CutReason::Degraded: return "degraded";
    case CutReason::Better: return "better";
    case CutReason::LongestShot: return "longest-shot";
    case CutReason::Pinned: return "pinned";
    case CutReason::End: return "end";
    case CutReason::DroneInShot: return "drone-in-shot";
  }
  return "?";
}

ShotAngle shot_angle_from(double cosine) {
  constexpr double kFront = 0.70710678118654752;  // cos 45 deg
  return cosine >= kFront ? ShotAngle::Front : cosine <= -kFront ? ShotAngle::Back : ShotAngle::Side;
}

ShotType shot_type_of(double vertical_fov, const Vec3& camera, const Vec3& actor_middle, double actor_height,
                      std::optional<double> heading) {
  const Vec3 to_camera = camera - actor_middle;
  const double distance = std::max(to_camera.norm(), 1e-6), across = to_camera.head<2>().norm();
  const double frame_share = actor_height / (2.0 * distance * std::tan(vertical_fov / 2.0));
  ShotType type;
  type.distance = frame_share >= 0.5 ? ShotDistance::Close : frame_share >= 0.25 ? ShotDistance::Medium : ShotDistance::Wide;
  constexpr double kHigh = std::numbers::pi / 4.0;
  if (std::atan2(to_camera.z(), across) >= kHigh) {
    type.angle = ShotAngle::High;
  } else if (heading && across > 1e-6) {
    type.angle = shot_angle_from((std::cos(*heading) * to_camera.x() + std::sin(*heading) * to_camera.y()) / across);
  } else {
    type.angle = ShotAngle::Side;
  }
  return type;
}

std::optional<ShotType> shot_type(int code) {
  if (code < 0 || code >= kShotTypeCount) return std::nullopt;
  return ShotType{static_cast<ShotDistance>(code / 4), static_cast<ShotAngle>(code % 4)};
}

std::string to_string(ShotType type) {
  static constexpr const char* kDistances[] = {"close", "medium", "wide"};
  static constexpr const char* kAngles[] = {"front", "side", "back", "high"};
  return std::string(kDistances[static_cast<int>(type.distance)]) + "-" + kAngles[static_cast<int>(type.angle)];
}

std::optional<CutReason> cut_reason(int value) {
  if (value < static_cast<int>(CutReason::None) || value > static_cast<int>(CutReason::DroneInShot)) return std::nullopt;
  return static_cast<CutReason>(value);
}

Director::Director(DirectorConfig config) : config_(config) {
  if (!(config_.min_shot_s > 0.0 && config_.min_shot_s <= config_.max_shot_s) || !(config_.decay_s > 0.0) ||
      !(config_.recovery_s > 0.0) || !(config_.clearly_better >= 0.0) || !(config_.degraded >= 0.0 && config_.degraded <= 1.0) ||
      !(config_.new_type >= 0.0) || !(config_.new_type_window_s >= 0.0)) {
    throw std::invalid_argument(
        "Director: 0 < min_shot_s <= max_shot_s, positive time constants, clearly_better >= 0, degraded in [0, 1] and "
        "new_type, new_type_window_s >= 0 expected");
  }
}

double Director::weighted(const CameraView& view) const {
  // A shot a drone will fly into is worth a quarter: a clear camera that sees her half as
  // well still wins, and a spoilt one is still better than none.
  constexpr double kSoonSpoilt = 0.25;
  const auto k = static_cast<std::size_t>(view.camera);
  const double spoilt = view.clear_ahead_s + 1e-9 >= config_.min_shot_s ? 1.0 : kSoonSpoilt;
  return view.quality * spoilt * (k < multiplier_.size() ? multiplier_[k] : 1.0);
}

double Director::preference(const CameraView& view) const {
  return weighted(view) * (brings_new_type(view) ? 1.0 + config_.new_type : 1.0);
}

bool Director::brings_new_type(const CameraView& view) const {
  if (!view.type || !live_ || view.camera == *live_ || view.type == shot_type_) return false;
  for (auto shot = cuts_.rbegin(); shot != cuts_.rend() && shot->end_s > last_t_ - config_.new_type_window_s; ++shot) {
    if (shot->type == view.type) return false;
  }
  return true;
}

void Director::cut_to(double t, const CameraView& view, CutReason why) {
  new_cut_ = CutEvent{t, view.camera, view.quality, view.type, CutReason::None, 0.0, false};
  if (live_) {
    cuts_.push_back({shot_start_, t, *live_, quality_samples_ > 0 ? quality_sum_ / quality_samples_ : 0.0, why,
                     live_pinned_, shot_type_});
    new_cut_->ended_by = why;
    new_cut_->ended_score = cuts_.back().score;
    new_cut_->ended_pinned = live_pinned_;
  }
  live_ = view.camera;
  live_pinned_ = pinned_ == view.camera;
  shot_start_ = t;
  quality_sum_ = 0.0;
  quality_samples_ = 0;
  shot_best_ = 0.0;
  shot_type_ = view.type;
}

std::optional<int> Director::update(double t, const std::vector<CameraView>& views) {
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  for (const CameraView& v : views) {
    if (v.camera < 0) throw std::invalid_argument("Director: a camera id below 0");
    if (static_cast<std::size_t>(v.camera) >= multiplier_.size()) multiplier_.resize(static_cast<std::size_t>(v.camera) + 1, 1.0);
  }
  // The live camera's weight decays; the others' recover towards 1.
  for (std::size_t k = 0; k < multiplier_.size(); ++k) {
    double& m = multiplier_[k];
    m = live_ && static_cast<std::size_t>(*live_) == k ? m * std::exp(-dt / config_.decay_s)
                                                         : 1.0 - (1.0 - m) * std::exp(-dt / config_.recovery_s);
  }
  // Whether to cut goes by the weights; whom to cut to prefers a new shot type too.
  const CameraView* live = nullptr;
  const CameraView* best_other = nullptr;
  const CameraView* best_clear = nullptr;  // the best other camera with no drone in its frame now
  double strongest_other = 0.0, best_preference = 0.0, best_clear_preference = 0.0;
  for (const CameraView& v : views) {
    if (live_ && v.camera == *live_) {
      live = &v;
    } else if (v.sees_actor) {
      strongest_other = std::max(strongest_other, weighted(v));
      const double preferred = preference(v);
      if (best_other == nullptr || preferred > best_preference) {
        best_other = &v;
        best_preference = preferred;
      }
      if (v.clear_ahead_s > 0.0 && (best_clear == nullptr || preferred > best_clear_preference)) {
        best_clear = &v;
        best_clear_preference = preferred;
      }
    }
  }
  const double shot = t - shot_start_;
  if (pinned_) {
    const auto pinned = std::find_if(views.begin(), views.end(), [&](const CameraView& v) { return v.camera == *pinned_; });
    if (pinned != views.end()) {
      if (live_ != *pinned_) cut_to(t, *pinned, CutReason::Pinned);
      live_pinned_ = true;
      sample_live(views);
      return live_;
    }
  }
  if (!live_) {
    // The film opens on a shot with no drone in it, if one comes soon.
    if (best_other != nullptr && !first_seen_) first_seen_ = t;
    const CameraView* opening = best_clear != nullptr                                      ? best_clear
                                : first_seen_ && t - *first_seen_ + 1e-9 >= kOpeningWaitS ? best_other
                                                                                          : nullptr;
    if (opening != nullptr) cut_to(t, *opening, CutReason::None);
  } else if (live == nullptr || !live->sees_actor) {
    if (best_other != nullptr) cut_to(t, *best_other, CutReason::LostActor);  // cut now, however short the shot
  } else if (live->clear_ahead_s <= 0.0 && best_clear != nullptr) {
    cut_to(t, *best_clear, CutReason::DroneInShot);  // at once too: a drone in the film spoils it
  } else if (best_other != nullptr && shot + 1e-9 >= config_.max_shot_s) {
    cut_to(t, *best_other, CutReason::LongestShot);
  } else if (best_other != nullptr && shot + 1e-9 >= config_.min_shot_s) {
    const double other = strongest_other, now = weighted(*live);
    if (live->quality < config_.degraded * std::max(shot_best_, live->quality) && other > now) {
      cut_to(t, *best_other, CutReason::Degraded);
    } else if (other > (1.0 + config_.clearly_better) * now) {
      cut_to(t, *best_other, CutReason::Better);
    }
  }
  sample_live(views);
  return live_;
}

void Director::sample_live(const std::vector<CameraView>& views) {
  for (const CameraView& v : views) {
    if (live_ && v.camera == *live_) {
      quality_sum_ += v.quality;
      ++quality_samples_;
      shot_best_ = std::max(shot_best_, v.quality);
    }
  }
}

std::vector<Cut> Director::finish(double t) {
  if (live_) {
    cuts_.push_back({shot_start_, t, *live_, quality_samples_ > 0 ? quality_sum_ / quality_samples_ : 0.0, CutReason::End,
                     live_pinned_, shot_type_});
    new_cut_ = CutEvent{t, std::nullopt, 0.0, std::nullopt, CutReason::End, cuts_.back().score, live_pinned_};
    live_.reset();
  }
  return cuts_;
}

std::optional<CutEvent> Director::take_cut() { return std::exchange(new_cut_, std::nullopt); }

}  // namespace cinemesh
