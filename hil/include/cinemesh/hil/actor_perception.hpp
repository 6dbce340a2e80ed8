#pragma once
/// @file
/// The actor as the cameras see her, for a flight that plans on perception instead of
/// the script: the detector on each camera's newest frame, a ray per detection from
/// the camera's pose, a fix (triangulated when two or more cameras see her, else range
/// from her apparent size) folded into the tracker, and forecasts from it. It also
/// keeps the figures against the bench's ground truth: the position error while two
/// or more cameras see her, and the error of the 2 s forecast once its time comes.

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/master/actor_fusion.hpp"
#include "cinemesh/onboard/actor_detector.hpp"

#include <deque>
#include <optional>
#include <vector>

namespace cinemesh::hil {

/// How well perception did (metrics.json).
struct PerceptionFigures {
  double actor_position_rms_m = 0.0;  ///< Estimate vs truth (ground point) while seen by 2+ cameras.
  double forecast_2s_error_m = 0.0;   ///< RMS of the 2 s-ahead forecast vs where she was 2 s later.
  std::uint64_t triangulated = 0;     ///< Fixes from two or more cameras.
  std::uint64_t from_size = 0;        ///< Fixes from one camera's range by size.
  std::uint64_t unseen = 0;           ///< Frame sets in which no camera saw her.
};

class ActorPerception {
 public:
  ActorPerception(CameraModel camera, double actor_height);

  /// The ray from a camera at @p pose through the middle of @p detection.
  ActorRay ray(const CameraPose& pose, const ActorDetection& detection) const;
  /// Every camera's newest frame and pose at @p t: detections, a fix, the tracker.
  void observe(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraPose>& poses);
  bool tracking() const { return tracker_.started(); }
  /// @p count states from @p t every @p step s (body centre, heading); before the first
  /// fix, standing at @p fallback (where the call sheet puts her).
  std::vector<ActorState> forecast(double t, double step, int count, const Vec3& fallback) const;
  /// Scores the estimate at @p t against @p truth (her body centre; counted while the
  /// last frame set had her in two or more cameras) and the forecast made 2 s before.
  void judge(double t, const Vec3& truth);
  PerceptionFigures figures() const;

 private:
  CameraModel camera_;
  double actor_height_;
  ActorDetector detector_;
  ActorTracker tracker_{1.0};  // camera fixes are precise (about 0.1 m): follow her turns quickly
  int last_seen_by_ = 0;
  std::deque<std::pair<double, Vec3>> pending_forecasts_;  // {time it is for, ground point}
  double position_sq_ = 0.0, forecast_sq_ = 0.0;
  std::uint64_t position_n_ = 0, forecast_n_ = 0;
  PerceptionFigures counts_;
};

}  // namespace cinemesh::hil
