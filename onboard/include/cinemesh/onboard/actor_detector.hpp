#pragma once
/// @file
/// Finds the actor in a camera frame (OpenCV): the pixels of the actor's colour,
/// grouped into connected blobs; the largest blob and the pieces of the same
/// silhouette around it (an obstacle or a drone in front of the actor splits it)
/// make the detection. Silent (nullopt) when too few pixels show the actor.

#include "cinemesh/common/camera.hpp"

#include <opencv2/core.hpp>

#include <optional>

namespace cinemesh {

/// What the detector looks for.
struct DetectorConfig {
  cv::Scalar actor_bgr{40, 40, 230};  ///< The actor's colour (the bench renders it in a colour nothing else has).
  int tolerance = 30;                 ///< Per channel, around actor_bgr.
  int min_pixels = 12;                ///< Fewer actor pixels: no detection.
  /// Pieces this far from the largest blob (in multiples of its size) still belong to it.
  double merge_distance = 1.0;
};

/// The actor in one frame.
struct ActorDetection {
  cv::Point2d center;     ///< Centre of the silhouette's bounding box [px].
  cv::Rect box;           ///< Bounding box of every piece taken [px].
  int pixels = 0;         ///< Actor pixels in it.
  double confidence = 0;  ///< 0..1: how much of the box the actor fills, and how big it is against min_pixels.
};

class ActorDetector {
 public:
  explicit ActorDetector(DetectorConfig config = {});
  /// The actor in @p bgr (8-bit, 3 channels), or nullopt when it is not in view.
  /// Throws std::invalid_argument for another image type.
  std::optional<ActorDetection> detect(const cv::Mat& bgr) const;

 private:
  DetectorConfig config_;
  mutable cv::Mat mask_, labels_, stats_, centroids_;  // scratch, reused between frames
};

/// The actor as one camera sees her: the ray to her middle and how sure the detector is.
/// Detections less sure than this are not sightings.
inline constexpr double kMinSightingConfidence = 0.2;

/// The actor in @p bgr as the camera @p model at @p pose sees her, or nullopt (not in
/// view, or not sure enough).
std::optional<ActorRay> sight_actor(const ActorDetector& detector, const CameraModel& model, const CameraPose& pose,
                                         const cv::Mat& bgr);

}  // namespace cinemesh
