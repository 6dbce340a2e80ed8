#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/shot_settings.hpp"

#include "cinemesh/common/actor_script.hpp"
#include "yaml_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace cinemesh {
namespace {

using detail::YamlFields;

constexpr double kFar = 1.0e4;          // largest coordinate accepted [m]
constexpr double kMaxVoxels = 64.0e6;   // a larger world grid is almost surely a typo

// The drones' starts (see DronesSpec).
constexpr double kDroneBodyRadius = 0.25;     // a Bebop 2 fits in a 0.25 m sphere (the bench's drone_radius)
constexpr double kActorClearance = 1.0;       // beyond her radius: nobody takes off or hovers on the actor
constexpr double kMinStartSeparation = 2.0;   // between two drones' starts [m]
constexpr double kRingStartSeparation = 3.0;  // what a further drone keeps where there is room [m]
constexpr double kRingObstacleClearance = 2.0;
constexpr int kRingCandidates = 400;          // places tried for one further drone before giving up

std::string location(int line, int column) {
  if (line < 0) return "";
  return ":" + std::to_string(line) + ":" + std::to_string(column);
}

// A key given twice in one mapping: yaml-cpp keeps both and a lookup finds the first, so
// the second would be dropped without a word.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& source) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) refuse_duplicate_keys(node[i], path + "[" + std::to_string(i) + "]", source);
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, int>> seen;  // each key and its line
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) continue;  // YamlFields names a key that is not text
    const std::string& key = entry.first.Scalar();
    const int line = entry.first.Mark().line + 1;
    const std::string key_path = path.empty() ? key : path + "." + key;
    const auto first = std::find_if(seen.begin(), seen.end(), [&](const auto& k) { return k.first == key; });
    if (first != seen.end()) {
      throw ScenarioError(source, key_path, "given twice, on line " + std::to_string(first->second) + " and again here",
                          line, entry.first.Mark().column + 1);
    }
    seen.emplace_back(key, line);
    refuse_duplicate_keys(entry.second, key_path, source);
  }
}

std::string point_text(const Vec3& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

std::string point_text(const Vec2& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

std::string metres(double value) {
  std::ostringstream out;
  out << value << " m";
  return out.str();
}

void require_inside(YamlFields& fields, const std::string& key, const Vec3& p, const AlignedBox& bounds) {
  if (!bounds.contains(p)) fields.fail(key, "point " + point_text(p) + " lies outside world.bounds");
}

// As the YAML has it: "obstacle #3 (box)" is obstacles[3].
std::string obstacle_name(const Scenario& scenario, std::size_t index) {
  return "obstacle #" + std::to_string(index) + " (" + scenario.obstacles[index].kind + ")";
}

// How near the vertical segment from @p bottom up to @p top_z comes to @p part. Every part is a
// vertical prism (box, cylinder) or a sphere, so the segment's point at the height of the part's
// middle, clamped to the segment, is its point nearest to the part.
double column_distance(const ConvexPart& part, const Vec3& bottom, double top_z) {
  const AlignedBox extent = bounding_box(part);
  const Vec3 q(bottom.x(), bottom.y(), std::clamp((extent.min.z() + extent.max.z()) / 2.0, bottom.z(), top_z));
  return (closest_point(part, q) - q).norm();
}

// "inside obstacle #3 (box)", or how near it comes when within a drone's body of it.
std::string obstacle_contact(const Scenario& scenario, std::size_t index, double distance) {
  if (distance <= 0.0) return "inside " + obstacle_name(scenario, index);
  return metres(distance) + " from " + obstacle_name(scenario, index) + ", within a drone's body radius (" +
         metres(kDroneBodyRadius) + ")";
}

// Why drone @p drone may not start at @p start, or nothing: the rules of DronesSpec that need
// no other drone. It takes off at (x, y, 0) and climbs straight up to the start.
std::optional<std::string> start_problem(const Scenario& scenario, int drone, const Vec3& start) {
  const std::string who = "drone " + std::to_string(drone);
  const std::string at = who + "'s start " + point_text(start);
  if (!scenario.world.bounds.contains(start)) return at + " lies outside world.bounds";
  if (start.z() < 0.0) return at + " is below the ground (z < 0)";
  if (start.z() < scenario.planner.min_altitude) {
    return at + " is below planner.min_altitude (" + metres(scenario.planner.min_altitude) + ")";
  }
  const Vec2 actor = scenario.actor.start;
  const double from_actor = (start.head<2>() - actor).norm();
  const double actor_clearance = scenario.actor.radius + kActorClearance;
  if (from_actor < actor_clearance) {  // at any height: she stands there at the start
    return at + " is on the actor: " + metres(from_actor) + " across from her start " + point_text(actor) +
           ", closer than her radius + " + metres(kActorClearance) + " (" + metres(actor_clearance) + ")";
  }
  // Nearest of the obstacle's parts, by @p distance_to_part.
  const auto nearest = [&](std::size_t index, const auto& distance_to_part) {
    double d = kFar;
    for (const ConvexPart& part : scenario.obstacles[index].parts) d = std::min(d, distance_to_part(part));
    return d;
  };
  const Vec3 takeoff(start.x(), start.y(), 0.0);
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
    const double d = nearest(i, [&](const ConvexPart& part) { return (closest_point(part, start) - start).norm(); });
    if (d < kDroneBodyRadius) return at + " is " + obstacle_contact(scenario, i, d);
  }
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
    const double d =
        nearest(i, [&](const ConvexPart& part) { return (closest_point(part, takeoff) - takeoff).norm(); });
    if (d < kDroneBodyRadius) {
      return who + "'s take-off spot " + point_text(takeoff) + ", under its start " + point_text(start) + ", is " +
             obstacle_contact(scenario, i, d);
    }
  }
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
    const double d = nearest(i, [&](const ConvexPart& part) { return column_distance(part, takeoff, start.z()); });
    if (d < kDroneBodyRadius) {
      return who + "'s climb from its take-off spot " + point_text(takeoff) + " to its start " + point_text(start) +
             " passes " + (d <= 0.0 ? "through " + obstacle_name(scenario, i) : obstacle_contact(scenario, i, d));
    }
  }
  return std::nullopt;
}

// Where the walk of @p person (her column: radius and height) first takes her into an
// obstacle: refused, naming the leg; @p key names her ("actor", "bystanders[1]"). Sampled
// every half radius along each leg.
void check_walk(const Scenario& scenario, const ActorSpec& person, const std::string& key) {
  if (person.mode != ActorSpec::Mode::Script) return;  // an erratic run goes where its seed says
  const double step = std::max(0.05, person.radius / 2.0);
  const auto refuse_at = [&](const Vec2& p, const std::string& where) {
    for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
      for (const ConvexPart& part : scenario.obstacles[i].parts) {
        if (column_distance(part, Vec3(p.x(), p.y(), 0.0), person.height) < person.radius) {
          throw ScenarioError(scenario.source, key + where,
                              "her body (radius " + metres(person.radius) + ", " + metres(person.height) +
                                  " tall) at " + point_text(p) + " is inside " + obstacle_name(scenario, i));
        }
      }
    }
  };
  refuse_at(person.start, ".start");
  Vec2 from = person.start;
  for (std::size_t leg = 0; leg < person.path.size(); ++leg) {
    const Vec2 to = person.path[leg].to;
    const double length = (to - from).norm();
    const auto samples = static_cast<int>(std::ceil(length / step));
    const std::string where = ".path[" + std::to_string(leg) + "]";
    for (int k = 1; k <= samples; ++k) refuse_at(from + (to - from) * (static_cast<double>(k) / samples), where);
    from = to;
  }
}

// Why drone @p drone may not start at @p start beside the drones before it, or nothing.
std::optional<std::string> separation_problem(const std::vector<Vec3>& others, int drone, const Vec3& start) {
  for (std::size_t j = 0; j < others.size(); ++j) {
    const double d = (others[j] - start).norm();
    if (d < kMinStartSeparation) {
      return "drone " + std::to_string(drone) + "'s start " + point_text(start) + " is " + metres(d) +
             " from drone " + std::to_string(j) + "'s start " + point_text(others[j]) + ", closer than " +
             metres(kMinStartSeparation);
    }
  }
  return std::nullopt;
}

// Refuses a listed start that breaks a rule of DronesSpec, naming its entry (drones.start[i])
// at the entry's own line, as YamlFields does for keys. Needs the planner's min_altitude.
void check_listed_starts(const Scenario& scenario, const YAML::Node& start_list) {
  const std::vector<Vec3>& starts = scenario.drones.starts;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const int drone = static_cast<int>(i);
    std::optional<std::string> problem = start_problem(scenario, drone, starts[i]);
    if (!problem) {
      problem = separation_problem(std::vector<Vec3>(starts.begin(), starts.begin() + drone), drone, starts[i]);
    }
    if (!problem) continue;
    const YAML::Mark mark = start_list[i].Mark();
    throw ScenarioError(scenario.source, "drones.start[" + std::to_string(i) + "]", *problem,
                        mark.line >= 0 ? mark.line + 1 : -1, mark.line >= 0 ? mark.column + 1 : -1);
  }
}

WorldSpec read_world(YamlFields world) {
  WorldSpec spec;
  YamlFields bounds = world.mapping("bounds");
  if (!world.has("bounds")) world.fail("bounds", "required key is missing (min: [x, y, z], max: [x, y, z])");
  spec.bounds.min = bounds.vec3("min");
  spec.bounds.max = bounds.vec3("max");
  for (int axis = 0; axis < 3; ++axis) {
    if (!(spec.bounds.min[axis] < spec.bounds.max[axis])) bounds.fail("max", "each coordinate must exceed min's");
    if (std::abs(spec.bounds.min[axis]) > kFar || std::abs(spec.bounds.max[axis]) > kFar) {
      bounds.fail("max", "coordinates beyond 10 km are not supported");
    }
  }
  if (spec.bounds.min.z() > 0.0) bounds.fail("min", "the world must include the ground (min z <= 0)");
  bounds.reject_unknown_keys();
  spec.resolution = world.number("resolution", spec.resolution, 0.05, 5.0);
  spec.ceiling = world.number("ceiling", spec.bounds.max.z(), 1.0, spec.bounds.max.z());
  if (world.has("origin")) {
    YamlFields origin = world.mapping("origin");
    spec.origin.latitude = origin.number("latitude", spec.origin.latitude, -89.0, 89.0);
    spec.origin.longitude = origin.number("longitude", spec.origin.longitude, -180.0, 180.0);
    spec.origin.altitude = origin.number("altitude", spec.origin.altitude, -500.0, 9000.0);
    origin.reject_unknown_keys();
  }
  const Vec3 extent = spec.bounds.max - spec.bounds.min;
  const double voxels = std::ceil(extent.x() / spec.resolution) * std::ceil(extent.y() / spec.resolution) *
                        std::ceil(extent.z() / spec.resolution);
  if (voxels > kMaxVoxels) {
    world.fail("resolution", "the world would need " + std::to_string(static_cast<long long>(voxels)) +
                                 " voxels (limit 64 million): use a coarser resolution or smaller bounds");
  }
  world.reject_unknown_keys();
  return spec;
}

Obstacle read_obstacle(YamlFields& o) {
  Obstacle obstacle;
  obstacle.kind = o.required_choice("type", {"box", "cylinder", "tree", "wall"});
  obstacle.occupancy = o.number("occupancy", 1.0, 0.01, 1.0);
  if (obstacle.kind == "box") {
    OrientedBox box;
    box.center = o.vec3("center");
    const Vec3 size = o.vec3("size");
    if ((size.array() <= 0.0).any()) o.fail("size", "every edge must be positive");
    box.half_size = size / 2.0;
    box.yaw = o.degrees("yaw_deg", 0.0, -360.0, 360.0);
    obstacle.parts.emplace_back(box);
  } else if (obstacle.kind == "cylinder") {
    const Vec2 base = o.vec2("base");
    VerticalCylinder cylinder;
    cylinder.radius = o.required_number("radius", 0.01, 100.0);
    cylinder.height = o.required_number("height", 0.01, 1000.0);
    cylinder.base = Vec3(base.x(), base.y(), o.number("base_z", 0.0, -kFar, kFar));
    obstacle.parts.emplace_back(cylinder);
  } else if (obstacle.kind == "tree") {
    const Vec2 base = o.vec2("base");
    VerticalCylinder trunk;
    trunk.radius = o.number("trunk_radius", 0.15, 0.01, 5.0);
    trunk.height = o.required_number("trunk_height", 0.1, 100.0);
    trunk.base = Vec3(base.x(), base.y(), 0.0);
    Sphere crown;
    crown.radius = o.required_number("crown_radius", 0.1, 50.0);
    crown.center = Vec3(base.x(), base.y(), trunk.height);
    obstacle.parts.emplace_back(trunk);
    obstacle.parts.emplace_back(crown);
  } else {  // wall: a thin box between two ground points
    const Vec2 from = o.vec2("from");
    const Vec2 to = o.vec2("to");
    const double length = (to - from).norm();
    if (length < 1e-6) o.fail("to", "a wall needs two distinct end points");
    OrientedBox box;
    const double thickness = o.number("thickness", 0.3, 0.01, 50.0);
    const double height = o.required_number("height", 0.01, 1000.0);
    const Vec2 mid = (from + to) / 2.0;
    box.center = Vec3(mid.x(), mid.y(), height / 2.0);
    box.half_size = Vec3(length / 2.0, thickness / 2.0, height / 2.0);
    box.yaw = std::atan2(to.y() - from.y(), to.x() - from.x());
    obstacle.parts.emplace_back(box);
  }
  o.reject_unknown_keys();
  return obstacle;
}

ActorSpec read_actor(YamlFields actor, const AlignedBox& bounds) {
  ActorSpec spec;
  spec.height = actor.number("height", spec.height, 0.2, 5.0);
  spec.radius = actor.number("radius", spec.radius, 0.05, 5.0);
  spec.start = actor.vec2("start");
  require_inside(actor, "start", Vec3(spec.start.x(), spec.start.y(), bounds.min.z()), bounds);
  spec.start_heading = actor.degrees("start_heading_deg", 0.0, -360.0, 360.0);
  const bool scripted = actor.has("path");
  const bool erratic = actor.has("erratic");
  if (scripted == erratic) actor.fail("path", "give exactly one of 'path' (scripted walk) or 'erratic'");
  if (scripted) {
    spec.mode = ActorSpec::Mode::Script;
    for (YamlFields& leg_fields : actor.list_of_mappings("path")) {
      ActorLeg leg;
      leg.to = leg_fields.vec2("to");
      require_inside(leg_fields, "to", Vec3(leg.to.x(), leg.to.y(), bounds.min.z()), bounds);
      leg.speed = leg_fields.number("speed", leg.speed, 0.05, 15.0);
      leg.pause = leg_fields.number("pause", 0.0, 0.0, 3600.0);
      leg_fields.reject_unknown_keys();
      spec.path.push_back(leg);
    }
    if (spec.path.empty()) actor.fail("path", "needs at least one leg ({to: [x, y], speed: m/s})");
  } else {
    spec.mode = ActorSpec::Mode::Erratic;
    YamlFields e = actor.mapping("erratic");
    ErraticSpec& r = spec.erratic;
    r.seed = static_cast<std::uint64_t>(e.integer("seed", 1, 0, 2147483647));
    std::tie(r.min_speed, r.max_speed) = e.range("speed", {r.min_speed, r.max_speed}, 0.05, 15.0);
    std::tie(r.min_interval, r.max_interval) = e.range("turn_interval", {r.min_interval, r.max_interval}, 0.1, 60.0);
    YamlFields region = e.mapping("region");
    if (!e.has("region")) e.fail("region", "required key is missing (min: [x, y], max: [x, y])");
    r.region_min = region.vec2("min");
    r.region_max = region.vec2("max");
    if (!(r.region_min.array() < r.region_max.array()).all()) region.fail("max", "each coordinate must exceed min's");
    require_inside(region, "min", Vec3(r.region_min.x(), r.region_min.y(), bounds.min.z()), bounds);
    require_inside(region, "max", Vec3(r.region_max.x(), r.region_max.y(), bounds.min.z()), bounds);
    if (!(spec.start.array() >= r.region_min.array()).all() || !(spec.start.array() <= r.region_max.array()).all()) {
      actor.fail("start", "the erratic actor must start inside erratic.region");
    }
    region.reject_unknown_keys();
    e.reject_unknown_keys();
  }
  actor.reject_unknown_keys();
  return spec;
}

PriorSpec read_prior(YamlFields& p) {
  PriorSpec prior;
  const std::string type = p.required_choice("type", {"no_overhead", "action_line", "preferred_distance", "region"});
  prior.weight = p.number("weight", 1.0, 0.0, kMaxWeight);
  if (type == "no_overhead") {
    prior.kind = PriorSpec::Kind::NoOverhead;
    prior.max_phi = p.degrees("max_phi_deg", prior.max_phi, kMinNoOverheadDeg, kMaxNoOverheadDeg);
  } else if (type == "action_line") {
    prior.kind = PriorSpec::Kind::ActionLine;
    prior.side = p.choice("side", "left", {"left", "right"}) == "left" ? 1 : -1;
  } else if (type == "preferred_distance") {
    prior.kind = PriorSpec::Kind::PreferredDistance;
    prior.distance = p.required_number("distance", kMinPreferredDistance, kMaxPreferredDistance);
  } else {
    prior.kind = PriorSpec::Kind::Region;
    const auto theta = p.range("theta_deg", {-180.0, 180.0}, -360.0, 360.0);
    const auto phi = p.range("phi_deg", {0.0, 90.0}, 0.0, 180.0);
    const auto rho = p.range("rho", {0.0, 1000.0}, 0.0, 1000.0);
    prior.theta_from = deg_to_rad(theta.first);
    prior.theta_to = deg_to_rad(theta.second);
    prior.phi_from = deg_to_rad(phi.first);
    prior.phi_to = deg_to_rad(phi.second);
    prior.rho_from = rho.first;
    prior.rho_to = rho.second;
  }
  p.reject_unknown_keys();
  return prior;
}

PlannerConfig read_planner(YamlFields planner) {
  PlannerConfig config;
  {
    YamlFields l = planner.mapping("lattice");
    LatticeConfig& lattice = config.lattice;
    lattice.n_theta = l.integer("n_theta", lattice.n_theta, 3, 256);
    lattice.n_phi = l.integer("n_phi", lattice.n_phi, 1, 128);
    lattice.n_rho = l.integer("n_rho", lattice.n_rho, 1, 128);
    std::tie(lattice.rho_min, lattice.rho_max) = l.range("rho", {lattice.rho_min, lattice.rho_max}, 0.1, 500.0);
    const auto phi = l.range("phi_deg", {rad_to_deg(lattice.phi_min), rad_to_deg(lattice.phi_max)}, 0.0, 90.0);
    lattice.phi_min = deg_to_rad(phi.first);
    lattice.phi_max = deg_to_rad(phi.second);
    lattice.steps = l.integer("steps", lattice.steps, 1, 100);
    lattice.step_dt = l.number("step_dt", lattice.step_dt, 0.05, 60.0);
    lattice.neighbour_radius = l.integer("neighbour_radius", lattice.neighbour_radius, 1, 8);
    lattice.follow_heading = l.choice("frame", "world", {"world", "heading"}) == "heading";
    l.reject_unknown_keys();
  }
  {
    YamlFields w = planner.mapping("weights");
    CostWeights& weights = config.weights;
    weights.diversity = w.number("diversity", weights.diversity, 0.0, kMaxWeight);
    weights.collision = w.number("collision", weights.collision, 0.0, kMaxWeight);
    weights.visibility = w.number("visibility", weights.visibility, 0.0, kMaxWeight);
    weights.obstacle = w.number("obstacle", weights.obstacle, 0.0, kMaxWeight);
    weights.occlusion = w.number("occlusion", weights.occlusion, 0.0, kMaxWeight);
    weights.prior = w.number("prior", weights.prior, 0.0, kMaxWeight);
    w.reject_unknown_keys();
  }
  std::tie(config.diversity_d_min, config.diversity_d_max) =
      planner.range("diversity_distance", {config.diversity_d_min, config.diversity_d_max}, 0.0, 1000.0);
  std::tie(config.collision_d_min, config.collision_d_max) =
      planner.range("collision_distance", {config.collision_d_min, config.collision_d_max}, 0.0, 1000.0);
  config.fov_horizontal = planner.degrees("fov_horizontal_deg", config.fov_horizontal, 1.0, 170.0);
  config.fov_vertical = planner.degrees("fov_vertical_deg", config.fov_vertical, 1.0, 170.0);
  config.visibility_margin = planner.degrees("visibility_margin_deg", config.visibility_margin, 0.0, 30.0);
  config.spread_margin_max = planner.degrees("spread_margin_max_deg", config.spread_margin_max, 0.0, 30.0);
  config.obstacle_radius = planner.number("obstacle_radius", config.obstacle_radius, 0.0, 20.0);
  config.occlusion_step = planner.number("occlusion_step", config.occlusion_step, 0.0, 5.0);
  if (config.occlusion_step > 0.0 && config.occlusion_step < 0.01) {
    planner.fail("occlusion_step", "must be 0 (the voxel size) or at least 0.01 m");
  }
  config.min_altitude = planner.number("min_altitude", config.min_altitude, 0.0, 500.0);
  config.orbit_weight = planner.number("orbit_weight", config.orbit_weight, 0.0, 1000.0);
  config.orbit_rate = planner.degrees("orbit_rate_deg_s", config.orbit_rate, -30.0, 30.0);
  config.dolly_weight = planner.number("dolly_weight", config.dolly_weight, 0.0, 1000.0);
  config.dolly_period = planner.number("dolly_period_s", config.dolly_period, 4.0, 3600.0);
  config.shot_change_weight = planner.number("shot_change_weight", config.shot_change_weight, 0.0, 1000.0);
  config.shot_change_time = planner.number("shot_change_time_s", config.shot_change_time, 1.0, 3600.0);
  config.shot_change_min_drones = planner.integer("shot_change_min_drones", config.shot_change_min_drones, 1, 1000);
  config.check_moves = planner.boolean("check_moves", config.check_moves);
  config.refine = planner.boolean("refine", config.refine);
  config.refine_max_rounds = planner.integer("refine_max_rounds", config.refine_max_rounds, 1, 1000);
  for (YamlFields& prior : planner.list_of_mappings("priors")) config.priors.push_back(read_prior(prior));
  for (const PriorSpec& prior : config.priors) {
    const bool heading_relative = prior.kind == PriorSpec::Kind::ActionLine || prior.kind == PriorSpec::Kind::Region;
    if (heading_relative && !config.lattice.follow_heading) {
      planner.fail("priors", "action_line and region priors are relative to the actor's heading: they need lattice.frame: heading");
    }
  }
  planner.reject_unknown_keys();
  return config;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, std::string key, std::string reason, int line, int column)
    : std::runtime_error(file + location(line, column) + ": " + key + ": " + reason),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, "(syntax)", e.msg, e.mark.line >= 0 ? e.mark.line + 1 : -1,
                        e.mark.column >= 0 ? e.mark.column + 1 : -1);
  }
  if (!root || root.IsNull()) throw ScenarioError(source, "(top level)", "the file is empty");
  refuse_duplicate_keys(root, "", source);
  auto file = std::make_shared<const std::string>(source);
  YamlFields top(root, "", file);

  Scenario scenario;
  scenario.source = source;
  scenario.name = top.text("name", "");
  if (scenario.name.empty()) top.fail("name", "required key is missing (the scenario's name)");
  scenario.description = top.text("description", "");
  if (!top.has("world")) top.fail("world", "required key is missing (bounds and resolution)");
  scenario.world = read_world(top.mapping("world"));
  for (YamlFields& o : top.list_of_mappings("obstacles")) scenario.obstacles.push_back(read_obstacle(o));
  if (!top.has("actor")) top.fail("actor", "required key is missing (start and path or erratic)");
  scenario.actor = read_actor(top.mapping("actor"), scenario.world.bounds);
  for (YamlFields& b : top.list_of_mappings("bystanders")) scenario.bystanders.push_back(read_actor(b, scenario.world.bounds));
  {
    YamlFields d = top.mapping("drones");
    scenario.drones.count = d.integer("count", scenario.drones.count, 1, 16);
    scenario.drones.starts = d.list_of_vec3("start");  // checked once the planner's min_altitude is read
    if (d.has("dynamics")) {
      YamlFields y = d.mapping("dynamics");
      DroneDynamicsSpec& dyn = scenario.drones.dynamics;
      dyn.max_tilt = deg_to_rad(y.number("max_tilt_deg", rad_to_deg(dyn.max_tilt), 5.0, 30.0));
      dyn.max_vertical_speed = y.number("max_vertical_speed", dyn.max_vertical_speed, 0.5, 2.5);
      dyn.max_rotation_speed =
          deg_to_rad(y.number("max_rotation_speed_deg", rad_to_deg(dyn.max_rotation_speed), 10.0, 200.0));
      dyn.drag = y.number("drag", dyn.drag, 0.01, 5.0);
      dyn.attitude_time_constant = y.number("attitude_time_constant", dyn.attitude_time_constant, 0.01, 2.0);
      dyn.vertical_time_constant = y.number("vertical_time_constant", dyn.vertical_time_constant, 0.01, 2.0);
      y.reject_unknown_keys();
    }
    d.reject_unknown_keys();
  }
  scenario.planner = read_planner(top.mapping("planner"));
  scenario.planner.actor_height = scenario.actor.height;
  if (scenario.planner.min_altitude >= scenario.world.ceiling) {
    top.mapping("planner").fail("min_altitude", metres(scenario.planner.min_altitude) + " is at or above the world's ceiling (" +
                                                    metres(scenario.world.ceiling) + "): no drone could fly");
  }
  check_walk(scenario, scenario.actor, "actor");
  for (std::size_t b = 0; b < scenario.bystanders.size(); ++b) {
    check_walk(scenario, scenario.bystanders[b], "bystanders[" + std::to_string(b) + "]");
  }
  if (!scenario.drones.starts.empty()) {
    const YAML::Node& document = root;  // const: looking the list up must not add keys
    check_listed_starts(scenario, document["drones"]["start"]);
  }
  {
    YamlFields d = top.mapping("director");
    DirectorConfig& director = scenario.director;
    director.min_shot_s = d.number("min_shot_s", director.min_shot_s, 0.5, 600.0);
    director.max_shot_s = d.number("max_shot_s", director.max_shot_s, 0.5, 3600.0);
    if (director.max_shot_s < director.min_shot_s) d.fail("max_shot_s", "must be at least min_shot_s");
    director.decay_s = d.number("decay_s", director.decay_s, 0.1, 600.0);
    director.recovery_s = d.number("recovery_s", director.recovery_s, 0.1, 600.0);
    director.clearly_better = d.number("clearly_better", director.clearly_better, 0.0, 10.0);
    director.degraded = d.number("degraded", director.degraded, 0.0, 1.0);
    director.new_type = d.number("new_type", director.new_type, 0.0, 10.0);
    director.new_type_window_s = d.number("new_type_window_s", director.new_type_window_s, 0.0, 3600.0);
    d.reject_unknown_keys();
  }
  {
    YamlFields c = top.mapping("camera");
    const double rate = c.number("frame_rate", scenario.camera.frame_rate, 15.0, 30.0);
    if (rate != 15.0 && rate != 24.0 && rate != 25.0 && rate != 30.0) {
      c.fail("frame_rate", "expected 15 (the bench's) or a Bebop 2's 24, 25 or 30 frames per second");
    }
    scenario.camera.frame_rate = rate;
    c.reject_unknown_keys();
  }

  const double script_end = ActorScript(scenario.actor, 0.0).end_time();
  const bool erratic = scenario.actor.mode == ActorSpec::Mode::Erratic;
  if (erratic && !top.has("duration")) top.fail("duration", "required for an erratic actor (seconds)");
  scenario.duration = top.number("duration", script_end, 0.1, 86400.0);
  top.reject_unknown_keys();
  return scenario;
}

Scenario load_scenario(const std::filesystem::path& file) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (status.type() == std::filesystem::file_type::not_found) throw ScenarioError(file.string(), "(file)", "no such file");
  if (error) throw ScenarioError(file.string(), "(file)", "cannot open the file: " + error.message());
  if (std::filesystem::is_directory(status)) throw ScenarioError(file.string(), "(file)", "a folder, not a scenario file");
  if (!std::filesystem::is_regular_file(status)) {
    throw ScenarioError(file.string(), "(file)", "not a regular file (a device, a pipe or a socket): not read");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (!error && size > kMaxScenarioFileBytes) {
    throw ScenarioError(file.string(), "(file)",
                        std::to_string(size) + " bytes, over the " + std::to_string(kMaxScenarioFileBytes) +
                            " a scenario file may have: not read");
  }
  std::ifstream in(file);
  if (!in) throw ScenarioError(file.string(), "(file)", "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), file.string());
}

std::vector<Vec3> drone_start_positions(const Scenario& scenario, int count) {
  std::vector<Vec3> starts(scenario.drones.starts.begin(),
                           scenario.drones.starts.begin() +
                               static_cast<std::ptrdiff_t>(std::min<std::size_t>(scenario.drones.starts.size(),
                                                                                 static_cast<std::size_t>(count))));
  // Further drones start on rings round the actor, at golden-angle spacing: each where it
  // keeps 3 m from the others' starts and 2 m from any obstacle, else (a crowded world) at the
  // first place that obeys the rules of DronesSpec.
  const auto roomy = [&](const Vec3& p) {
    for (const Vec3& s : starts) {
      if ((s - p).norm() < kRingStartSeparation) return false;
    }
    for (const Obstacle& obstacle : scenario.obstacles) {
      for (const ConvexPart& part : obstacle.parts) {
        if ((closest_point(part, p) - p).norm() < kRingObstacleClearance) return false;
      }
    }
    return true;
  };
  const Vec2 center = scenario.actor.start;
  const double height = std::max(3.0, scenario.planner.min_altitude);
  int k = 0;
  while (static_cast<int>(starts.size()) < count) {
    const int drone = static_cast<int>(starts.size());
    std::optional<Vec3> crowded;  // the first place that obeys the rules without room to spare
    std::string last_problem;
    bool placed = false;
    for (int tried = 0; tried < kRingCandidates && !placed; ++tried, ++k) {
      const int ring = k / 16;  // farther out once a ring is full
      const double radius = 6.0 + 2.0 * ring;
      const double angle = scenario.actor.start_heading + std::numbers::pi + k * 2.39996322972865332;
      Vec3 p(center.x() + radius * std::cos(angle), center.y() + radius * std::sin(angle), height);
      p = p.cwiseMax(scenario.world.bounds.min).cwiseMin(scenario.world.bounds.max);
      std::optional<std::string> problem = start_problem(scenario, drone, p);
      if (!problem) problem = separation_problem(starts, drone, p);
      if (problem) {
        last_problem = *problem;
      } else if (roomy(p)) {
        starts.push_back(p);
        placed = true;
      } else if (!crowded) {
        crowded = p;
      }
    }
    if (placed) continue;
    if (!crowded) {
      throw ScenarioError(scenario.source, "drones.start",
                          "drone " + std::to_string(drone) + " is not listed and no place on the rings round the " +
                              "actor suits it (" + std::to_string(kRingCandidates) + " tried; the last: " +
                              last_problem + "): list a start for it");
    }
    starts.push_back(*crowded);
  }
  return starts;
}

}  // namespace cinemesh
