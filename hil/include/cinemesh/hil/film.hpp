#pragma once
/// @file
/// The film: the director (cinemesh_director) cuts the cameras' frames during the
/// shoot into live_cut.mp4 (the live camera's frames with its id and the time),
/// cameras.mp4 (every camera tiled, the live one framed in red), shots.png (one
/// frame per shot) and cuts.csv (start_s,end_s,camera,score), and reports how
/// often the live frame really showed the actor and another drone (ground truth).

#include "cinemesh/master/director.hpp"
#include "cinemesh/onboard/person_tracker.hpp"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <vector>

namespace cinemesh::hil {

/// What the bench's ground truth says of one camera's frame.
struct FrameTruth {
  bool actor_visible = false;        ///< The actor in the image and not hidden.
  bool other_drone_visible = false;  ///< Another drone in the image and not hidden.
};

/// The film's figures (metrics.json).
struct FilmFigures {
  std::vector<Cut> cuts;
  double live_actor_visible_pct = 0.0;
  double live_other_drone_pct = 0.0;
  int forced_cuts = 0;       ///< Shots ended early: the camera lost the actor, or the operator pinned another.
  /// Shots outside the director's [min_shot_s, max_shot_s] that were neither forced nor
  /// pinned, the film's last (the shoot's end cuts it) left out: 0 when the rules held.
  int shots_off_length = 0;
};

/// A camera's view as the director scores it, from its frame alone: the actor as the
/// camera's person tracker found her in it (@p actor: nullopt, or not found in this very
/// frame, when not seen), the share of the image other drones cover, and the prior
/// (0 seen from the front, 1 from behind: @p from_front is the cosine of the angle
/// between her heading and the direction from her to the camera). A frame with a drone
/// in it is clear for 0 s.
CameraView view_from_frame(int camera, const cv::Mat& frame, const std::optional<TrackedPerson>& actor, double from_front);

class Film {
 public:
  /// A film of @p cameras cameras at @p frame_rate; the videos, sheet and csv go into
  /// @p dir (empty: only the director's figures, nothing written).
  Film(std::filesystem::path dir, int cameras, double frame_rate, cv::Size frame_size, DirectorConfig config = {});

  /// Every camera's frame at @p t (during the shoot), with its view and ground truth.
  void add(double t, const std::vector<cv::Mat>& frames, const std::vector<CameraView>& views,
           const std::vector<FrameTruth>& truth);
  /// Ends the film at @p t: writes cuts.csv and shots.png, closes the videos.
  FilmFigures finish(double t);
  /// The operator's pinned camera (Director::pin).
  void pin(std::optional<int> camera) { director_.pin(camera); }
  /// The director's live camera and its quality now (nothing before the first cut).
  std::optional<std::pair<int, double>> live() const;

 private:
  void write_sheet() const;

  std::filesystem::path dir_;
  int cameras_;
  double frame_rate_;
  cv::Size frame_size_;
  Director director_;
  cv::VideoWriter live_video_, tiled_video_;
  std::vector<cv::Mat> thumbnails_;  ///< The first frame of each shot.
  std::optional<int> live_;
  double live_quality_ = 0.0;
  std::uint64_t live_frames_ = 0, live_actor_ = 0, live_other_drone_ = 0;
  std::vector<Cut> cuts_;
};

}  // namespace cinemesh::hil
