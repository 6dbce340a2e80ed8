#include "cinemesh/hil/bench.hpp"

#include "percent.hpp"

#include "cinemesh/common/occupancy_grid.hpp"
#include "cinemesh/common/topdown_canvas.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace cinemesh::hil {
namespace {

bool airborne(const BebopState& s) {
  return arsdk::piloted(s.flying_state);
}

}  // namespace

void LocalAirframe::step(double time, double dt) {
  model_.step(dt);
  const BebopState& s = model_.state();
  const BebopModel& m = model_.model();
  telemetry_.flying_state = s.flying_state;
  telemetry_.battery_percent = static_cast<int>(std::ceil(s.battery));
  if (time + 1e-9 >= next_attitude_) {
    telemetry_.velocity = s.velocity;
    telemetry_.attitude = Vec3(s.right_tilt, -s.forward_tilt, s.yaw);
    telemetry_.altitude = s.position.z();
    ++telemetry_.altitude_updates;
    next_attitude_ += 1.0 / m.attitude_rate;
  }
  if (time + 1e-9 >= next_position_) {
    telemetry_.position = s.position;
    ++telemetry_.position_fixes;
    next_position_ += 1.0 / m.position_rate;
  }
}

nlohmann::json to_json(const BenchMetrics& m) {
  nlohmann::json collisions = nlohmann::json::array();
  for (const Collision& c : m.collisions) collisions.push_back(
      {{"time_s", c.time}, {"drone", c.drone}, {"with", c.with}, {"position", {c.position.x(), c.position.y(), c.position.z()}}});
  const auto finite_or_null = [](double v) { return v < 1e8 ? nlohmann::json(v) : nlohmann::json(); };
  return {{"duration_s", m.duration_s},
          {"filmed_s", m.filmed_s},
          {"actor_in_frame_pct", m.actor_in_frame_pct},
          {"actor_occluded_pct", m.actor_occluded_pct},
          {"inter_drone_visibility_pct", m.inter_drone_visibility_pct},
          {"collisions", collisions},
          {"min_drone_drone_m", finite_or_null(m.min_drone_drone_m)},
          {"min_drone_obstacle_m", finite_or_null(m.min_drone_obstacle_m)},
          {"safety_margin_m", m.safety_margin_m},
          {"mean_camera_separation_deg", m.mean_camera_separation_deg},
          {"tracking_rms_m", m.tracking_rms_m},
          {"sim_speed", m.sim_speed},
          {"frames", m.frames},
          {"per_camera", [&] {
             nlohmann::json cameras = nlohmann::json::array();
             for (std::size_t i = 0; i < m.drone_in_frame_pct.size(); ++i) {
               cameras.push_back({{"drone", i},
                                  {"actor_in_frame_pct", m.drone_in_frame_pct[i]},
                                  {"actor_occluded_pct", m.drone_occluded_pct[i]},
                                  {"other_drone_in_frame_pct", m.drone_sees_drone_pct[i]},
                                  {"tracking_rms_m", m.drone_tracking_rms_m[i]}});
             }
             return cameras;
           }()},
          {"shots", m.film ? nlohmann::json(m.film->cuts.size()) : nlohmann::json()},
          {"live_actor_visible_pct", m.film ? nlohmann::json(m.film->live_actor_visible_pct) : nlohmann::json()},
          {"live_other_drone_pct", m.film ? nlohmann::json(m.film->live_other_drone_pct) : nlohmann::json()},
          {"forced_cuts", m.film ? nlohmann::json(m.film->forced_cuts) : nlohmann::json()},
          {"shots_off_length", m.film ? nlohmann::json(m.film->shots_off_length) : nlohmann::json()},
          {"shot_lengths_s", m.film ? [&] {
             nlohmann::json lengths = nlohmann::json::array();
             for (const Cut& c : m.film->cuts) lengths.push_back(std::round(100.0 * (c.end_s - c.start_s)) / 100.0);
             return lengths;
           }() : nlohmann::json()},
          {"shot_length_cv", m.film ? nlohmann::json(m.film->shot_length_cv) : nlohmann::json()},
          {"shot_types_per_minute", m.film ? nlohmann::json(m.film->shot_types_per_minute) : nlohmann::json()},
          {"shot_types", m.film ? [&] {
             nlohmann::json types = nlohmann::json::array();
             for (const Cut& c : m.film->cuts) types.push_back(c.type ? to_string(*c.type) : "unknown");
             return types;
           }() : nlohmann::json()},
          {"cut_reasons", m.film ? [&] {
             nlohmann::json reasons = nlohmann::json::object();
             for (const Cut& c : m.film->cuts) reasons[to_string(c.ended_by)] = reasons.value(to_string(c.ended_by), 0) + 1;
             return reasons;
           }() : nlohmann::json()}};
}

Bench::Bench(const Scenario& scenario, std::vector<std::unique_ptr<Airframe>> airframes, BenchConfig config)
    : scenario_(scenario),
      config_(std::move(config)),
      script_(scenario.actor, scenario.duration),
      bystander_scripts_([&] {
        std::vector<ActorScript> scripts;
        for (const ActorSpec& b : scenario.bystanders) scripts.emplace_back(b, scenario.duration);
        return scripts;
      }()),
      truth_(scenario.obstacles),
      renderer_(config_.camera, scenario.obstacles),
      airframes_(std::move(airframes)),
      wall_start_(std::chrono::steady_clock::now()) {
  const std::size_t n = airframes_.size();
  frames_.resize(n);
  videos_.resize(n);
  references_.resize(n);
  paths_.resize(n);
  airborne_frames_.assign(n, 0);
  in_frame_.assign(n, 0);
  occluded_.assign(n, 0);
  sees_drone_.assign(n, 0);
  tracking_squared_.assign(n, 0.0);
  tracking_samples_.assign(n, 0);
  touching_.resize(n);
  if (!config_.video_dir.empty()) std::filesystem::create_directories(config_.video_dir);
}

Bench::~Bench() = default;

void Bench::start_shoot() {
  if (shoot_start_) return;
  shoot_start_ = time_;
  if (config_.render) {
    film_ = std::make_unique<Film>(config_.video_dir, drone_count(), scenario_.camera.frame_rate,
                                   cv::Size(config_.camera.width, config_.camera.height), scenario_.director);
    if (early_cut_) {
      early_cut_->t = time_;
      film_->cut(*early_cut_);
    }
  }
  early_cut_.reset();
}

void Bench::stop_shoot() {
  if (!shooting()) return;
  shoot_end_ = time_;
  if (film_) film_figures_ = film_->finish(time_);
  film_.reset();
}

double Bench::script_time() const {
  if (!shoot_start_) return 0.0;
  return (shoot_end_ ? *shoot_end_ : time_) - *shoot_start_;
}

ActorState Bench::actor() const { return script_.state_at(script_time()); }

std::vector<Vec3> Bench::bystanders() const {
  std::vector<Vec3> where;
  for (const ActorScript& script : bystander_scripts_) where.push_back(script.state_at(script_time()).position);
  return where;
}

void Bench::judge_person(std::size_t person) {
  if (person > bystander_scripts_.size()) {
    throw std::out_of_range("Bench::judge_person: person " + std::to_string(person) + " of " +
                            std::to_string(bystander_scripts_.size() + 1));
  }
  judged_person_ = person;
}

Vec3 Bench::judged_position() const {
  return judged_person_ == 0 ? actor().position : bystander_scripts_[judged_person_ - 1].state_at(script_time()).position;
}

void Bench::set_reference(int i, std::optional<Vec3> reference) { references_[static_cast<std::size_t>(i)] = std::move(reference); }

void Bench::direct(const CutEvent& cut) {
  if (film_) {
    film_->cut(cut);
  } else if (!shoot_start_) {
    early_cut_ = cut;
  }
}

CameraPose Bench::camera_pose(int i) const {
  const BebopState s = airframes_[static_cast<std::size_t>(i)]->state();
  return CameraPose{s.position, s.yaw, s.camera_tilt, s.camera_pan};
}

void Bench::step() {
  time_ += config_.physics_dt;
  for (auto& airframe : airframes_) airframe->step(time_, config_.physics_dt);
  judge_contacts();
  if (time_ + 1e-9 >= next_frame_) {
    shoot_frames();
    next_frame_ += 1.0 / scenario_.camera.frame_rate;
  }
}

void Bench::judge_contacts() {
  const ActorState actor = this->actor();
  const VerticalCylinder actor_body{actor.position - Vec3(0, 0, scenario_.actor.height / 2.0), scenario_.actor.radius,
                                    scenario_.actor.height};
  std::vector<BebopState> states;
  for (const auto& airframe : airframes_) states.push_back(airframe->state());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const BebopState& s = states[i];
    std::vector<std::string> contacts;
    // On the ground (landed or crashed) a drone touches nothing the bench cares about.
    if (s.position.z() > 0.05) {
      const Sphere body{s.position, config_.drone_radius};
      metrics_.min_drone_obstacle_m = std::min(metrics_.min_drone_obstacle_m, truth_.nearest_obstacle(body).distance);
      contacts = truth_.collisions(body);
      for (std::size_t j = 0; j < states.size(); ++j) {
        if (j == i || states[j].position.z() <= 0.05) continue;
        const double d = (s.position - states[j].position).norm() - 2.0 * config_.drone_radius;
        if (j > i) metrics_.min_drone_drone_m = std::min(metrics_.min_drone_drone_m, d);
        if (d < 0.0) contacts.push_back("drone " + std::to_string(j));
      }
      if (intersects(actor_body, body)) contacts.emplace_back("actor");
    }
    for (const std::string& with : contacts) {
      const bool new_contact = std::find(touching_[i].begin(), touching_[i].end(), with) == touching_[i].end();
      if (!new_contact) continue;
      metrics_.collisions.push_back(Collision{time_, static_cast<int>(i), with, s.position});
      if (config_.crash_on_collision) airframes_[i]->crash();
    }
    touching_[i] = std::move(contacts);
    if (references_[i] && airborne(s) && shooting()) {
      tracking_squared_[i] += (s.position - *references_[i]).squaredNorm();
      ++tracking_samples_[i];
    }
  }
}

void Bench::shoot_frames() {
  const ActorState actor = this->actor();
  // Everyone in the scene as the cameras draw them: her (look 0), then the bystanders.
  DynamicScene everyone;
  everyone.actor = person_pose(actor, scenario_.actor.height, script_time(), 0);
  for (std::size_t b = 0; b < bystander_scripts_.size(); ++b) {
    everyone.bystanders.push_back(person_pose(bystander_scripts_[b].state_at(script_time()), scenario_.bystanders[b].height,
                                            script_time() + 0.37 * static_cast<double>(b + 1), static_cast<int>(b + 1)));
  }
  std::vector<BebopState> states;
  for (const auto& airframe : airframes_) states.push_back(airframe->state());
  path_times_.push_back(time_);
  actor_path_.push_back(actor.position);
  std::vector<FrameTruth> truth(states.size());
  const Vec3 judged = judged_position();
  for (std::size_t i = 0; i < states.size(); ++i) {
    paths_[i].push_back(states[i].position);
    const CameraPose pose{states[i].position, states[i].yaw, states[i].camera_tilt, states[i].camera_pan};
    DynamicScene scene = everyone;
    for (std::size_t j = 0; j < states.size(); ++j) {
      if (j != i) scene.drones.push_back(states[j].position);
    }
    if (config_.render) {
      renderer_.render(pose, scene, frames_[i]);
      airframes_[i]->camera_frame(frames_[i]);
      ++metrics_.frames;
      if (!config_.video_dir.empty()) {
        if (!videos_[i].isOpened()) {
          const std::filesystem::path file = config_.video_dir / ("camera-" + std::to_string(i) + ".mp4");
          videos_[i].open(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), scenario_.camera.frame_rate,
                          cv::Size(config_.camera.width, config_.camera.height));
          if (!videos_[i].isOpened()) throw std::runtime_error("cannot write video " + file.string());
        }
        videos_[i].write(frames_[i]);
      }
    }
    if (!airborne(states[i]) || !shooting()) continue;
    ++airborne_frames_[i];
    if (in_view(config_.camera, pose, judged)) {
      ++in_frame_[i];
      if (truth_.occluded(pose.position, judged)) {
        ++occluded_[i];
      } else {
        truth[i].actor_visible = true;
      }
    }
    for (std::size_t j = 0; j < states.size(); ++j) {
      if (j == i) continue;
      const Vec3& other = states[j].position;
      if ((other - pose.position).norm() <= config_.visible_drone_range && in_view(config_.camera, pose, other) &&
          !truth_.occluded(pose.position, other)) {
        ++sees_drone_[i];
        truth[i].other_drone_visible = true;
        break;
      }
    }
    for (std::size_t j = i + 1; j < states.size(); ++j) {
      if (!airborne(states[j])) continue;
      const Vec3 a = states[i].position - judged;
      const Vec3 b = states[j].position - judged;
      if (a.norm() < 1e-6 || b.norm() < 1e-6) continue;
      separation_sum_ += rad_to_deg(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
      ++separation_samples_;
    }
  }
  if (film_ && shooting()) film_->add(time_, frames_, truth);
  frame_truth_ = std::move(truth);
}

BenchMetrics Bench::metrics() const {
  BenchMetrics m = metrics_;
  m.duration_s = time_;
  m.filmed_s = script_time();
  m.safety_margin_m = config_.safety_margin;
  std::uint64_t frames = 0, in_frame = 0, occluded = 0, sees = 0, samples = 0;
  double squared = 0.0;
  for (std::size_t i = 0; i < airframes_.size(); ++i) {
    frames += airborne_frames_[i];
    in_frame += in_frame_[i];
    occluded += occluded_[i];
    sees += sees_drone_[i];
    squared += tracking_squared_[i];
    samples += tracking_samples_[i];
    m.drone_in_frame_pct.push_back(percent(in_frame_[i], airborne_frames_[i]));
    m.drone_occluded_pct.push_back(percent(occluded_[i], airborne_frames_[i]));
    m.drone_sees_drone_pct.push_back(percent(sees_drone_[i], airborne_frames_[i]));
    m.drone_tracking_rms_m.push_back(
        tracking_samples_[i] == 0 ? 0.0 : std::sqrt(tracking_squared_[i] / static_cast<double>(tracking_samples_[i])));
  }
  m.actor_in_frame_pct = percent(in_frame, frames);
  m.actor_occluded_pct = percent(occluded, frames);
  m.inter_drone_visibility_pct = percent(sees, frames);
  m.tracking_rms_m = samples == 0 ? 0.0 : std::sqrt(squared / static_cast<double>(samples));
  m.mean_camera_separation_deg = separation_samples_ == 0 ? 0.0 : separation_sum_ / static_cast<double>(separation_samples_);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  m.sim_speed = wall > 0.0 ? time_ / wall : 0.0;
  m.film = film_figures_;
  return m;
}

void Bench::write_paths_csv(const std::filesystem::path& file) const {
  std::ofstream csv(file);
  csv << "t,actor_x,actor_y,actor_z";
  for (std::size_t i = 0; i < paths_.size(); ++i) csv << ",drone" << i << "_x,drone" << i << "_y,drone" << i << "_z";
  csv << "\n" << std::fixed << std::setprecision(3);
  for (std::size_t k = 0; k < path_times_.size(); ++k) {
    csv << path_times_[k];
    const auto put = [&](const Vec3& p) { csv << ',' << p.x() << ',' << p.y() << ',' << p.z(); };
    put(actor_path_[k]);
    for (const std::vector<Vec3>& path : paths_) put(path[k]);
    csv << "\n";
  }
}

void Bench::write_outputs(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (cv::VideoWriter& video : videos_) video.release();
  if (film_) film_figures_ = film_->finish(time_);  // a run that ended during the shoot
  film_.reset();
  std::ofstream(dir / "metrics.json") << to_json(metrics()).dump(2) << "\n";
  write_paths_csv(dir / "paths.csv");
  TopDownCanvas canvas(scenario_.world.bounds);
  canvas.draw_occupancy(rasterize(scenario_.obstacles, scenario_.world.bounds, scenario_.world.resolution));
  canvas.draw_path(actor_path_, cv::Scalar(0, 0, 0), 3);
  canvas.add_legend("actor", cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    const cv::Scalar colour = TopDownCanvas::palette(static_cast<int>(i));
    canvas.draw_path(paths_[i], colour, 2);
    if (!paths_[i].empty()) canvas.draw_ring(paths_[i].back(), colour);
    canvas.add_legend("drone " + std::to_string(i), colour);
  }
  for (const Collision& c : metrics_.collisions) canvas.draw_dot(c.position, cv::Scalar(0, 0, 255), 6);
  if (!metrics_.collisions.empty()) canvas.add_legend("collision", cv::Scalar(0, 0, 255));
  canvas.set_title(scenario_.name + ": flown paths (HIL bench)");
  canvas.save(dir / "topdown.png");
}

}  // namespace cinemesh::hil
