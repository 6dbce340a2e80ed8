#include "cinemesh/onboard/person_detector.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace cinemesh {
namespace {

constexpr const char* kDefaultCascade = "/usr/share/opencv4/haarcascades/haarcascade_fullbody.xml";

void require_bgr(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("person detector: an 8-bit BGR image expected");
}

/// A detector's raw margin (0 at its decision boundary) as a 0..1 score.
double margin_score(double margin) { return std::max(0.0, margin) / (std::max(0.0, margin) + 1.0); }

/// Where a detector's box sits around the person it found, as fractions of that box.
struct Inset {
  double left, top, width, height;
  cv::Rect2d tighten(const cv::Rect2d& box) const {
    return {box.x + left * box.width, box.y + top * box.height, width * box.width, height * box.height};
  }
};

/// OpenCV's HOG people detector (Dalal & Triggs, trained on INRIA pedestrians).
class HogDetector final : public PersonDetector {
 public:
  HogDetector() { hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector()); }

  std::vector<PersonBox> detect(const cv::Mat& bgr, const cv::Rect& region, HeightRange heights) override {
    require_bgr(bgr);
    const cv::Rect area = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (area.empty() || !(heights.max >= heights.min) || heights.min <= 0.0) return {};
    std::vector<PersonBox> found;
    const cv::Mat crop = bgr(area);
    // Level k looks for people kPersonInWindow / scale tall: from the smallest sought up.
    const double step = std::max(1.01, heights.step);
    for (double scale = kPersonInWindow / heights.min; kPersonInWindow / scale <= heights.max * step; scale /= step) {
      const cv::Size size(static_cast<int>(std::lround(crop.cols * scale)), static_cast<int>(std::lround(crop.rows * scale)));
      if (size.width < 8 || size.height < 8) break;
      cv::resize(crop, level_, size, 0, 0, scale > 1.0 ? cv::INTER_LINEAR : cv::INTER_AREA);
      // A region smaller than the window is searched padded (a person at the frame's edge).
      const int pad_x = std::max(0, hog_.winSize.width - level_.cols);
      const int pad_y = std::max(0, hog_.winSize.height - level_.rows);
      const int left = pad_x / 2, top = pad_y / 2;  // whole pixels of border before the region
      if (pad_x > 0 || pad_y > 0) {
        cv::copyMakeBorder(level_, level_, top, pad_y - top, left, pad_x - left, cv::BORDER_REPLICATE);
      }
      locations_.clear();
      weights_.clear();
      hog_.detect(level_, locations_, weights_, 0.0, cv::Size(8, 8), cv::Size(0, 0));
      for (std::size_t i = 0; i < locations_.size(); ++i) {
        const cv::Rect2d window((locations_[i].x - left) / scale + area.x, (locations_[i].y - top) / scale + area.y,
                                hog_.winSize.width / scale, hog_.winSize.height / scale);
        found.push_back({person_in_hog_window(window), margin_score(weights_[i])});
      }
    }
    return suppress_overlaps(std::move(found), 0.3);
  }

 private:
  static constexpr double kPersonInWindow = 96.0;  // the person's height in the 64 x 128 window [px]
  cv::HOGDescriptor hog_;
  cv::Mat level_;  // scratch, reused between calls
  std::vector<cv::Point> locations_;
  std::vector<double> weights_;
};

/// A Haar cascade (by default the full-body one of opencv-data).
class HaarDetector final : public PersonDetector {
 public:
  explicit HaarDetector(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file)) throw std::runtime_error(file.string() + ": no such cascade file");
    try {
      if (!cascade_.load(file.string()) || cascade_.empty()) throw std::runtime_error("not a cascade");
    } catch (const std::exception&) {
      throw std::runtime_error(file.string() + ": not a Haar or LBP cascade OpenCV can load");
    }
  }

  std::vector<PersonBox> detect(const cv::Mat& bgr, const cv::Rect& region, HeightRange heights) override {
    require_bgr(bgr);
    const cv::Rect area = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (area.empty() || !(heights.max >= heights.min) || heights.min <= 0.0) return {};
    cv::cvtColor(bgr(area), gray_, cv::COLOR_BGR2GRAY);
    cv::equalizeHist(gray_, gray_);
    const cv::Size window = cascade_.getOriginalWindowSize();
    const auto size_for = [&](double person_height) {
      const double h = person_height / kInset.height;
      return cv::Size(static_cast<int>(h * window.width / window.height), static_cast<int>(h));
    };
    std::vector<cv::Rect> objects;
    std::vector<int> levels;
    std::vector<double> weights;
    cascade_.detectMultiScale(gray_, objects, levels, weights, std::max(1.01, heights.step), 2, 0, size_for(heights.min),
                              size_for(heights.max), true);
    std::vector<PersonBox> found;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const cv::Rect2d window_box(objects[i].x + area.x, objects[i].y + area.y, objects[i].width, objects[i].height);
      found.push_back({kInset.tighten(window_box), margin_score(i < weights.size() ? weights[i] : 0.0)});
    }
    return suppress_overlaps(std::move(found), 0.3);
  }

 private:
  static constexpr Inset kInset{0.15, 0.05, 0.7, 0.9};
  cv::CascadeClassifier cascade_;
  cv::Mat gray_;
};

/// A YOLO-class network: one output of candidates, each a box (centre x, centre y,
/// width, height in input pixels) and class scores, the person being class 0.
///   - YOLOv5 layout [1, N, 5 + C]: box, objectness, C class scores.
///   - YOLOv8 layout [1, 4 + C, N]: box, C class scores (candidates along the last axis).
class OnnxDetector final : public PersonDetector {
 public:
  OnnxDetector(const std::filesystem::path& file, int input_size) : input_size_(input_size) {
    const std::string name = file.string();
    if (!std::filesystem::is_regular_file(file)) throw std::runtime_error(name + ": no such network file");
    try {
      net_ = cv::dnn::readNetFromONNX(name);
    } catch (const cv::Exception& e) {
      throw std::runtime_error(name + ": not an ONNX network OpenCV can read (" + first_line(e.what()) + ")");
    }
    if (net_.empty()) throw std::runtime_error(name + ": not an ONNX network OpenCV can read");
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    // One pass on a blank picture tells the output's layout now, not on the first frame of a flight.
    cv::Mat output;
    try {
      output = forward(cv::Mat(input_size_, input_size_, CV_8UC3, cv::Scalar::all(114)));
    } catch (const cv::Exception& e) {
      throw std::runtime_error(name + ": does not run on a " + std::to_string(input_size_) + " x " +
                               std::to_string(input_size_) + " picture (" + first_line(e.what()) + ")");
    }
    const std::string shape = shape_of(output);
    if (output.dims != 3 || output.size[0] != 1) {
      throw std::runtime_error(name + ": output " + shape + " is not a YOLO layout ([1, N, 5 + classes] or [1, 4 + classes, N])");
    }
    if (output.size[2] >= 6 && output.size[1] > output.size[2]) {
      yolov8_ = false;
    } else if (output.size[1] >= 5 && output.size[2] > output.size[1]) {
      yolov8_ = true;
    } else {
      throw std::runtime_error(name + ": output " + shape + " is not a YOLO layout ([1, N, 5 + classes] or [1, 4 + classes, N])");
    }
  }

  std::vector<PersonBox> detect(const cv::Mat& bgr, const cv::Rect& region, HeightRange heights) override {
    require_bgr(bgr);
    const cv::Rect area = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (area.empty() || !(heights.max >= heights.min)) return {};
    // Letterboxed: the region scaled to fit the square input, the rest grey.
    const double scale = static_cast<double>(input_size_) / std::max(area.width, area.height);
    const cv::Size fitted(std::min(input_size_, static_cast<int>(std::lround(area.width * scale))),
                          std::min(input_size_, static_cast<int>(std::lround(area.height * scale))));
    cv::Mat input(input_size_, input_size_, CV_8UC3, cv::Scalar::all(114));
    cv::Mat fitted_part = input(cv::Rect(cv::Point(0, 0), fitted));
    cv::resize(bgr(area), fitted_part, fitted);
    const cv::Mat output = forward(input);
    const int candidates = yolov8_ ? output.size[2] : output.size[1];
    const int attributes = yolov8_ ? output.size[1] : output.size[2];
    const auto* data = reinterpret_cast<const float*>(output.data);
    const auto at = [&](int candidate, int attribute) {
      return static_cast<double>(yolov8_ ? data[attribute * candidates + candidate] : data[candidate * attributes + attribute]);
    };
    std::vector<PersonBox> found;
    for (int c = 0; c < candidates; ++c) {
      const double score = yolov8_ ? at(c, 4) : at(c, 4) * at(c, 5);
      if (!(score >= kMinScore)) continue;
      const cv::Rect2d box((at(c, 0) - at(c, 2) / 2.0) / scale + area.x, (at(c, 1) - at(c, 3) / 2.0) / scale + area.y,
                           at(c, 2) / scale, at(c, 3) / scale);
      if (box.height < heights.min || box.height > heights.max) continue;
      found.push_back({box, std::min(1.0, score)});
    }
    return suppress_overlaps(std::move(found), 0.45);
  }

 private:
  static constexpr double kMinScore = 0.25;

  cv::Mat forward(const cv::Mat& picture) {
    net_.setInput(cv::dnn::blobFromImage(picture, 1.0 / 255.0, cv::Size(input_size_, input_size_), cv::Scalar(), true, false));
    return net_.forward();
  }
  static std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }
  static std::string shape_of(const cv::Mat& m) {
    std::string shape = "[";
    for (int i = 0; i < m.dims; ++i) shape += (i ? ", " : "") + std::to_string(m.size[i]);
    return shape + "]";
  }

  cv::dnn::Net net_;
  int input_size_;
  bool yolov8_ = false;
};

}  // namespace

DetectorSpec parse_detector_spec(std::string_view text) {
  DetectorSpec spec;
  const std::size_t colon = text.find(':');
  const std::string_view kind = text.substr(0, colon);
  const std::string_view rest = colon == std::string_view::npos ? std::string_view{} : text.substr(colon + 1);
  if (kind == "hog") {
    if (colon != std::string_view::npos) throw std::invalid_argument("detector 'hog' takes no file");
    spec.kind = DetectorSpec::Kind::Hog;
  } else if (kind == "haar") {
    spec.kind = DetectorSpec::Kind::Haar;
    spec.file = rest.empty() ? std::filesystem::path(kDefaultCascade) : std::filesystem::path(rest);
  } else if (kind == "onnx") {
    spec.kind = DetectorSpec::Kind::Onnx;
    std::string_view file = rest;
    if (const std::size_t at = rest.rfind('@'); at != std::string_view::npos) {
      const std::string_view size = rest.substr(at + 1);
      const auto [end, error] = std::from_chars(size.data(), size.data() + size.size(), spec.input_size);
      if (error != std::errc() || end != size.data() + size.size() || spec.input_size < 32 || spec.input_size > 2048 ||
          spec.input_size % 32 != 0) {
        throw std::invalid_argument("detector '" + std::string(text) + "': the input size after @ must be a multiple of 32 in 32..2048");
      }
      file = rest.substr(0, at);
    }
    if (file.empty()) throw std::invalid_argument("detector 'onnx' needs a network: onnx:FILE.onnx[@SIZE]");
    spec.file = file;
  } else {
    throw std::invalid_argument("unknown detector '" + std::string(text) + "' (hog, haar[:CASCADE.xml] or onnx:FILE.onnx[@SIZE])");
  }
  return spec;
}

std::string to_string(const DetectorSpec& spec) {
  switch (spec.kind) {
    case DetectorSpec::Kind::Hog: return "hog";
    case DetectorSpec::Kind::Haar: return "haar:" + spec.file.string();
    case DetectorSpec::Kind::Onnx: return "onnx:" + spec.file.string() + "@" + std::to_string(spec.input_size);
  }
  return "hog";
}

std::unique_ptr<PersonDetector> make_person_detector(const DetectorSpec& spec) {
  switch (spec.kind) {
    case DetectorSpec::Kind::Hog: return std::make_unique<HogDetector>();
    case DetectorSpec::Kind::Haar: return std::make_unique<HaarDetector>(spec.file);
    case DetectorSpec::Kind::Onnx: return std::make_unique<OnnxDetector>(spec.file, spec.input_size);
  }
  throw std::invalid_argument("unknown detector kind");
}

cv::Rect2d person_in_hog_window(const cv::Rect2d& window) {
  // Measured on the people labelled in vtest.avi (median over 230 detections).
  constexpr Inset kInset{0.25, 0.13, 0.54, 0.73};
  return kInset.tighten(window);
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double overlap = (a & b).area();
  const double joint = a.area() + b.area() - overlap;
  return joint > 0.0 ? overlap / joint : 0.0;
}

std::vector<PersonBox> suppress_overlaps(std::vector<PersonBox> boxes, double max_iou) {
  std::stable_sort(boxes.begin(), boxes.end(), [](const PersonBox& a, const PersonBox& b) { return a.score > b.score; });
  std::vector<PersonBox> kept;
  for (const PersonBox& candidate : boxes) {
    const bool covered = std::any_of(kept.begin(), kept.end(), [&](const PersonBox& k) {
      return iou(k.box, candidate.box) > max_iou ||
             (k.box & candidate.box).area() > 0.7 * std::min(k.box.area(), candidate.box.area());
    });
    if (!covered) kept.push_back(candidate);
  }
  return kept;
}

}  // namespace cinemesh
