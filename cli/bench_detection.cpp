// `cinemesh bench detection`: the person detector on real footage, OpenCV's vtest.avi
// (people walking on a campus, seen from above like a drone at 8-10 m), against the
// people labelled in it (tests/data/vtest-people.json): precision, recall and overlap
// over every labelled person at least 50 px tall, whether the tracked person stays the
// actor, and the milliseconds per frame. Baseline in the same run: OpenCV's HOG people
// detector with its default settings on the full frame, every frame. Then the drone's
// case: her tracked on 856 x 480 frames of the bench's camera circling her.

#include "commands.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/statistics.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/onboard/detection_score.hpp"
#include "cinemesh/onboard/person_tracker.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <stdexcept>

namespace cinemesh::cli {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// One labelled person in one frame.
struct Labelled {
  int person = 0;
  cv::Rect2d box;
};

/// The labels of a clip: every person in every labelled frame, one of them tracked.
struct Labels {
  std::filesystem::path source;
  double min_height = 50.0;
  int tracked_person = 0;
  std::map<int, std::vector<Labelled>> frames;  // by frame number
};

Labels load_labels(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the labels " + file.string());
  const std::string where = file.string() + ": ";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + "not JSON (" + e.what() + ")");
  }
  Labels labels;
  try {
    labels.source = j.at("source").get<std::string>();
    labels.min_height = j.at("min_height").get<double>();
    labels.tracked_person = j.at("tracked_person").get<int>();
    for (const nlohmann::json& frame : j.at("frames")) {
      const int number = frame.at("frame").get<int>();
      if (number < 0) throw std::runtime_error("a negative frame number");
      std::vector<Labelled>& people = labels.frames[number];
      for (const nlohmann::json& b : frame.at("boxes")) {
        const auto box = b.at("box").get<std::vector<double>>();
        if (box.size() != 4 || !(box[2] > 0.0) || !(box[3] > 0.0)) {
          throw std::runtime_error("frame " + std::to_string(number) + ": a box is [x, y, w, h] with w, h > 0");
        }
        people.push_back({b.at("person").get<int>(), cv::Rect2d(box[0], box[1], box[2], box[3])});
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + e.what());
  }
  if (labels.frames.empty()) throw std::runtime_error(where + "no labelled frame");
  return labels;
}

/// How one detector did on the clip.
struct Outcome {
  DetectionScore score;
  int track_frames = 0;  // labelled frames after the selection with the tracked person in them
  int track_kept = 0;    // of those, with the actor's box on her
  int identity_switches = 0;
  std::vector<double> ms;
  std::vector<double> reacquire_ms;

  nlohmann::json json() const {
    nlohmann::json j{{"recall", score.recall()},
                     {"precision", score.precision()},
                     {"mean_iou", score.mean_iou()},
                     {"track_kept_pct", track_frames ? 100.0 * track_kept / track_frames : 0.0},
                     {"identity_switches", identity_switches},
                     {"median_ms", percentile(ms, 0.5)},
                     {"p99_ms", percentile(ms, 0.99)},
                     {"frames", ms.size()}};
    if (!reacquire_ms.empty()) {
      j["reacquire_ms"] = {{"median", percentile(reacquire_ms, 0.5)}, {"p99", percentile(reacquire_ms, 0.99)},
                           {"count", reacquire_ms.size()}};
    }
    return j;
  }
};

/// Scores one labelled frame: everyone found, and the actor's box against the tracked person.
class Judge {
 public:
  Judge(const Labels& labels, Outcome& outcome) : labels_(labels), outcome_(outcome) {}
  void frame(int number, const std::vector<cv::Rect2d>& found, const std::optional<cv::Rect2d>& actor, bool after_selection) {
    const auto labelled = labels_.frames.find(number);
    if (labelled == labels_.frames.end()) return;
    std::vector<cv::Rect2d> truth;
    std::optional<cv::Rect2d> her;
    for (const Labelled& l : labelled->second) {
      truth.push_back(l.box);
      if (l.person == labels_.tracked_person) her = l.box;
    }
    outcome_.score += score_frame(found, truth, ScoreRules{labels_.min_height, 0.5});
    if (!after_selection || !her) return;
    ++outcome_.track_frames;
    const bool kept = actor && iou(*actor, *her) >= 0.5;
    outcome_.track_kept += kept ? 1 : 0;
    // Following someone else: the actor's box on another labelled person.
    bool on_another = false;
    for (const Labelled& l : labelled->second) {
      if (l.person != labels_.tracked_person && actor && iou(*actor, l.box) >= 0.5) on_another = !kept;
    }
    if (on_another && !was_on_another_) ++outcome_.identity_switches;
    was_on_another_ = on_another;
  }

 private:
  const Labels& labels_;
  Outcome& outcome_;
  bool was_on_another_ = false;
};

/// OpenCV's HOG people detector as it comes: full frame, default settings.
class PlainHog {
 public:
  PlainHog() { hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector()); }
  std::vector<cv::Rect2d> detect(const cv::Mat& frame) {
    std::vector<cv::Rect> windows;
    hog_.detectMultiScale(frame, windows);
    std::vector<cv::Rect2d> people;
    people.reserve(windows.size());
    // The same tight box inside the window as cinemesh's: the comparison is of finding, not of box conventions.
    for (const cv::Rect& w : windows) people.push_back(person_in_hog_window(cv::Rect2d(w)));
    return people;
  }

 private:
  cv::HOGDescriptor hog_;
};

/// The drone's case: her tracked on @p count frames of the bench camera circling her at
/// 8 m, 3 m up, as a Bebop's stream brings them (856 x 480). Milliseconds per frame.
std::pair<std::vector<double>, int> drone_tracking(int count) {
  const Scenario scenario = load_scenario(resolve_scenario("open-field"));
  const hil::CameraRenderer renderer(CameraModel{}, scenario.obstacles);
  hil::DynamicScene scene;
  scene.actor.feet = Vec3(scenario.actor.start.x(), scenario.actor.start.y(), 0.0);
  const Vec3 middle = scene.actor.feet + Vec3(0, 0, scene.actor.height / 2.0);
  PersonTracker people(DetectorSpec{});
  cv::Mat image;
  std::vector<double> ms;
  int found = 0;
  for (int k = 0; k < count; ++k) {
    const double bearing = 2.0 * std::numbers::pi * k / count;
    const CameraPose pose = aimed_at(middle + Vec3(8 * std::cos(bearing), 8 * std::sin(bearing), 3.0), middle);
    scene.actor.stride_phase = 2.0 * std::numbers::pi * k / 15.0;  // walking on the spot, at 15 frames a second
    renderer.render(pose, scene, image);
    const Clock::time_point start = Clock::now();
    people.update(image, expected_person_box(renderer.model(), pose, middle, scene.actor.height));
    ms.push_back(milliseconds_since(start));
    found += actor_ray(people, renderer.model(), pose) ? 1 : 0;
  }
  return {ms, found};
}

}  // namespace

int run_detection_bench(const DetectionBenchOptions& options) {
  cv::setNumThreads(1);  // one core, as on a companion computer
  const Labels labels = load_labels(options.labels.empty() ? shipped_path("vtest-people.json", CINEMESH_VTEST_LABELS)
                                                           : options.labels);
  const std::filesystem::path video_file = options.video.empty() ? labels.source : options.video;
  cv::VideoCapture video(video_file.string());
  if (!video.isOpened()) {
    throw std::runtime_error("cannot read " + video_file.string() + " (Debian's opencv-doc ships vtest.avi: apt-get install opencv-doc)");
  }
  // The frames scored: every labelled one, or with --quick the clip's second quarter
  // (labelled frames 10 to 19), the tracker started kWarmUp frames before it.
  constexpr int kWarmUp = 40;
  std::vector<int> numbers;
  for (const auto& entry : labels.frames) numbers.push_back(entry.first);
  const std::size_t from = options.quick ? std::min<std::size_t>(10, numbers.size() - 1) : 0;
  const int first = numbers[from];
  const int last = numbers[options.quick ? std::min(from + 9, numbers.size() - 1) : numbers.size() - 1];
  // Her first labelled frame scored is where the operator picks her.
  int selection = -1;
  for (const auto& [number, people] : labels.frames) {
    const bool there = std::any_of(people.begin(), people.end(), [&](const Labelled& l) { return l.person == labels.tracked_person; });
    if (there && number >= first && number <= last) {
      selection = number;
      break;
    }
  }
  if (selection < 0) throw std::runtime_error("the labels never show the tracked person " + std::to_string(labels.tracked_person));

  // vtest's people: 50 px far off to 150 near; the operator picks her.
  PersonTracker tracker(parse_detector_spec(options.detector), footage_tracking({48.0, 200.0, 1.2}));
  PlainHog baseline;
  Outcome ours, plain;
  Judge judge_ours(labels, ours), judge_plain(labels, plain);
  std::optional<cv::Rect2d> plain_actor;
  cv::Mat frame;
  for (int k = 0; video.read(frame) && k <= last; ++k) {
    if (k < first - kWarmUp) continue;
    if (frame.type() != CV_8UC3) throw std::runtime_error(video_file.string() + ": frames are not 8-bit colour");
    Clock::time_point start = Clock::now();
    tracker.update(frame);
    if (k < first) continue;
    ours.ms.push_back(milliseconds_since(start));
    start = Clock::now();
    const std::vector<cv::Rect2d> plain_found = baseline.detect(frame);
    plain.ms.push_back(milliseconds_since(start));
    if (k == selection) {
      const auto& people = labels.frames.at(selection);
      const auto her = std::find_if(people.begin(), people.end(), [&](const Labelled& l) { return l.person == labels.tracked_person; });
      tracker.select(frame, her->box);
      plain_actor = her->box;
    } else if (plain_actor) {
      // The baseline's track: the detection overlapping her last box most, frame to frame.
      double best = 0.0;
      for (const cv::Rect2d& b : plain_found) {
        if (iou(b, *plain_actor) > best) {
          best = iou(b, *plain_actor);
          plain_actor = b;
        }
      }
    }
    std::vector<cv::Rect2d> found;
    for (const TrackedPerson& p : tracker.people()) found.push_back(p.box);
    const std::optional<TrackedPerson> actor = tracker.target();
    judge_ours.frame(k, found, actor ? std::optional<cv::Rect2d>(actor->box) : std::nullopt, k > selection);
    judge_plain.frame(k, plain_found, plain_actor, k > selection);
    if (!options.json && (k - first) % 100 == 99) std::cerr << fmt::format("frame {} of {}\n", k + 1, last + 1) << std::flush;
  }
  ours.reacquire_ms = tracker.statistics().full_search_ms;
  const auto [drone_ms, drone_found] = drone_tracking(options.quick ? 60 : 300);

  if (options.json) {
    std::cout << nlohmann::json{{"cinemesh", ours.json()},
                                {"baseline", plain.json()},
                                {"detector", options.detector},
                                {"video", video_file.string()},
                                {"drone_tracking", {{"median_ms", percentile(drone_ms, 0.5)},
                                                    {"p99_ms", percentile(drone_ms, 0.99)},
                                                    {"frames", drone_ms.size()},
                                                    {"found", drone_found}}}}
                     .dump(2)
              << std::endl;
    return 0;
  }
  const auto labelled = std::count_if(labels.frames.begin(), labels.frames.end(),
                                      [&](const auto& f) { return f.first >= first && f.first <= last; });
  std::cout << fmt::format("{}: frames {}-{}, {} of them labelled, people at least {:.0f} px tall judged\n",
                           video_file.filename().string(), first, last, labelled, labels.min_height);
  std::cout << fmt::format("{:>22} | {:>6} | {:>9} | {:>8} | {:>11} | {:>8} | {:>9} | {:>6}\n", "detector", "recall", "precision",
                           "mean IoU", "her kept %", "switches", "median ms", "p99 ms");
  for (const auto& [name, o] : {std::pair{"cinemesh (" + options.detector + ")", &ours}, std::pair{std::string("full-frame HOG"), &plain}}) {
    const nlohmann::json j = o->json();
    std::cout << fmt::format("{:>22} | {:>6.3f} | {:>9.3f} | {:>8.3f} | {:>11.1f} | {:>8} | {:>9.1f} | {:>6.1f}\n", name,
                             j["recall"].get<double>(), j["precision"].get<double>(), j["mean_iou"].get<double>(),
                             j["track_kept_pct"].get<double>(), o->identity_switches, j["median_ms"].get<double>(),
                             j["p99_ms"].get<double>());
  }
  if (!ours.reacquire_ms.empty()) {
    std::cout << fmt::format("cinemesh's full-frame searches (their own thread): {} of them, median {:.1f} ms, p99 {:.1f}\n",
                             ours.reacquire_ms.size(), percentile(ours.reacquire_ms, 0.5), percentile(ours.reacquire_ms, 0.99));
  }
  std::cout << fmt::format("her tracked on {} bench frames at 856 x 480: found in {}, median {:.2f} ms, p99 {:.2f}\n",
                           drone_ms.size(), drone_found, percentile(drone_ms, 0.5), percentile(drone_ms, 0.99));
  return 0;
}

}  // namespace cinemesh::cli
