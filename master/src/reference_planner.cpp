#include "cinemesh/master/reference_planner.hpp"

#include "cinemesh/master/cost_terms.hpp"
#include "cinemesh/master/greedy_planner.hpp"

#include <cmath>
#include <limits>

namespace cinemesh {

ReferencePlanner::ReferencePlanner(const PlannerConfig& config, const PlanningWorld& world)
    : config_(config), world_(world), lattice_(config.lattice) {
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  diversity_.resize(n * n);
  collision_.resize(n * n);
  visible_.resize(n * n);
  const ViewTangents view = visibility_tangents(config);
  const auto tan_h = static_cast<float>(view.horizontal);
  const auto tan_v = static_cast<float>(view.vertical);
  const Eigen::Vector3f actor = Eigen::Vector3f::Zero();
  for (std::size_t a = 0; a < n; ++a) {
    const Eigen::Vector3f pa = lattice_.offset(static_cast<int>(a)).cast<float>();
    for (std::size_t b = 0; b < n; ++b) {
      const Eigen::Vector3f pb = lattice_.offset(static_cast<int>(b)).cast<float>();
      const float d = (pa - pb).norm();
      diversity_[a * n + b] = distance_falloff(d, static_cast<float>(config.diversity_d_min),
                                               static_cast<float>(config.diversity_d_max));
      collision_[a * n + b] = distance_falloff(d, static_cast<float>(config.collision_d_min),
                                               static_cast<float>(config.collision_d_max));
      visible_[a * n + b] = sees(pa, pb, actor, tan_h, tan_v) > 0.5F ? 1 : 0;
    }
  }
  for (std::size_t s = 0; s < n; ++s) neighbours_.push_back(lattice_.neighbours(static_cast<int>(s)));
  const double reach = config.obstacle_radius / world.occupancy().resolution();
  const int r = static_cast<int>(std::floor(reach));
  for (int dk = -r; dk <= r; ++dk) {
    for (int dj = -r; dj <= r; ++dj) {
      for (int di = -r; di <= r; ++di) {
        if (static_cast<double>(di) * di + static_cast<double>(dj) * dj + static_cast<double>(dk) * dk <=
            reach * reach + 1e-9) {
          ball_.push_back({di, dj, dk});
        }
      }
    }
  }
  prior_.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    prior_[s] = static_cast<float>(config.weights.prior * prior_cost(lattice_, static_cast<int>(s), config.priors));
  }
  const std::size_t maps = n * static_cast<std::size_t>(lattice_.steps());
  obstacle_.resize(maps);
  occlusion_.resize(maps);
  no_fly_.resize(maps);
  unary_.resize(maps);
}

float ReferencePlanner::pair(std::size_t a, std::size_t b) const {
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  return static_cast<float>(config_.weights.diversity) * diversity_[a * n + b] +
         static_cast<float>(config_.weights.collision) * collision_[a * n + b] +
         static_cast<float>(config_.weights.visibility) * static_cast<float>(visible_[a * n + b] + visible_[b * n + a]);
}

void ReferencePlanner::build_unary(const std::vector<ActorState>& actor) {
  const OccupancyGrid& occupancy = world_.occupancy();
  const double res = occupancy.resolution();
  const float h = occlusion_step(config_, occupancy);
  const double voxel_volume = res * res * res;
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  for (int step = 1; step <= lattice_.steps(); ++step) {
    const ActorState& a = actor[step];
    const float cos_heading = static_cast<float>(std::cos(a.heading));
    const float sin_heading = static_cast<float>(std::sin(a.heading));
    for (std::size_t s = 0; s < n; ++s) {
      const LatticeCell cell = lattice_.cell(static_cast<int>(s));
      const Eigen::Vector3f d =
          heading_rotated(lattice_.ray_direction(cell.theta, cell.phi).cast<float>(), cos_heading, sin_heading);
      const VoxelRay ray = VoxelRay::make(occupancy, a.position, d.x(), d.y(), d.z());
      const float rho = static_cast<float>(lattice_.rho(cell.rho));

      // Obstacle: occupancy summed over the ball of radius r_max around the cell's voxel.
      double near = 0.0;
      int ci = 0;
      int cj = 0;
      int ck = 0;
      if (ray.voxel(rho, ci, cj, ck)) {
        for (const auto& o : ball_) {
          const int i = ci + o[0];
          const int j = cj + o[1];
          const int k = ck + o[2];
          if (occupancy.in_grid(i, j, k)) near += occupancy.at(i, j, k);
        }
      }
      // Occlusion: march the segment from the actor to the cell.
      float accumulated = 0.0F;
      const int samples = occlusion_samples_before(rho, h);
      for (int k = 0; k < samples; ++k) {
        int i = 0;
        int j = 0;
        int l = 0;
        if (ray.voxel((static_cast<float>(k) + 0.5F) * h, i, j, l)) accumulated += occupancy.at(i, j, l);
      }
      const std::size_t index = static_cast<std::size_t>(step - 1) * n + s;
      obstacle_[index] = static_cast<float>(config_.weights.obstacle) * static_cast<float>(near * voxel_volume);
      occlusion_[index] = static_cast<float>(config_.weights.occlusion) * accumulated * h / rho;
      const bool inside = ray.voxel(rho, ci, cj, ck);
      const std::int8_t sight = inside ? world_.sight_field().at(ci, cj, ck) : std::int8_t{0};
      const bool no_fly = is_no_fly(ray.height(rho), inside, sight, static_cast<float>(config_.min_altitude));
      no_fly_[index] = no_fly ? kNoFlyCost : 0.0F;
      unary_[index] = obstacle_[index] + occlusion_[index] + prior_[s] + no_fly_[index];
    }
  }
}

Plan ReferencePlanner::plan(const PlanningInput& asked) {
  const PlanningInput input = in_lattice_frame(asked, config_.lattice.follow_heading);
  build_unary(input.actor);
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  const int steps = lattice_.steps();
  std::vector<std::vector<int>> paths;
  std::vector<float> cost(n * steps);
  std::vector<float> value(n * steps);
  for (const Vec3& position : input.drones) {
    // C <- J(S, Xi_greedy): the cost map against the drones already placed.
    for (int step = 1; step <= steps; ++step) {
      for (std::size_t s = 0; s < n; ++s) {
        float c = unary_[(step - 1) * n + s];
        for (const auto& other : paths) c += pair(s, static_cast<std::size_t>(other[step]));
        cost[(step - 1) * n + s] = c;
      }
    }
    // V <- Backward_Induction(C)
    std::copy_n(&cost[(steps - 1) * n], n, &value[(steps - 1) * n]);
    for (int step = steps - 1; step >= 1; --step) {
      for (std::size_t s = 0; s < n; ++s) {
        float best = std::numeric_limits<float>::infinity();
        for (int next : neighbours_[s]) best = std::min(best, value[step * n + next]);
        value[(step - 1) * n + s] = cost[(step - 1) * n + s] + best;
      }
    }
    // Optimal_Path(V, S_i^0)
    // Ties: the least move, then the lowest index (as LatticeDP::path_from).
    const GridShape shape = lattice_.shape();
    std::vector<int> path{lattice_.nearest_cell(position, input.actor.front())};
    for (int step = 1; step <= steps; ++step) {
      int best = -1;
      float best_value = std::numeric_limits<float>::infinity();
      int best_move = std::numeric_limits<int>::max();
      for (int next : neighbours_[path.back()]) {  // ascending index
        const float v = value[(step - 1) * n + next];
        const int move = index_distance(shape, static_cast<std::size_t>(path.back()), static_cast<std::size_t>(next));
        if (v < best_value || (v == best_value && move < best_move)) {
          best_value = v;
          best = next;
          best_move = move;
        }
      }
      path.push_back(best);
    }
    paths.push_back(std::move(path));
  }

  CostBreakdown costs;
  for (int step = 1; step <= steps; ++step) {
    for (std::size_t i = 0; i < paths.size(); ++i) {
      const std::size_t s = static_cast<std::size_t>(paths[i][step]);
      const std::size_t index = static_cast<std::size_t>(step - 1) * n + s;
      costs.obstacle += obstacle_[index];
      costs.occlusion += occlusion_[index];
      costs.prior += prior_[s];
      costs.no_fly += no_fly_[index];
      for (std::size_t j = i + 1; j < paths.size(); ++j) {
        const std::size_t o = static_cast<std::size_t>(paths[j][step]);
        costs.diversity += config_.weights.diversity * diversity_[s * n + o];
        costs.collision += config_.weights.collision * collision_[s * n + o];
        costs.visibility += config_.weights.visibility * (visible_[s * n + o] + visible_[o * n + s]);
      }
    }
  }
  return make_plan(lattice_, input, paths, costs);
}

}  // namespace cinemesh
