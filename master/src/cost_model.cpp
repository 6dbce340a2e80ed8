#include "cinemesh/master/cost_model.hpp"

#include <cmath>
#include <stdexcept>

namespace cinemesh {

CostModel::CostModel(const SphericalLattice& lattice, const PlannerConfig& config)
    : lattice_(lattice), config_(config), cos_half_fov_(static_cast<float>(std::cos(diagonal_half_fov(config)))) {
  prior_.resize(lattice.size());
  for (int s = 0; s < lattice.size(); ++s) {
    prior_[s] = static_cast<float>(config.weights.prior * prior_cost(lattice, s, config.priors));
  }
  for (int ip = 0; ip < lattice.n_phi(); ++ip) {
    for (int it = 0; it < lattice.n_theta(); ++it) ray_dirs_.push_back(lattice.ray_direction(it, ip));
  }
  const std::size_t maps = static_cast<std::size_t>(lattice.steps()) * lattice.size();
  unary_.resize(maps);
  obstacle_.resize(maps);
  occlusion_.resize(maps);
  no_fly_.resize(maps);
}

void CostModel::update(const PlanningWorld& world, const std::vector<ActorState>& actor) {
  const int steps = lattice_.steps();
  if (static_cast<int>(actor.size()) != steps + 1) {
    throw std::invalid_argument("cost model needs " + std::to_string(steps + 1) + " actor states, got " +
                                std::to_string(actor.size()));
  }
  const OccupancyGrid& occupancy = world.occupancy();
  const VoxelGrid<float>& obstacle_field = world.obstacle_field();
  const VoxelGrid<float>& free_distance = world.free_distance();
  const float h = static_cast<float>(config_.occlusion_step > 0.0 ? config_.occlusion_step : occupancy.resolution());
  // A sample this much closer to a free voxel's centre than the nearest occupied
  // voxel centre cannot fall into an occupied voxel (voxel half-diagonal, twice).
  const float skip_margin = static_cast<float>(std::sqrt(3.0) * occupancy.resolution());
  const float w_obstacle = static_cast<float>(config_.weights.obstacle);
  const float w_occlusion = static_cast<float>(config_.weights.occlusion);
  const float min_altitude = static_cast<float>(config_.min_altitude);
  const int n_theta = lattice_.n_theta();
  const int n_phi = lattice_.n_phi();
  const int n_rho = lattice_.n_rho();
  std::vector<float> rhos(n_rho);
  for (int ir = 0; ir < n_rho; ++ir) rhos[ir] = static_cast<float>(lattice_.rho(ir));

  for (int step = 1; step <= steps; ++step) {
    const ActorState& a = actor[step];
    const float ax = static_cast<float>(a.position.x());
    const float ay = static_cast<float>(a.position.y());
    const float az = static_cast<float>(a.position.z());
    const std::size_t base = static_cast<std::size_t>(step - 1) * lattice_.size();
    for (int ip = 0; ip < n_phi; ++ip) {
      for (int it = 0; it < n_theta; ++it) {
        const Vec3 d = rotate_yaw(ray_dirs_[ip * n_theta + it], a.heading);
        const float dx = static_cast<float>(d.x());
        const float dy = static_cast<float>(d.y());
        const float dz = static_cast<float>(d.z());
        float accumulated = 0.0F;
        int k = 0;
        for (int ir = 0; ir < n_rho; ++ir) {
          const float rho = rhos[ir];
          const int samples = occlusion_samples_before(rho, h);
          while (k < samples) {
            const float s = (static_cast<float>(k) + 0.5F) * h;
            const float x = ax + s * dx;
            const float y = ay + s * dy;
            const float z = az + s * dz;
            const float occupied = occupancy.value_at(x, y, z, 0.0F);
            if (occupied > 0.0F) {
              accumulated += occupied;
              ++k;
              continue;
            }
            // Free sample: every sample within the free distance is free too; skip them.
            const float clearance = free_distance.value_at(x, y, z, 0.0F) - skip_margin;
            k += std::max(1, static_cast<int>(clearance / h));
          }
          const float x = ax + rho * dx;
          const float y = ay + rho * dy;
          const float z = az + rho * dz;
          const std::size_t index = base + (static_cast<std::size_t>(ir) * n_phi + ip) * n_theta + it;
          const float obstacle = w_obstacle * obstacle_field.value_at(x, y, z, 0.0F);
          const float occlusion = w_occlusion * accumulated * h / rho;
          const bool no_fly = is_no_fly(world, x, y, z, min_altitude);
          obstacle_[index] = obstacle;
          occlusion_[index] = occlusion;
          no_fly_[index] = no_fly ? 1 : 0;
          unary_[index] = obstacle + occlusion + prior_[index - base] + (no_fly ? kNoFlyCost : 0.0F);
        }
      }
    }
  }
}

CostModel::PairTerms CostModel::pair_terms(int a, int b) const {
  const auto& x = lattice_.offsets_x();
  const auto& y = lattice_.offsets_y();
  const auto& z = lattice_.offsets_z();
  const Eigen::Vector3f pa(x[a], y[a], z[a]);
  const Eigen::Vector3f pb(x[b], y[b], z[b]);
  const Eigen::Vector3f actor = Eigen::Vector3f::Zero();
  const float d = (pa - pb).norm();
  PairTerms terms{};
  terms.diversity = static_cast<float>(config_.weights.diversity) *
                    distance_falloff(d, static_cast<float>(config_.diversity_d_min),
                                     static_cast<float>(config_.diversity_d_max));
  terms.collision = static_cast<float>(config_.weights.collision) *
                    distance_falloff(d, static_cast<float>(config_.collision_d_min),
                                     static_cast<float>(config_.collision_d_max));
  terms.visibility = static_cast<float>(config_.weights.visibility) *
                     (sees(pa, pb, actor, cos_half_fov_) + sees(pb, pa, actor, cos_half_fov_));
  return terms;
}

float CostModel::pair(int a, int b) const {
  const PairTerms t = pair_terms(a, b);
  return t.diversity + t.collision + t.visibility;
}

void CostModel::add_pair_costs(int other, float* costs) const {
  // The same arithmetic as pair_terms(), branch-free over all cells so it vectorizes.
  const float* x = lattice_.offsets_x().data();
  const float* y = lattice_.offsets_y().data();
  const float* z = lattice_.offsets_z().data();
  const float ox = x[other];
  const float oy = y[other];
  const float oz = z[other];
  const float o2 = ox * ox + oy * oy + oz * oz;
  const float c2 = cos_half_fov_ * cos_half_fov_;
  const float w_div = static_cast<float>(config_.weights.diversity);
  const float w_col = static_cast<float>(config_.weights.collision);
  const float w_vis = static_cast<float>(config_.weights.visibility);
  const float div_min = static_cast<float>(config_.diversity_d_min);
  const float div_max = static_cast<float>(config_.diversity_d_max);
  const float col_min = static_cast<float>(config_.collision_d_min);
  const float col_max = static_cast<float>(config_.collision_d_max);
  const int n = lattice_.size();
  for (int s = 0; s < n; ++s) {
    const float vx = ox - x[s];
    const float vy = oy - y[s];
    const float vz = oz - z[s];
    const float v2 = vx * vx + vy * vy + vz * vz;
    const float d = std::sqrt(v2);
    const float s2 = x[s] * x[s] + y[s] * y[s] + z[s] * z[s];
    // Camera s looks at the actor (origin) along -p_s; is the other drone in its cone?
    const float along_s = -(x[s] * vx + y[s] * vy + z[s] * vz);
    // Camera "other" looks along -p_o at -v.
    const float along_o = ox * vx + oy * vy + oz * vz;
    const bool coincide = v2 <= 1e-12F;
    const float seen_by_s = (coincide || (along_s > 0.0F && along_s * along_s >= c2 * s2 * v2)) ? 1.0F : 0.0F;
    const float seen_by_o = (coincide || (along_o > 0.0F && along_o * along_o >= c2 * o2 * v2)) ? 1.0F : 0.0F;
    costs[s] += w_div * distance_falloff(d, div_min, div_max) + w_col * distance_falloff(d, col_min, col_max) +
                w_vis * (seen_by_s + seen_by_o);
  }
}

CostBreakdown CostModel::evaluate(const std::vector<std::vector<int>>& paths) const {
  CostBreakdown total;
  const int steps = lattice_.steps();
  for (int step = 1; step <= steps; ++step) {
    const std::size_t base = static_cast<std::size_t>(step - 1) * lattice_.size();
    for (std::size_t i = 0; i < paths.size(); ++i) {
      const int s = paths[i][step];
      total.obstacle += obstacle_[base + s];
      total.occlusion += occlusion_[base + s];
      total.prior += prior_[s];
      total.no_fly += no_fly_[base + s] ? kNoFlyCost : 0.0F;
      for (std::size_t j = i + 1; j < paths.size(); ++j) {
        const PairTerms t = pair_terms(s, paths[j][step]);
        total.diversity += t.diversity;
        total.collision += t.collision;
        total.visibility += t.visibility;
      }
    }
  }
  return total;
}

std::size_t CostModel::memory_bytes() const {
  return (prior_.capacity() + unary_.capacity() + obstacle_.capacity() + occlusion_.capacity()) * sizeof(float) +
         no_fly_.capacity() + ray_dirs_.capacity() * sizeof(Vec3);
}

}  // namespace cinemesh
