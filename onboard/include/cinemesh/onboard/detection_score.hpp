#pragma once
/// @file
/// Scores a person detector's boxes against labelled ones, the usual way: boxes matched
/// one to one, greedily by overlap, a match needing an intersection over union of at
/// least 0.5. Labelled people too small to count (and detections on them or of that
/// size) are neither found nor missed: a detector is not judged below the size it is
/// asked to work at.

#include <opencv2/core/types.hpp>

#include <cstdint>
#include <vector>

namespace cinemesh {

/// Found, false and missed boxes over any number of frames.
struct DetectionScore {
  std::uint64_t true_positives = 0;
  std::uint64_t false_positives = 0;
  std::uint64_t false_negatives = 0;
  double iou_sum = 0.0;  ///< Over the true positives.

  double precision() const;  ///< 1 when nothing was reported.
  double recall() const;     ///< 1 when nobody was there.
  double mean_iou() const;   ///< 0 when nothing matched.
  DetectionScore& operator+=(const DetectionScore& other);
};

/// What to count.
struct ScoreRules {
  double min_height = 50.0;  ///< Labelled people shorter than this [px] are ignored.
  double min_iou = 0.5;      ///< A detection this close to a labelled box found her.
};

/// One frame: @p found against @p labelled.
DetectionScore score_frame(const std::vector<cv::Rect2d>& found, const std::vector<cv::Rect2d>& labelled, ScoreRules rules = {});

}  // namespace cinemesh
