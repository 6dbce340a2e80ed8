#pragma once
/// @file
/// Scores a flight's actor estimates against the bench's ground truth (in-process
/// perception, or the master's forecasts over DDS): the position error while two or
/// more cameras see her, and the error of the 2 s forecast once its time comes: its
/// mean (the final displacement error trajectory forecasting reports) and its RMS, which
/// the few forecasts made just before a turn or a stop dominate.

#include "cinemesh/common/actor_ray.hpp"
#include "cinemesh/common/camera.hpp"
#include "cinemesh/common/geometry.hpp"
#include "cinemesh/master/actor_fusion.hpp"
#include "cinemesh/onboard/detection_score.hpp"

#include <opencv2/core/types.hpp>

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

namespace cinemesh::hil {

/// How far ahead the judged forecast looks [s].
inline constexpr double kJudgedForecastAhead = 2.0;

/// An estimate this far from her [m], and nearer a bystander, followed the bystander.
inline constexpr double kFollowedSomeoneElse = 1.0;

/// How well perception did (metrics.json).
struct PerceptionFigures {
  double actor_position_rms_m = 0.0;  ///< Estimate vs truth (ground point) while seen by 2+ cameras.
  double forecast_2s_error_m = 0.0;   ///< Mean distance of the 2 s-ahead forecast from where she was 2 s later.
  double forecast_2s_rms_m = 0.0;     ///< The same distances' RMS.
  std::uint64_t judged = 0;           ///< Estimates scored.
  /// Estimates that followed someone else: nearer a bystander than her, and over
  /// kFollowedSomeoneElse from her.
  std::uint64_t identity_switches = 0;
  FusionCounts fusion;                ///< What the fusion made of the frame sets (in-process only).
};

/// Scores actor estimates against ground truth.
class ForecastJudge {
 public:
  /// At @p t the estimate of her ground point was @p estimate, made while @p seen_by cameras
  /// saw her, with @p ahead the forecast of her ground point at t + kJudgedForecastAhead;
  /// @p truth is where she is at @p t (its height is ignored), @p bystanders where the others are.
  /// Returns whether the estimate followed someone else (an identity switch's frame).
  bool add(double t, const Vec3& estimate, int seen_by, const Vec3& ahead, const Vec3& truth,
           const std::vector<Vec3>& bystanders = {});
  PerceptionFigures figures() const;

 private:
  std::deque<std::pair<double, Vec3>> pending_;  // {time it is for, ground point}
  double position_sq_ = 0.0, forecast_sum_ = 0.0, forecast_sq_ = 0.0;
  std::uint64_t position_n_ = 0, forecast_n_ = 0, judged_ = 0, identity_switches_ = 0;
};

/// A person as the bench draws them: her body's middle and height [m].
struct PersonInScene {
  Vec3 middle = Vec3::Zero();
  double height = 1.7;
};

/// Whom an operator's click at @p click [px] in the image of a camera at @p pose is on: the
/// index into @p people of the one whose box there holds it (the nearest centre if several
/// do), or nullopt.
std::optional<std::size_t> person_clicked(const CameraModel& model, const CameraPose& pose, const std::vector<PersonInScene>& people,
                                          const cv::Point2d& click);

/// A sighting's ray this close to her middle [m] was on her.
inline constexpr double kSightingOnHer = 0.6;

/// Scores each camera's sightings (the onboard detector's, one per frame) against where she
/// is, as detections are scored: true positives the sightings whose ray passes through her,
/// false positives those elsewhere (a bystander, or nothing), false negatives the frames
/// with no sighting while she was in the image and not hidden.
class SightingJudge {
 public:
  /// Camera @p camera's sighting of one frame: @p seen with @p ray, while she had her middle at
  /// @p her_middle and was @p visible (in the frame, not hidden).
  void add(int camera, bool seen, const ActorRay& ray, const Vec3& her_middle, bool visible);
  const std::vector<DetectionScore>& per_camera() const { return counts_; }

 private:
  std::vector<DetectionScore> counts_;
};

}  // namespace cinemesh::hil
