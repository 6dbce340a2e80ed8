#include "cinemesh/onboard/actor_detector.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace cinemesh {

ActorDetector::ActorDetector(DetectorConfig config) : config_(std::move(config)) {
  if (config_.tolerance < 0 || config_.min_pixels < 1 || !(config_.merge_distance >= 0.0)) {
    throw std::invalid_argument("ActorDetector: tolerance >= 0, min_pixels >= 1 and merge_distance >= 0 expected");
  }
}

std::optional<ActorDetection> ActorDetector::detect(const cv::Mat& bgr) const {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("ActorDetector: an 8-bit BGR image expected");
  const cv::Scalar tolerance = cv::Scalar::all(config_.tolerance);
  cv::inRange(bgr, config_.actor_bgr - tolerance, config_.actor_bgr + tolerance, mask_);
  if (cv::countNonZero(mask_) < config_.min_pixels) return std::nullopt;
  // Blobs are labelled only where actor pixels are: a small part of the frame.
  const cv::Rect roi = cv::boundingRect(mask_);
  const int blobs = cv::connectedComponentsWithStats(mask_(roi), labels_, stats_, centroids_, 8, CV_32S);
  const auto rect_of = [&](int label) {
    return cv::Rect(roi.x + stats_.at<int>(label, cv::CC_STAT_LEFT), roi.y + stats_.at<int>(label, cv::CC_STAT_TOP),
                    stats_.at<int>(label, cv::CC_STAT_WIDTH), stats_.at<int>(label, cv::CC_STAT_HEIGHT));
  };
  int largest = 1;  // label 0 is the background
  for (int label = 2; label < blobs; ++label) {
    if (stats_.at<int>(label, cv::CC_STAT_AREA) > stats_.at<int>(largest, cv::CC_STAT_AREA)) largest = label;
  }
  // The silhouette: the largest blob and every piece near it (cut apart by something in front).
  const cv::Rect core = rect_of(largest);
  const int margin = static_cast<int>(config_.merge_distance * std::max(core.width, core.height));
  const cv::Rect reach(core.x - margin, core.y - margin, core.width + 2 * margin, core.height + 2 * margin);
  cv::Rect box = core;
  int pixels = 0;
  for (int label = 1; label < blobs; ++label) {
    const cv::Rect piece = rect_of(label);
    if (label != largest && (piece & reach).area() == 0) continue;
    box |= piece;
    pixels += stats_.at<int>(label, cv::CC_STAT_AREA);
  }
  if (pixels < config_.min_pixels) return std::nullopt;
  // A full, upright silhouette fills about 80 % of its box; a thin sliver or a few
  // scattered pixels fill less, and a detection barely above min_pixels is doubtful.
  const double fill = std::min(1.0, pixels / (0.8 * box.area()));
  const double size = std::min(1.0, pixels / (4.0 * config_.min_pixels));
  ActorDetection detection;
  detection.box = box;
  detection.center = cv::Point2d(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
  detection.pixels = pixels;
  detection.confidence = fill * size;
  return detection;
}

std::optional<ActorRay> sight_actor(const ActorDetector& detector, const CameraModel& model, const CameraPose& pose,
                                         const cv::Mat& bgr) {
  const std::optional<ActorDetection> found = detector.detect(bgr);
  if (!found || found->confidence < kMinSightingConfidence) return std::nullopt;
  ActorRay ray = ray_through(model, pose, cv::Rect2d(found->box));
  ray.confidence = found->confidence;
  return ray;
}

}  // namespace cinemesh
