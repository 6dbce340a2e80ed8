#include "cinemesh/onboard/detection_score.hpp"

#include "cinemesh/onboard/person_detector.hpp"

#include <algorithm>
#include <tuple>

namespace cinemesh {

double DetectionScore::precision() const {
  const std::uint64_t reported = true_positives + false_positives;
  return reported == 0 ? 1.0 : static_cast<double>(true_positives) / static_cast<double>(reported);
}

double DetectionScore::recall() const {
  const std::uint64_t present = true_positives + false_negatives;
  return present == 0 ? 1.0 : static_cast<double>(true_positives) / static_cast<double>(present);
}

double DetectionScore::mean_iou() const { return true_positives == 0 ? 0.0 : iou_sum / static_cast<double>(true_positives); }

DetectionScore& DetectionScore::operator+=(const DetectionScore& other) {
  true_positives += other.true_positives;
  false_positives += other.false_positives;
  false_negatives += other.false_negatives;
  iou_sum += other.iou_sum;
  return *this;
}

DetectionScore score_frame(const std::vector<cv::Rect2d>& found, const std::vector<cv::Rect2d>& labelled, ScoreRules rules) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t f = 0; f < found.size(); ++f) {
    for (std::size_t l = 0; l < labelled.size(); ++l) {
      const double overlap = iou(found[f], labelled[l]);
      if (overlap >= rules.min_iou) pairs.emplace_back(overlap, f, l);
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<bool> found_matched(found.size(), false), labelled_matched(labelled.size(), false);
  DetectionScore score;
  for (const auto& [overlap, f, l] : pairs) {
    if (found_matched[f] || labelled_matched[l]) continue;
    found_matched[f] = labelled_matched[l] = true;
    if (labelled[l].height < rules.min_height) continue;  // a small one found: not counted either way
    ++score.true_positives;
    score.iou_sum += overlap;
  }
  for (std::size_t l = 0; l < labelled.size(); ++l) {
    if (!labelled_matched[l] && labelled[l].height >= rules.min_height) ++score.false_negatives;
  }
  for (std::size_t f = 0; f < found.size(); ++f) {
    // Detections below the size judged, unmatched, are not held against the detector either.
    if (!found_matched[f] && found[f].height >= rules.min_height) ++score.false_positives;
  }
  return score;
}

}  // namespace cinemesh
