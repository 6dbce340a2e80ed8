#pragma once
/// @file
/// The film: the bench cuts the cameras' frames during the shoot as the stack's director
/// (the master's, master/director.hpp) says, into live_cut.mp4 (the live camera's frames
/// with its id and the time), cameras.mp4 (every camera tiled, the live one framed in
/// red), shots.png (one frame per shot) and cuts.csv (start_s,end_s,camera,score,ended_by,shot_type),
/// and reports how often the live frame really showed the actor and another drone (ground
/// truth). It decides nothing: the cuts are the stack's.

#include "cinemesh/master/director.hpp"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <optional>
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
  /// The shots' lengths' coefficient of variation (standard deviation over mean), the
  /// last shot left out (the shoot's end cuts it); 0 with fewer than two shots.
  double shot_length_cv = 0.0;
  /// Distinct shot types the live cut shows per minute: the mean, over every minute of the
  /// film that starts at a cut, of the types of the shots in it (a film shorter than a
  /// minute: its own types).
  double shot_types_per_minute = 0.0;
};

class Film {
 public:
  /// A film of @p cameras cameras at @p frame_rate, judged against the shot lengths of
  /// @p rules; the videos, sheet and csv go into @p dir (empty: only the figures).
  Film(std::filesystem::path dir, int cameras, double frame_rate, cv::Size frame_size, DirectorConfig rules = {});

  /// The stack director's cut (on the bench's clock): throws std::invalid_argument for a
  /// camera the film does not have.
  void cut(const CutEvent& cut);
  /// Every camera's frame at @p t (during the shoot), with its ground truth.
  void add(double t, const std::vector<cv::Mat>& frames, const std::vector<FrameTruth>& truth);
  /// Ends the film at @p t (a live shot the director had not ended, the run cut short,
  /// ends here): writes cuts.csv and shots.png, closes the videos.
  FilmFigures finish(double t);
  /// The live camera (nothing before the first cut and after the last).
  std::optional<int> live() const { return live_; }

 private:
  void write_sheet() const;

  std::filesystem::path dir_;
  int cameras_;
  double frame_rate_;
  cv::Size frame_size_;
  DirectorConfig rules_;
  cv::VideoWriter live_video_, tiled_video_;
  std::vector<cv::Mat> thumbnails_;  ///< The first frame of each shot.
  std::optional<int> live_;
  double shot_start_ = 0.0, live_score_ = 0.0;
  std::optional<ShotType> live_type_;
  bool thumbnail_due_ = false;  ///< The live shot has no frame on the sheet yet.
  std::uint64_t live_frames_ = 0, live_actor_ = 0, live_other_drone_ = 0;
  std::vector<Cut> cuts_;
};

}  // namespace cinemesh::hil
