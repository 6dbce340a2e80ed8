#include "cinemesh/common/shot_settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace cinemesh {
namespace {

const PriorSpec* first_of(const PlannerConfig& config, PriorSpec::Kind kind) {
  const auto found = std::find_if(config.priors.begin(), config.priors.end(), [&](const PriorSpec& p) { return p.kind == kind; });
  return found == config.priors.end() ? nullptr : &*found;
}

std::string weight_problem(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0 || value > kMaxWeight) {
    return fmt::format("{} must be a number in [0, {}], not {}", name, kMaxWeight, value);
  }
  return {};
}

}  // namespace

ShotSettings shot_settings_of(const PlannerConfig& config) {
  ShotSettings settings;
  settings.weights = config.weights;
  if (const PriorSpec* p = first_of(config, PriorSpec::Kind::NoOverhead)) {
    settings.rules.no_overhead = p->weight;
    settings.rules.no_overhead_max_phi = p->max_phi;
  }
  if (const PriorSpec* p = first_of(config, PriorSpec::Kind::ActionLine)) {
    settings.rules.action_line = p->weight;
    settings.rules.action_line_side = p->side;
  }
  if (const PriorSpec* p = first_of(config, PriorSpec::Kind::PreferredDistance)) {
    settings.rules.preferred_distance = p->weight;
    settings.rules.distance = p->distance;
  }
  return settings;
}

PlannerConfig with_shot_settings(PlannerConfig config, const ShotSettings& settings) {
  config.weights = settings.weights;
  std::erase_if(config.priors, [](const PriorSpec& p) { return p.kind != PriorSpec::Kind::Region; });
  const ShotRules& rules = settings.rules;
  // Each rule with a weight becomes a prior of its kind: @p set fills in its parameter.
  const auto add = [&](PriorSpec::Kind kind, double weight, const auto& set) {
    if (weight <= 0.0) return;
    PriorSpec prior;
    prior.kind = kind;
    prior.weight = weight;
    set(prior);
    config.priors.push_back(prior);
  };
  add(PriorSpec::Kind::NoOverhead, rules.no_overhead, [&](PriorSpec& p) { p.max_phi = rules.no_overhead_max_phi; });
  add(PriorSpec::Kind::ActionLine, rules.action_line, [&](PriorSpec& p) { p.side = rules.action_line_side; });
  add(PriorSpec::Kind::PreferredDistance, rules.preferred_distance, [&](PriorSpec& p) { p.distance = rules.distance; });
  return config;
}

std::string check_shot_settings(const ShotSettings& settings, int cameras, const PlannerConfig& config) {
  const CostWeights& w = settings.weights;
  const ShotRules& r = settings.rules;
  const std::pair<double, const char*> weights[] = {
      {w.diversity, "weights.diversity"},   {w.collision, "weights.collision"}, {w.visibility, "weights.visibility"},
      {w.obstacle, "weights.obstacle"},     {w.occlusion, "weights.occlusion"}, {w.prior, "weights.prior"},
      {r.no_overhead, "rules.no_overhead"}, {r.action_line, "rules.action_line"},
      {r.preferred_distance, "rules.preferred_distance"}};
  for (const auto& [value, name] : weights) {
    if (std::string problem = weight_problem(value, name); !problem.empty()) return problem;
  }
  const double max_deg = rad_to_deg(r.no_overhead_max_phi);
  if (!std::isfinite(max_deg) || max_deg < kMinNoOverheadDeg - 1e-9 || max_deg > kMaxNoOverheadDeg + 1e-9) {
    return fmt::format("rules.no_overhead_max_deg must be in [{}, {}], not {}", kMinNoOverheadDeg, kMaxNoOverheadDeg, max_deg);
  }
  if (r.action_line_side != 1 && r.action_line_side != -1) {
    return fmt::format("rules.action_line_side must be 1 (left) or -1 (right), not {}", r.action_line_side);
  }
  if (!std::isfinite(r.distance) || r.distance < kMinPreferredDistance || r.distance > kMaxPreferredDistance) {
    return fmt::format("rules.distance must be in [{}, {}] m, not {}", kMinPreferredDistance, kMaxPreferredDistance, r.distance);
  }
  if (r.action_line > 0.0 && !config.lattice.follow_heading) {
    return "rules.action_line: the 180-degree rule is relative to the actor's heading, and this scenario's lattice "
           "is world-aligned (lattice.frame: world)";
  }
  if (settings.pinned_camera < -1 || settings.pinned_camera >= cameras) {
    return fmt::format("pinned_camera must be -1 (none) or a camera of 0..{}, not {}", cameras - 1, settings.pinned_camera);
  }
  return {};
}

std::string describe_change(const ShotSettings& before, const ShotSettings& after) {
  std::string text;
  const auto add = [&](const char* name, const std::string& from, const std::string& to) {
    if (from == to) return;
    if (!text.empty()) text += ", ";
    text += fmt::format("{} {} -> {}", name, from, to);
  };
  // Shortest round-trip text: two different values never print alike.
  const auto number = [](double v) { return fmt::format("{}", v); };
  const auto degrees = [](double v) { return fmt::format("{} deg", std::round(rad_to_deg(v) * 1e6) / 1e6); };
  const auto camera = [](int c) { return c < 0 ? std::string("none") : std::to_string(c); };
  const CostWeights &a = before.weights, &b = after.weights;
  add("weights.diversity", number(a.diversity), number(b.diversity));
  add("weights.collision", number(a.collision), number(b.collision));
  add("weights.visibility", number(a.visibility), number(b.visibility));
  add("weights.obstacle", number(a.obstacle), number(b.obstacle));
  add("weights.occlusion", number(a.occlusion), number(b.occlusion));
  add("weights.prior", number(a.prior), number(b.prior));
  const ShotRules &r = before.rules, &q = after.rules;
  add("rules.no_overhead", number(r.no_overhead), number(q.no_overhead));
  add("rules.no_overhead_max", degrees(r.no_overhead_max_phi), degrees(q.no_overhead_max_phi));
  add("rules.action_line", number(r.action_line), number(q.action_line));
  add("rules.action_line_side", std::to_string(r.action_line_side), std::to_string(q.action_line_side));
  add("rules.preferred_distance", number(r.preferred_distance), number(q.preferred_distance));
  add("rules.distance", number(r.distance), number(q.distance));
  add("pinned_camera", camera(before.pinned_camera), camera(after.pinned_camera));
  return text;
}

}  // namespace cinemesh
