#pragma once
/// @file
/// The in-process flight's perception: each camera's person tracker on its newest frame
/// (searching where the fused estimate says she is) and the master's fusion in one
/// place, judged against the bench's ground truth.

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/camera.hpp"
#include "cinemesh/hil/forecast_judge.hpp"
#include "cinemesh/master/actor_fusion.hpp"
#include "cinemesh/onboard/person_tracker.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace cinemesh::hil {

class ActorPerception {
 public:
  /// @p call_sheet: her middle where the scenario says she starts (the cameras look for her
  /// there until the fusion has her).
  ActorPerception(CameraModel camera, double actor_height, const Vec3& call_sheet, DetectorSpec detector = {});

  /// Every camera's newest frame and pose at @p t: sightings, a fix, the tracker.
  void observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses);
  bool tracking() const { return fusion_.tracking(); }
  /// Per camera: her visible share (its tracker's score) when its newest frame showed her,
  /// else nullopt (what onboard/shot_view.hpp takes).
  const std::vector<std::optional<double>>& seen() const { return seen_; }
  /// See ActorFusion::forecast.
  std::vector<ActorState> forecast(double t, double step, int count, const Vec3& fallback) const {
    return fusion_.forecast(t, step, count, fallback);
  }
  /// Scores the estimate at @p t against @p truth (her body centre) and the @p bystanders.
  void judge(double t, const Vec3& truth, const std::vector<Vec3>& bystanders = {});
  PerceptionFigures figures() const;

 private:
  CameraModel camera_;
  double actor_height_;
  Vec3 call_sheet_;
  DetectorSpec detector_;
  std::vector<std::unique_ptr<PersonTracker>> people_;  // one per camera, made as cameras come
  std::vector<std::optional<double>> seen_;
  ActorFusion fusion_;
  ForecastJudge judge_;
};

}  // namespace cinemesh::hil
