#pragma once
/// @file
/// Detect-then-track on one camera's frames: each person already seen is searched for
/// only where she should be now (her last box moved by her image velocity, at the scale
/// her box has), and the actor also where the master's forecast projects her; a
/// full-frame search at every scale runs only to (re)acquire, on a thread of its own,
/// and is merged a fixed number of frames after it started, so that the frames that
/// follow are not held up and a lock-step flight stays deterministic. People are told
/// apart by geometry (overlap with where each should be) and appearance (a colour
/// histogram of the body); a person the detector misses for a few frames (a view from
/// above, which no people detector knows) is followed by her colours; the actor is the
/// track the operator selected, or the one the forecast agrees with.

#include "cinemesh/common/actor_ray.hpp"
#include "cinemesh/common/camera.hpp"
#include "cinemesh/onboard/person_detector.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace cinemesh {

/// How the tracker searches.
struct PersonTrackerConfig {
  /// The heights a full-frame search looks for [px]; with her expected box known, only
  /// those within a factor 1.5 of its height (the scale her distance says).
  HeightRange full_frame{48.0, 480.0, 1.2};
  bool reacquire = true;  ///< Search the whole frame to (re)acquire; false: only where people are and she is expected.
  /// Frames between full-frame searches while the actor is tracked (0: none then, only to
  /// reacquire her).
  int reacquire_every = 0;
  int lost_reacquire_every = 10;  ///< Frames between full-frame searches while she is not tracked.
  int reacquire_delay = 6;     ///< A full-frame search started at frame k is merged at frame k + this.
  double search_margin = 0.5;  ///< The local search: the predicted box grown by this share of its height on each side.
  double scale_range = 1.25;   ///< The local search looks for heights within this factor of the box's.
  double start_score = 0.4;    ///< A weaker detection starts no track.
  double keep_score = 0.25;    ///< A weaker one does not keep a track going (she was a person a frame ago); one missed takes weaker ones.
  int confirm_hits = 2;        ///< Hits before a track counts as a person.
  int max_misses = 8;          ///< A track not found this many frames running is dropped.
  int coast_frames = 4;        ///< A person is still reported this many frames after her last hit (at her predicted box).
  /// Frames running a confirmed person the detector misses is followed by her colours
  /// alone (seen from above, turned side-on mid-stride, half hidden); 0: never.
  int follow_frames = 15;
  bool auto_target = true;     ///< With no actor selected and no forecast, the strongest person is taken for her.
};

/// The tracker for footage of many people coming and going, none of them expected
/// anywhere (a crew's clip, vtest.avi): the whole frame searched every 4 frames for
/// people of @p heights, each merged 4 frames later, and nobody taken for the actor
/// until one is selected.
PersonTrackerConfig footage_tracking(HeightRange heights);

/// A person followed through the frames.
struct TrackedPerson {
  int id = 0;             ///< Unique per tracker, never reused.
  cv::Rect2d box;         ///< Where she is in the newest frame [px].
  cv::Point2d velocity;   ///< Of the box's centre [px per frame].
  double score = 0.0;     ///< Smoothed detector score, 0..1.
  int hits = 0;           ///< Frames she was found in.
  int misses = 0;         ///< Frames since she was last found.
  int followed = 0;       ///< Frames running she was found by her colours alone, not by the detector.
};

/// Figures of a tracker's work.
struct PersonTrackerStatistics {
  std::uint64_t frames = 0;
  std::uint64_t local_searches = 0;
  std::uint64_t full_searches = 0;   ///< Full-frame searches merged.
  std::uint64_t colour_follows = 0;  ///< Frames a person was followed by her colours alone.
  std::vector<double> full_search_ms;  ///< Each one's duration on its own thread.
};

/// One camera's people. Not thread-safe (it runs its full-frame searches itself).
class PersonTracker {
 public:
  /// Throws what make_person_detector throws for @p spec.
  explicit PersonTracker(const DetectorSpec& spec, PersonTrackerConfig config = {});
  ~PersonTracker();
  PersonTracker(const PersonTracker&) = delete;
  PersonTracker& operator=(const PersonTracker&) = delete;

  /// Looks at the next frame (8-bit BGR, every frame the same size). @p expected: where
  /// the actor should be in it (the forecast projected into this camera), searched too
  /// and used to tell her from others.
  void update(const cv::Mat& bgr, const std::optional<cv::Rect2d>& expected = std::nullopt);
  /// The people in the newest frame (tracks confirmed and found at most coast_frames ago).
  std::vector<TrackedPerson> people() const;
  /// The actor in the newest frame, when she is one of people().
  std::optional<TrackedPerson> target() const;
  /// The operator picks the actor: person @p person while the tracker still follows them,
  /// else the person whose box in the newest frame holds @p pixel (the nearest centre if
  /// several do). For kOperatorHoldFrames after it, the forecast does not re-choose her
  /// (it still shows whom the cameras took for her before). False when nobody is there.
  bool select(const cv::Point2d& pixel, std::optional<int> person = std::nullopt);
  /// The actor is the person in @p box of the newest frame @p bgr: the track overlapping it, or
  /// a new one started there (a scenario or a label naming her).
  void select(const cv::Mat& bgr, const cv::Rect2d& box);
  const PersonTrackerStatistics& statistics() const { return statistics_; }

 private:
  struct Track {
    TrackedPerson person;
    cv::Mat appearance;  // hue-saturation histogram of the body, normalized
  };
  struct FullSearch {
    std::uint64_t merge_at = 0;
    std::future<std::pair<std::vector<PersonBox>, double>> result;  // boxes, milliseconds
    std::map<int, cv::Rect2d> boxes_then;                        // the tracks when it started
    cv::Mat image;                                               // the frame it searches (shared, never written)
  };

  cv::Mat appearance_of(const cv::Mat& bgr, const cv::Rect2d& box) const;
  double similarity(const cv::Mat& a, const cv::Mat& b) const;
  Track& start_track(const cv::Mat& bgr, const PersonBox& found);
  /// The people detected in @p box grown by @p margin [px], at heights from its own over
  /// scale_range up to its own times scale_range and @p widen, scoring at least @p min_score
  /// (one local search).
  std::vector<PersonBox> search_around(const cv::Mat& bgr, const cv::Rect2d& box, double margin, double widen, double min_score);
  void search_locally(const cv::Mat& bgr, const std::optional<cv::Rect2d>& expected);
  /// Where @p track's colours, against those around it, now are near @p predicted (mean
  /// shift on their back-projection); nullopt when nothing there looks like her.
  std::optional<cv::Rect2d> follow_by_colour(const cv::Mat& bgr, const Track& track, const cv::Rect2d& predicted) const;
  void merge_full_search(const cv::Mat& bgr);
  void start_full_search(const cv::Mat& bgr, const std::optional<cv::Rect2d>& expected);
  void choose_target(const cv::Size& image, const std::optional<cv::Rect2d>& expected);
  Track* find(int id);
  const Track* find(int id) const;
  bool reported(const Track& track) const;

  PersonTrackerConfig config_;
  std::unique_ptr<PersonDetector> detector_;       // the frame path's
  std::shared_ptr<PersonDetector> full_detector_;  // the full-frame searches' (their own thread)
  std::vector<Track> tracks_;
  int next_id_ = 1;
  std::optional<int> target_;
  /// The actor's look and where she was last seen: when she is lost, a new track like her,
  /// where she would be by now, takes her place.
  std::optional<Track> lost_target_;
  std::uint64_t target_seen_frame_ = 0;  // the frame she was last found in
  int expected_disagreements_ = 0;  // frames running the forecast has pointed elsewhere than the actor
  std::uint64_t operator_hold_until_ = 0;  // the forecast re-chooses her only from this frame on (an operator's pick)
  std::optional<FullSearch> full_search_;
  std::uint64_t frame_ = 0;
  std::uint64_t last_full_start_ = 0;
  bool any_full_search_ = false;
  PersonTrackerStatistics statistics_;
};

/// Where a person of @p height whose middle is at @p middle appears in the camera (a box
/// 0.4 of her height wide), or nullopt when she is behind it or her box is out of the image.
std::optional<cv::Rect2d> expected_person_box(const CameraModel& model, const CameraPose& pose, const Vec3& middle, double height);

/// Frames after an operator's pick during which the forecast does not re-choose the
/// actor: the fused track needs a few frames to follow the pick.
inline constexpr int kOperatorHoldFrames = 40;

/// Sightings below this confidence are not sent.
inline constexpr double kMinSightingConfidence = 0.2;

/// The actor's ray from the tracker's target in its newest frame, or nullopt (not found in
/// this very frame, or not sure enough).
std::optional<ActorRay> actor_ray(const PersonTracker& tracker, const CameraModel& model, const CameraPose& pose);

}  // namespace cinemesh
