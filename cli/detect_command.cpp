// `cinemesh detect VIDEO|IMAGE...`: the person detector on footage a crew has, before a
// shoot. A video's frames go through the tracker a drone flies with (every frame, or a
// full-frame search on every Nth with --every N, frames too far apart to track); an image
// gets a full-frame search. Every person's box and score per frame, as text or JSON
// lines, and with --out the frames drawn with their boxes.

#include "commands.hpp"
#include "cinemesh/onboard/person_tracker.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <iostream>
#include <memory>
#include <stdexcept>

namespace cinemesh::cli {
namespace {

struct DetectOptions {
  std::vector<std::filesystem::path> inputs;
  bool json = false;
  int every = 1;
  std::filesystem::path out;
  std::string detector = "hog";
  double min_height = 48.0;
};

/// Writes one frame's people (a JSON line, or a line of text) and, with --out, the frame drawn.
class Reporter {
 public:
  explicit Reporter(const DetectOptions& options) : options_(options) {}
  void frame(const std::filesystem::path& input, int number, const cv::Mat& image, const std::vector<PersonBox>& people) {
    ++frames_;
    people_ += people.size();
    if (options_.json) {
      nlohmann::json boxes = nlohmann::json::array();
      for (const PersonBox& p : people) boxes.push_back({p.box.x, p.box.y, p.box.width, p.box.height, p.score});
      std::cout << nlohmann::json{{"file", input.string()}, {"frame", number}, {"boxes", boxes}}.dump() << '\n';
    } else {
      std::string line = fmt::format("{} frame {}: {} {}", input.filename().string(), number, people.size(),
                                     people.size() == 1 ? "person" : "people");
      for (const PersonBox& p : people) {
        line += fmt::format("  [{:.0f} {:.0f} {:.0f} {:.0f} {:.2f}]", p.box.x, p.box.y, p.box.width, p.box.height, p.score);
      }
      std::cout << line << '\n';
    }
    if (options_.out.empty()) return;
    cv::Mat drawn = image.clone();
    for (const PersonBox& p : people) {
      cv::rectangle(drawn, p.box, cv::Scalar(0, 255, 0), 2);
      cv::putText(drawn, fmt::format("{:.2f}", p.score), cv::Point(static_cast<int>(p.box.x), static_cast<int>(p.box.y) - 4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    }
    const std::filesystem::path file = options_.out / fmt::format("{}-{:06d}.jpg", input.stem().string(), number);
    if (!cv::imwrite(file.string(), drawn)) throw std::runtime_error("cannot write " + file.string());
  }
  void summary() const {
    std::cerr << fmt::format("{} frames, {} people found{}\n", frames_, people_,
                             options_.out.empty() ? "" : ", drawn into " + options_.out.string());
  }

 private:
  const DetectOptions& options_;
  std::uint64_t frames_ = 0, people_ = 0;
};

int run_detect(const DetectOptions& options) {
  cv::setNumThreads(1);
  const DetectorSpec spec = parse_detector_spec(options.detector);
  std::unique_ptr<PersonDetector> detector = make_person_detector(spec);  // a detector that cannot run stops here
  if (!options.out.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.out, error);
    if (error || !std::filesystem::is_directory(options.out)) {
      throw std::runtime_error("--out " + options.out.string() + ": cannot make that folder" + (error ? " (" + error.message() + ")" : ""));
    }
  }
  Reporter reporter(options);
  for (const std::filesystem::path& input : options.inputs) {
    if (!std::filesystem::is_regular_file(input)) throw std::runtime_error(input.string() + ": no such file");
    if (cv::haveImageReader(input.string())) {
      const cv::Mat image = cv::imread(input.string(), cv::IMREAD_COLOR);
      if (image.empty()) throw std::runtime_error(input.string() + ": not an image OpenCV can read");
      reporter.frame(input, 0, image, detector->detect(image, HeightRange{options.min_height, static_cast<double>(image.rows), 1.2}));
      continue;
    }
    cv::VideoCapture video(input.string());
    if (!video.isOpened()) throw std::runtime_error(input.string() + ": neither an image nor a video OpenCV can read");
    std::unique_ptr<PersonTracker> tracker;
    cv::Mat frame;
    for (int k = 0; video.read(frame); ++k) {
      if (frame.type() != CV_8UC3) throw std::runtime_error(input.string() + ": frames are not 8-bit colour");
      const HeightRange heights{options.min_height, static_cast<double>(frame.rows), 1.2};
      if (options.every == 1) {
        if (!tracker) tracker = std::make_unique<PersonTracker>(spec, footage_tracking(heights));
        tracker->update(frame);
        std::vector<PersonBox> people;
        for (const TrackedPerson& p : tracker->people()) people.push_back({p.box, p.score});
        reporter.frame(input, k, frame, people);
      } else if (k % options.every == 0) {
        reporter.frame(input, k, frame, detector->detect(frame, heights));
      }
    }
  }
  reporter.summary();
  return 0;
}

}  // namespace

Runner add_detect_command(CommandLine& app) {
  auto options = std::make_shared<DetectOptions>();
  CommandLine* detect = app.add_subcommand(
      "detect", "The person detector on your own footage: every person's box and score per frame (try it before a shoot)");
  detect->add_option("inputs", options->inputs, "Videos or images")->required();
  detect->add_flag("--json", options->json, R"(One JSON line per frame: {"file", "frame", "boxes": [[x, y, w, h, score], ...]})");
  detect->add_option("--every", options->every,
                     "A full-frame search on every Nth frame instead of tracking through every frame")
      ->check(Check::range(1, 100000))
      ->capture_default_str();
  detect->add_option("--out", options->out, "Write every frame looked at, its boxes drawn, into this folder");
  detect->add_option("--detector", options->detector, "hog, haar[:CASCADE.xml] or onnx:NETWORK.onnx[@SIZE]")->capture_default_str();
  detect->add_option("--min-height", options->min_height, "The smallest person looked for [px]")
      ->check(Check::range(24.0, 10000.0))
      ->capture_default_str();
  detect->set_example("cinemesh detect /usr/share/doc/opencv-doc/examples/data/vtest.avi --every 10 --out out/detect");
  return [options]() { return run_detect(*options); };
}

}  // namespace cinemesh::cli
