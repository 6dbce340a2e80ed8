#pragma once
/// @file
/// The director (paper, Sec. IV-C): picks the live camera from each camera's
/// quality score. A shot runs while it stays good and nothing clearly better is on
/// offer: after its least length (min_shot_s) it is cut when its quality has degraded
/// (below `degraded` of its best in the shot) and another camera weighs more, when
/// another camera weighs clearly more (`clearly_better`), or at its longest
/// (max_shot_s); losing the actor cuts it at once. The live camera's weight decays
/// slowly while it is live, so that a long shot gives way to a smaller gain; a camera
/// that is not live recovers. A camera that another drone is foreseen to fly into the
/// frame of before a shot's least length is passed over while a clear one sees her.
/// Beyond the paper, when a cut comes, a camera showing a shot type the cut has not shown
/// lately is preferred (DirectorConfig::new_type), so that the film's shots change as
/// well as its cameras; it does not bring a cut sooner.

#include "cinemesh/common/director_config.hpp"
#include "cinemesh/common/geometry.hpp"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh {

/// How much of her a shot holds (onboard/shot_view.hpp names a viewpoint's).
enum class ShotDistance { Close = 0, Medium = 1, Wide = 2 };
/// Where a shot sees her from: her front, side or back, or from high above.
enum class ShotAngle { Front = 0, Side = 1, Back = 2, High = 3 };
/// A shot type: "close-front", "medium-side", "wide-high", ... (12 in all).
struct ShotType {
  ShotDistance distance = ShotDistance::Medium;
  ShotAngle angle = ShotAngle::Side;
  bool operator==(const ShotType&) const = default;
  /// 0..11 on the wire (distance * 4 + angle).
  int code() const { return static_cast<int>(distance) * 4 + static_cast<int>(angle); }
};
inline constexpr int kShotTypeCount = 12;
/// The type numbered @p code (0..11); nullopt for any other number.
std::optional<ShotType> shot_type(int code);
std::string to_string(ShotType type);
/// Front, side or back by @p cosine, that of the angle between her heading and the
/// horizontal direction from her to the camera (45 and 135 degrees apart).
ShotAngle shot_angle_from(double cosine);
/// The shot type of a camera at @p camera seeing her middle at @p actor_middle, with a
/// vertical field of view of @p vertical_fov [rad]: close while she fills at least half
/// the frame's height, medium a quarter, else wide; high from 45 degrees above her on;
/// else front, side or back by the angle between her @p heading and the direction from
/// her to the camera (45 and 135 degrees apart; side when her heading is not known).
/// The drones name their frames' types with it, and the planner its cells'.
ShotType shot_type_of(double vertical_fov, const Vec3& camera, const Vec3& actor_middle, double actor_height,
                      std::optional<double> heading);

/// One camera's view at one instant.
struct CameraView {
  int camera = 0;
  double quality = 0.0;     ///< Q_i in [0, 1] (shot_quality).
  bool sees_actor = false;  ///< The actor is in the frame and not hidden.
  /// How long no other drone is foreseen in the frame [s] (infinity: none is; 0: one is
  /// in it now).
  double clear_ahead_s = std::numeric_limits<double>::infinity();
  std::optional<ShotType> type{};  ///< Nothing while she is not known.
};

/// Q_i from what the frame shows: @p actor_visible the fraction of the actor seen
/// (0..1), @p other_drones the fraction of the frame other drones cover (0..1), and
/// @p prior_cost the cinematography prior's cost of the viewpoint (0 the preferred
/// angle, 1 the worst). Zero when the actor is not seen.
double shot_quality(double actor_visible, double other_drones, double prior_cost);

/// How long the film's first shot waits for a camera clear of other drones [s] (the team
/// at its start positions may all see each other for a moment): after it, the best camera.
inline constexpr double kOpeningWaitS = 2.0;

/// Why a shot ended (the IDL's DirectorCut.reason carries the number).
enum class CutReason {
  None = 0,         ///< The film's first shot: nothing before it.
  LostActor = 1,    ///< The live camera lost her: cut at once, however short the shot.
  Degraded = 2,     ///< The shot's quality fell (DirectorConfig::degraded) and another camera weighed more.
  Better = 3,       ///< Another camera weighed clearly more (DirectorConfig::clearly_better).
  LongestShot = 4,  ///< The shot had run the director's longest.
  Pinned = 5,       ///< The operator pinned another camera live.
  End = 6,          ///< The shoot ended.
  /// Another drone came into the live frame: cut at once to a camera clear of them,
  /// however short the shot (a drone in the film spoils it).
  DroneInShot = 7,
};
/// "first", "lost-actor", "degraded", "better", "longest-shot", "pinned", "end", "drone-in-shot".
const char* to_string(CutReason reason);
/// The reason numbered @p value on the wire; nullopt for a number that names none.
std::optional<CutReason> cut_reason(int value);

/// A shot of the film: [start_s, end_s) from camera, with its mean quality.
struct Cut {
  double start_s = 0.0;
  double end_s = 0.0;
  int camera = 0;
  double score = 0.0;
  CutReason ended_by = CutReason::End;
  bool pinned = false;  ///< The operator kept this camera live: no shot-length rule held.
  std::optional<ShotType> type{};  ///< The shot's type at its cut.
  /// Ended early: the camera lost the actor, another drone came into it, or the operator
  /// pinned another camera.
  bool forced() const {
    return ended_by == CutReason::LostActor || ended_by == CutReason::DroneInShot || ended_by == CutReason::Pinned;
  }
};

/// A cut as it happens: the new live camera from t (none: the film is over), and why the
/// shot before it ended.
struct CutEvent {
  double t = 0.0;
  std::optional<int> camera;
  double score = 0.0;                    ///< The new shot's quality at the cut.
  std::optional<ShotType> type{};        ///< The new shot's type.
  CutReason ended_by = CutReason::None;  ///< None: there was no shot before.
  double ended_score = 0.0;              ///< The shot before: its mean quality.
  bool ended_pinned = false;             ///< The shot before: the operator kept it live.
};

class Director {
 public:
  /// Throws std::invalid_argument for shot lengths that are not 0 < min <= max, or time
  /// constants that are not positive.
  explicit Director(DirectorConfig config = {});

  /// The views of every camera at @p t (increasing); returns the live camera, or
  /// nullopt while no camera has seen the actor.
  std::optional<int> update(double t, const std::vector<CameraView>& views);
  /// The operator's override: keep @p camera live from the next update on, whatever
  /// the scores and shot lengths say (nullopt: the director chooses again, the
  /// pinned shot going on until the rules cut it).
  void pin(std::optional<int> camera) { pinned_ = camera; }
  std::optional<int> pinned() const { return pinned_; }
  const DirectorConfig& config() const { return config_; }
  /// Closes the last shot at @p t and returns every shot.
  std::vector<Cut> finish(double t);
  /// The cut the last update() or finish() made, once (nullopt: it made none).
  std::optional<CutEvent> take_cut();
  /// The shots so far (the live one not included).
  const std::vector<Cut>& cuts() const { return cuts_; }

 private:
  /// The camera's score as the director weighs it now, to decide whether to cut: its
  /// quality times its multiplier, and a fraction of that when a drone will spoil it
  /// before a shot's least length.
  double weighted(const CameraView& view) const;
  /// The camera's score to decide whom to cut to: weighted(), and more when it brings a
  /// shot type the cut has not shown lately.
  double preference(const CameraView& view) const;
  /// Whether @p view's shot type is one the cut has not shown within the window before
  /// the last update (the live shot's counts as shown).
  bool brings_new_type(const CameraView& view) const;
  void cut_to(double t, const CameraView& view, CutReason why);
  /// Adds the live camera's quality at this update to the shot's mean.
  void sample_live(const std::vector<CameraView>& views);

  DirectorConfig config_;
  std::vector<double> multiplier_;  // per camera: 1 fresh, decaying while live
  std::optional<int> live_;
  std::optional<int> pinned_;
  bool live_pinned_ = false;  // the live shot was (or is) pinned
  double shot_start_ = 0.0, last_t_ = 0.0, quality_sum_ = 0.0;
  double shot_best_ = 0.0;  // the live camera's best quality in this shot
  std::optional<double> first_seen_;  // when a camera first saw her: the film's opening waits from then
  std::optional<ShotType> shot_type_;  // the live shot's type at its cut
  int quality_samples_ = 0;
  std::vector<Cut> cuts_;
  std::optional<CutEvent> new_cut_;
};

}  // namespace cinemesh
