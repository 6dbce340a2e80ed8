#pragma once
/// @file
/// The HIL bench: it owns simulated time, the world and the actor, steps every
/// drone's airframe, renders each camera at a fixed rate, and judges the flight
/// with ground truth: collisions (the drone crashes), clearances, whether the
/// actor is in frame or occluded, other drones in frame, shot diversity and
/// tracking error. What flies the airframes is not its business: in-process
/// controllers (lock-step by construction) or the onboard processes over ARSDK3.

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/hil/film.hpp"
#include "cinemesh/hil/ground_truth.hpp"
#include "cinemesh/onboard/autopilot.hpp"

#include <nlohmann/json_fwd.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

namespace cinemesh::hil {

/// The flight model as an Airframe, flown directly by an in-process controller,
/// with telemetry sampled as the Bebop would send it.
class LocalAirframe final : public Airframe {
 public:
  LocalAirframe(const BebopModel& model, const Vec3& start, double yaw) : model_(model, start, yaw) {}
  void step(double time, double dt) override;
  BebopState state() const override { return model_.state(); }
  void crash() override { model_.emergency(); }
  BebopFlightModel& model() { return model_; }
  /// The telemetry a controller has by now: GPS at the model's position rate, speed,
  /// attitude and altitude at its attitude rate, flying state and battery at once.
  const Telemetry& telemetry() const { return telemetry_; }

 private:
  BebopFlightModel model_;
  Telemetry telemetry_;
  double next_attitude_ = 0.0;
  double next_position_ = 0.0;
};

/// Rates and rules of the bench.
struct BenchConfig {
  double physics_dt = 0.005;          ///< Flight model step [s].
  double drone_radius = 0.25;         ///< A Bebop 2 fits in a 0.25 m sphere.
  double safety_margin = 0.5;  ///< Clearance a drone's body must keep from obstacles (reported, judged by the suite) [m].
  double visible_drone_range = 40.0;  ///< Another drone farther than this is a speck, not "in frame" [m].
  bool crash_on_collision = true;     ///< A drone that hits something cuts its motors.
  bool render = true;                 ///< Render camera images (off: metrics from geometry only).
  std::filesystem::path video_dir;    ///< If set, each camera's video is written there (camera-N.mp4).
  CameraModel camera;
};

/// One collision, from its first contact.
struct Collision {
  double time = 0.0;
  int drone = 0;
  std::string with;  ///< "tree #3", "drone 2", "actor".
  Vec3 position = Vec3::Zero();  ///< Where the drone was.
};

/// The run's figures (see metrics.json in hil/README.md).
struct BenchMetrics {
  double duration_s = 0.0;                 ///< Simulated time of the shoot (from the take-off to the end).
  double filmed_s = 0.0;                   ///< Simulated time with drones airborne and filming.
  double actor_in_frame_pct = 0.0;         ///< Of airborne camera frames, the actor's centre inside the image.
  double actor_occluded_pct = 0.0;         ///< Of airborne camera frames, the actor in view but hidden by an obstacle.
  double inter_drone_visibility_pct = 0.0; ///< Of airborne camera frames, another drone visible in the image.
  std::vector<Collision> collisions;
  double min_drone_drone_m = 1e9;
  double min_drone_obstacle_m = 1e9;
  double safety_margin_m = 0.0;  ///< BenchConfig::safety_margin, that min_drone_obstacle_m is judged against.
  double mean_camera_separation_deg = 0.0; ///< Angle at the actor between each pair of cameras, averaged.
  double tracking_rms_m = 0.0;             ///< Drone vs its controller's reference while filming.
  double sim_speed = 0.0;                  ///< Simulated seconds per wall second.
  std::uint64_t frames = 0;                ///< Camera frames rendered.
  std::vector<double> drone_in_frame_pct;    ///< Per camera: the actor in frame...
  std::vector<double> drone_occluded_pct;    ///< ... behind an obstacle ...
  std::vector<double> drone_sees_drone_pct;  ///< ... another drone in frame ...
  std::vector<double> drone_tracking_rms_m;  ///< ... and the tracking error.
  /// The film as the stack's director cut it, judged on the rendered cameras (none without rendering).
  std::optional<FilmFigures> film;
};

nlohmann::json to_json(const BenchMetrics& metrics);

class Bench {
 public:
  /// The bench for @p scenario with these airframes (one per drone, in order).
  Bench(const Scenario& scenario, std::vector<std::unique_ptr<Airframe>> airframes, BenchConfig config = {});
  ~Bench();

  /// Advances simulated time by one physics step: airframes, actor, ground truth, cameras.
  void step();
  double time() const { return time_; }

  /// The actor's script starts now (when the team is up); before, the actor stands at its start.
  void start_shoot();
  /// The shoot is over: the actor stays where its script ended, nothing more is judged but
  /// contacts; the film ends.
  void stop_shoot();
  bool shooting() const { return shoot_start_.has_value() && !shoot_end_; }
  /// Time into the actor's script [s] (0 before the shoot).
  double script_time() const;
  ActorState actor() const;
  /// What the truth said of each camera's newest frame (all false before the shoot).
  const std::vector<FrameTruth>& frame_truth() const { return frame_truth_; }
  /// Where the scenario's bystanders are (their body centres), in its order.
  std::vector<Vec3> bystanders() const;
  /// Whom the cameras and the film are judged on from now (in frame, hidden, the live
  /// frame on her): 0 the actor, as at the start; b + 1 the scenario's bystander b, when
  /// the operator picked them. Throws std::out_of_range past the last bystander.
  void judge_person(std::size_t person);
  std::size_t judged_person() const { return judged_person_; }  ///< See judge_person.
  /// Where that person is (body centre).
  Vec3 judged_position() const;
  const ActorScript& script() const { return script_; }

  /// Where drone @p i's controller wants it now (for the tracking error); nothing: not counted.
  void set_reference(int i, std::optional<Vec3> reference);

  int drone_count() const { return static_cast<int>(airframes_.size()); }
  Airframe& airframe(int i) { return *airframes_[static_cast<std::size_t>(i)]; }
  const Airframe& airframe(int i) const { return *airframes_[static_cast<std::size_t>(i)]; }
  /// Drone @p i's latest camera image (empty until its first frame).
  const cv::Mat& frame(int i) const { return frames_[static_cast<std::size_t>(i)]; }
  CameraPose camera_pose(int i) const;
  /// The stack's director cut (on the bench's clock): the film follows it. One that comes
  /// before the film starts (the shoot, this very tick) opens it; after its end, nothing.
  void direct(const CutEvent& cut);
  /// Camera frames rendered so far (every camera's): a new frame set when it grows.
  std::uint64_t frames_rendered() const { return metrics_.frames; }

  /// The figures so far.
  BenchMetrics metrics() const;
  /// Writes metrics.json, topdown.png and paths.csv (the actor's and every drone's
  /// position at each camera frame) into @p dir (closes the videos and ends the film).
  void write_outputs(const std::filesystem::path& dir);

 private:
  void write_paths_csv(const std::filesystem::path& file) const;
  void judge_contacts();
  void shoot_frames();

  const Scenario& scenario_;
  BenchConfig config_;
  ActorScript script_;
  std::vector<ActorScript> bystander_scripts_;  ///< The scenario's bystanders, walking from the shoot's start.
  std::vector<FrameTruth> frame_truth_;          ///< Of each camera's newest frame.
  GroundTruth truth_;
  CameraRenderer renderer_;
  std::vector<std::unique_ptr<Airframe>> airframes_;
  std::vector<cv::Mat> frames_;
  std::vector<cv::VideoWriter> videos_;
  std::vector<std::optional<Vec3>> references_;
  std::vector<std::vector<Vec3>> paths_;  ///< For topdown.png and paths.csv, sampled every frame.
  std::vector<double> path_times_;        ///< The time of each of those samples.
  std::vector<Vec3> actor_path_;
  std::size_t judged_person_ = 0;  ///< See judge_person.
  double time_ = 0.0;
  double next_frame_ = 0.0;
  std::optional<double> shoot_start_;
  std::optional<double> shoot_end_;
  std::chrono::steady_clock::time_point wall_start_;
  // Accumulators.
  std::vector<std::uint64_t> airborne_frames_, in_frame_, occluded_, sees_drone_;
  std::vector<double> tracking_squared_;
  std::vector<std::uint64_t> tracking_samples_;
  double separation_sum_ = 0.0;
  std::uint64_t separation_samples_ = 0;
  std::vector<std::vector<std::string>> touching_;  ///< Current contacts per drone (a collision counts once).
  std::unique_ptr<Film> film_;  ///< From the start of the shoot, when rendering.
  std::optional<CutEvent> early_cut_;  ///< A cut that came before the film started.
  std::optional<FilmFigures> film_figures_;
  BenchMetrics metrics_;
};

}  // namespace cinemesh::hil
