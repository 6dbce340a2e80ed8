#pragma once
/// @file
/// The in-process flight's perception: the onboard sighting on each camera's newest
/// frame and the master's fusion in one place, judged against the bench's ground truth.

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/camera.hpp"
#include "cinemesh/hil/forecast_judge.hpp"
#include "cinemesh/master/actor_fusion.hpp"
#include "cinemesh/onboard/actor_detector.hpp"

#include <optional>
#include <vector>

namespace cinemesh::hil {

class ActorPerception {
 public:
  ActorPerception(CameraModel camera, double actor_height);

  /// Every camera's newest frame and pose at @p t: sightings, a fix, the tracker.
  void observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses);
  bool tracking() const { return fusion_.tracking(); }
  /// See ActorFusion::forecast.
  std::vector<ActorState> forecast(double t, double step, int count, const Vec3& fallback) const {
    return fusion_.forecast(t, step, count, fallback);
  }
  /// Scores the estimate at @p t against @p truth (her body centre).
  void judge(double t, const Vec3& truth);
  PerceptionFigures figures() const;

 private:
  CameraModel camera_;
  ActorDetector detector_;
  ActorFusion fusion_;
  ForecastJudge judge_;
};

}  // namespace cinemesh::hil
