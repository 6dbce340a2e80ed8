#pragma once
/// @file
/// Finds people in a camera image with what Debian's OpenCV offers without a download:
/// the HOG people detector compiled into libopencv-objdetect (the default), the Haar
/// full-body cascade of `opencv-data`, or a YOLO-class ONNX network the user brings.
/// The search is bounded: a region of the image and the range of heights a person can
/// have there (her distance says it), so that tracking one person costs a few windows,
/// and only a reacquisition searches the whole frame at every scale.

#include <opencv2/core.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cinemesh {

/// A person in an image.
struct PersonBox {
  cv::Rect2d box;      ///< Tight: the top of her head to her soles [px].
  double score = 0.0;  ///< The detector's confidence, 0..1 (comparable within one detector kind).
};

/// Which detector, as `--detector` names it: `hog`, `haar[:CASCADE.xml]` or `onnx:NETWORK.onnx[@SIZE]`.
struct DetectorSpec {
  enum class Kind { Hog, Haar, Onnx };
  Kind kind = Kind::Hog;
  std::filesystem::path file;  ///< The cascade or the network; empty for HOG.
  int input_size = 640;        ///< The network's square input [px] (ONNX only).
};

/// Parses a `--detector` value. Throws std::invalid_argument naming what is wrong.
DetectorSpec parse_detector_spec(std::string_view text);
/// The `--detector` value for @p spec (parse_detector_spec's inverse).
std::string to_string(const DetectorSpec& spec);

/// The heights of the people searched for [px of the image searched].
struct HeightRange {
  double min = 48.0;
  double max = 480.0;
  double step = 1.1;  ///< From one scale searched to the next (HOG; a Haar cascade's own scale factor).
};

/// One detector. Not thread-safe: a second thread needs its own (make_person_detector).
class PersonDetector {
 public:
  virtual ~PersonDetector() = default;
  /// Every person inside @p region of @p bgr (8-bit BGR) whose height is within
  /// @p heights, strongest first, overlapping boxes merged. Throws std::invalid_argument
  /// for another image type.
  virtual std::vector<PersonBox> detect(const cv::Mat& bgr, const cv::Rect& region, HeightRange heights) = 0;
  /// The whole image.
  std::vector<PersonBox> detect(const cv::Mat& bgr, HeightRange heights) { return detect(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows), heights); }
};

/// The detector @p spec names, ready to run: a cascade or network that is missing, not
/// one, or (ONNX) gives an output of a layout not supported is a std::runtime_error
/// naming the file and what was wrong, here at start-up rather than mid-flight.
std::unique_ptr<PersonDetector> make_person_detector(const DetectorSpec& spec);

/// The person inside a window of OpenCV's HOG people detector (64 x 128, she is about 96
/// px tall in it): her tight box.
cv::Rect2d person_in_hog_window(const cv::Rect2d& window);

/// Intersection over union of two boxes (0 when either is empty).
double iou(const cv::Rect2d& a, const cv::Rect2d& b);

/// Greedy non-maximum suppression: strongest first, dropping any box overlapping a kept
/// one by more than @p max_iou, or when 70 % of the smaller of the two lies inside the other.
std::vector<PersonBox> suppress_overlaps(std::vector<PersonBox> boxes, double max_iou);

}  // namespace cinemesh
