#include "cinemesh/master/cost_model.hpp"

#include "cinemesh/master/vector_clones.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cinemesh {

CostModel::CostModel(const SphericalLattice& lattice, const PlannerConfig& config)
    : lattice_(lattice),
      config_(config),
      step_tan_h_(static_cast<std::size_t>(lattice.steps()) + 1, static_cast<float>(visibility_tangents(config).horizontal)),
      step_tan_v_(static_cast<std::size_t>(lattice.steps()) + 1, static_cast<float>(visibility_tangents(config).vertical)) {
  prior_.resize(lattice.size());
  for (int s = 0; s < lattice.size(); ++s) {
    prior_[s] = static_cast<float>(config.weights.prior * prior_cost(lattice, s, config.priors));
  }
  pair_weights_ = {static_cast<float>(config.weights.diversity),  static_cast<float>(config.diversity_d_min),
                   static_cast<float>(config.diversity_d_max),    static_cast<float>(config.weights.collision),
                   static_cast<float>(config.collision_d_min),    static_cast<float>(config.collision_d_max),
                   static_cast<float>(config.weights.visibility)};
  for (int s = 0; s < lattice.size(); ++s) {
    const Eigen::Vector3f camera(lattice.offsets_x()[s], lattice.offsets_y()[s], lattice.offsets_z()[s]);
    const CameraAxes<Eigen::Vector3f> axes = camera_axes(camera, Eigen::Vector3f::Zero().eval());
    forward_x_.push_back(axes.forward.x());
    forward_y_.push_back(axes.forward.y());
    forward_z_.push_back(axes.forward.z());
    right_x_.push_back(axes.right.x());
    right_y_.push_back(axes.right.y());
    up_x_.push_back(axes.up.x());
    up_y_.push_back(axes.up.y());
    up_z_.push_back(axes.up.z());
    level_.push_back(axes.level ? 1.0F : 0.0F);
  }
  for (int ip = 0; ip < lattice.n_phi(); ++ip) {
    for (int it = 0; it < lattice.n_theta(); ++it) ray_dirs_.emplace_back(lattice.ray_direction(it, ip).cast<float>());
  }
  const std::size_t maps = static_cast<std::size_t>(lattice.steps()) * lattice.size();
  unary_.resize(maps);
  obstacle_.resize(maps);
  occlusion_.resize(maps);
  no_fly_.resize(maps);
}

void CostModel::update(const PlanningWorld& world, const std::vector<ActorState>& actor,
                       const std::vector<int>& starts) {
  const int steps = lattice_.steps();
  if (static_cast<int>(actor.size()) != steps + 1) {
    throw std::invalid_argument("cost model needs " + std::to_string(steps + 1) + " actor states, got " +
                                std::to_string(actor.size()));
  }
  // Her spread at each step, as an angle at the lattice's middle distance, widens that
  // step's visibility image.
  const ViewTangents configured = visibility_tangents(config_);
  const double middle = 0.5 * (config_.lattice.rho_min + config_.lattice.rho_max);
  for (int step = 1; step <= steps; ++step) {
    const double sigma = std::max(0.0, actor[static_cast<std::size_t>(step)].position_sigma);
    const double widen = std::min(config_.spread_margin_max, std::atan2(sigma, middle));
    step_tan_h_[static_cast<std::size_t>(step)] = static_cast<float>(std::tan(std::atan(configured.horizontal) + widen));
    step_tan_v_[static_cast<std::size_t>(step)] = static_cast<float>(std::tan(std::atan(configured.vertical) + widen));
  }
  const OccupancyGrid& occupancy = world.occupancy();
  const VoxelGrid<float>& obstacle_field = world.obstacle_field();
  const SightField& sight = world.sight_field();
  const float resolution = static_cast<float>(occupancy.resolution());
  // A cell whose voxel is farther than r_max from every occupied voxel has no obstacle cost.
  const int clear_of_obstacles = static_cast<int>(config_.obstacle_radius / occupancy.resolution() + 1e-6);
  const float h = occlusion_step(config_, occupancy);
  // A sample this much closer to a free voxel's centre than the nearest occupied
  // voxel centre cannot fall into an occupied voxel (voxel half-diagonal, twice).
  const float skip_margin = static_cast<float>(std::sqrt(3.0) * occupancy.resolution());
  const float w_obstacle = static_cast<float>(config_.weights.obstacle);
  const float min_altitude = static_cast<float>(config_.min_altitude);
  const int n_theta = lattice_.n_theta();
  const int n_phi = lattice_.n_phi();
  const int n_rho = lattice_.n_rho();
  if (prepared_resolution_ != occupancy.resolution()) {  // per-world tables, built on first use
    prepared_resolution_ = occupancy.resolution();
    rhos_.clear();
    samples_before_.clear();
    occlusion_factor_.clear();
    skip_samples_.clear();
    for (int ir = 0; ir < n_rho; ++ir) {
      const float rho = static_cast<float>(lattice_.rho(ir));
      rhos_.push_back(rho);
      samples_before_.push_back(occlusion_samples_before(rho, h));
      // Mean occupancy on the segment: levels summed x h / (rho x levels), times lambda.
      occlusion_factor_.push_back(static_cast<float>(config_.weights.occlusion) * h /
                                  (rho * static_cast<float>(kOccupancyLevels)));
    }
    // Samples a free voxel lets a ray skip, by its sight value (minus whole voxels of clearance).
    for (int voxels = 0; voxels <= kOccupancyLevels; ++voxels) {
      const float clearance = static_cast<float>(voxels) * resolution - skip_margin;
      skip_samples_.push_back(std::max(1, static_cast<int>(clearance / h)));
    }
  }
  std::vector<float>& ray_obstacle = ray_scratch_obstacle_;
  std::vector<float>& ray_occlusion = ray_scratch_occlusion_;
  std::vector<char>& ray_no_fly = ray_scratch_no_fly_;
  ray_obstacle.resize(n_rho);
  ray_occlusion.resize(n_rho);
  ray_no_fly.resize(n_rho);

  const GridShape shape = lattice_.shape();
  const int n_rays = n_theta * n_phi;
  for (int step = 1; step <= steps; ++step) {
    const ActorState& a = actor[step];
    const std::size_t base = static_cast<std::size_t>(step - 1) * lattice_.size();
    const float cos_heading = static_cast<float>(std::cos(a.heading));
    const float sin_heading = static_cast<float>(std::sin(a.heading));
    // Which rays, and which distances on them, some drone can reach at this step.
    ray_rho_lo_.assign(n_rays, n_rho);
    ray_rho_hi_.assign(n_rays, -1);
    for (int start : starts) {
      const GridRegion reach = reachable_region(shape, static_cast<std::size_t>(start),
                                                config_.lattice.neighbour_radius, step);
      for (int dp = 0; dp < reach[1].count; ++dp) {
        for (int dt = 0; dt < reach[0].count; ++dt) {
          const int ray = (reach[1].start + dp) * n_theta + (reach[0].start + dt) % n_theta;
          ray_rho_lo_[ray] = std::min(ray_rho_lo_[ray], reach[2].start);
          ray_rho_hi_[ray] = std::max(ray_rho_hi_[ray], reach[2].start + reach[2].count - 1);
        }
      }
    }
    Eigen::Vector3f previous_direction = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    int previous_hi = -1;
    for (int ip = 0; ip < n_phi; ++ip) {
      for (int it = 0; it < n_theta; ++it) {
        const int lo = ray_rho_lo_[ip * n_theta + it];
        const int hi = ray_rho_hi_[ip * n_theta + it];
        if (hi < 0) continue;  // no drone reaches this ray now
        const Eigen::Vector3f d = heading_rotated(ray_dirs_[ip * n_theta + it], cos_heading, sin_heading);
        // Rays of one ring share a direction at the pole (phi = 0): march them once.
        if (d != previous_direction || hi > previous_hi) {
          previous_direction = d;
          previous_hi = hi;
          const VoxelRay ray = VoxelRay::make(occupancy, a.position, d.x(), d.y(), d.z());
          int accumulated = 0;  // occupancy levels summed along the segment
          int k = 0;
          for (int ir = 0; ir <= hi; ++ir) {
            const int samples = samples_before_[ir];
            while (k < samples) {
              int vi = 0;
              int vj = 0;
              int vk = 0;
              const int value = ray.voxel((static_cast<float>(k) + 0.5F) * h, vi, vj, vk) ? sight.at(vi, vj, vk) : -1;
              // Branch-free (occupied or not is unpredictable): an occupied sample adds its
              // level and steps once (skip_samples_[0] is 1); a free one skips every sample
              // within its free distance.
              accumulated += std::max(value, 0);
              k += skip_samples_[std::max(-value, 0)];
            }
            const float rho = rhos_[ir];
            int ci = 0;
            int cj = 0;
            int ck = 0;
            const bool inside = ray.voxel(rho, ci, cj, ck);
            const std::int8_t cell_sight = inside ? sight.at(ci, cj, ck) : std::int8_t{kOccupancyLevels};
            const bool near_obstacle = inside && cell_sight > -clear_of_obstacles - 1;
            ray_obstacle[ir] = near_obstacle ? w_obstacle * obstacle_field.at(ci, cj, ck) : 0.0F;
            ray_occlusion[ir] = static_cast<float>(accumulated) * occlusion_factor_[ir];
            ray_no_fly[ir] = static_cast<char>(is_no_fly(ray.height(rho), inside, cell_sight, min_altitude));
          }
        }
        for (int ir = lo; ir <= hi; ++ir) {
          const std::size_t cell = (static_cast<std::size_t>(ir) * n_phi + ip) * n_theta + it;
          const std::size_t index = base + cell;
          obstacle_[index] = ray_obstacle[ir];
          occlusion_[index] = ray_occlusion[ir];
          no_fly_[index] = ray_no_fly[ir];
          unary_[index] = ray_obstacle[ir] + ray_occlusion[ir] + prior_[cell] + (ray_no_fly[ir] ? kNoFlyCost : 0.0F);
        }
      }
    }
  }
}

CostModel::PairTerms CostModel::pair_terms(int a, int b, int step) const {
  const Eigen::Vector3f pa(lattice_.offsets_x()[a], lattice_.offsets_y()[a], lattice_.offsets_z()[a]);
  const Eigen::Vector3f pb(lattice_.offsets_x()[b], lattice_.offsets_y()[b], lattice_.offsets_z()[b]);
  const float d = (pa - pb).norm();
  const Eigen::Vector3f actor = Eigen::Vector3f::Zero();
  PairTerms terms{};
  terms.diversity = pair_weights_.diversity * distance_falloff(d, pair_weights_.diversity_min, pair_weights_.diversity_max);
  terms.collision = pair_weights_.collision * distance_falloff(d, pair_weights_.collision_min, pair_weights_.collision_max);
  const float th = step_tan_h_[static_cast<std::size_t>(step)], tv = step_tan_v_[static_cast<std::size_t>(step)];
  terms.visibility = pair_weights_.visibility * (sees(pa, pb, actor, th, tv) + sees(pb, pa, actor, th, tv));
  return terms;
}

float CostModel::pair(int a, int b, int step) const {
  const PairTerms t = pair_terms(a, b, step);
  return t.diversity + t.collision + t.visibility;
}

CINEMESH_VECTOR_CLONES
void CostModel::add_pair_costs(int other, int step, float* costs, std::size_t begin, std::size_t end) const {
  // pair_terms() for every cell at once: branch-free, so that it vectorizes.
  const float* x = lattice_.offsets_x().data();
  const float* y = lattice_.offsets_y().data();
  const float* z = lattice_.offsets_z().data();
  const float ox = x[other];
  const float oy = y[other];
  const float oz = z[other];
  // The other camera's axes.
  const float ofx = forward_x_[other], ofy = forward_y_[other], ofz = forward_z_[other];
  const float orx = right_x_[other], ory = right_y_[other];
  const float oux = up_x_[other], ouy = up_y_[other], ouz = up_z_[other];
  const bool o_level = level_[other] > 0.5F;
  const float th = step_tan_h_[static_cast<std::size_t>(step)];
  const float tv = step_tan_v_[static_cast<std::size_t>(step)];
  const float tw2 = std::max(th, tv) * std::max(th, tv);  // cameras straight above: a cone
  const PairWeights w = pair_weights_;
  const float* fx = forward_x_.data();
  const float* fy = forward_y_.data();
  const float* fz = forward_z_.data();
  const float* rx = right_x_.data();
  const float* ry = right_y_.data();
  const float* ux = up_x_.data();
  const float* uy = up_y_.data();
  const float* uz = up_z_.data();
  const float* level = level_.data();
  for (std::size_t s = begin; s < end; ++s) {
    // v: from camera s to the other drone, in the actor frame.
    const float vx = ox - x[s];
    const float vy = oy - y[s];
    const float vz = oz - z[s];
    const float v2 = vx * vx + vy * vy + vz * vz;
    const float d = std::sqrt(v2);
    // Is the other drone inside camera s's image?
    const float along_s = fx[s] * vx + fy[s] * vy + fz[s] * vz;
    const float right_s = rx[s] * vx + ry[s] * vy;
    const float up_s = ux[s] * vx + uy[s] * vy + uz[s] * vz;
    // Is camera s inside the other's image? It sees along -v.
    const float along_o = -(ofx * vx + ofy * vy + ofz * vz);
    const float right_o = -(orx * vx + ory * vy);
    const float up_o = -(oux * vx + ouy * vy + ouz * vz);
    // Bitwise & and | on purpose: no short-circuit branches in the vectorized loop.
    const bool coincide = v2 <= 1e-12F;
    const float along_s2 = along_s * along_s;
    const float along_o2 = along_o * along_o;
    // The comparisons are named first: Clang's -Wbitwise-instead-of-logical takes a call
    // (std::abs) on the right of & for a side effect the && would skip.
    const bool in_width_s = std::abs(right_s) <= th * along_s;
    const bool in_height_s = std::abs(up_s) <= tv * along_s;
    const bool frustum_s = in_width_s & in_height_s;
    const bool cone_s = v2 - along_s2 <= tw2 * along_s2;
    const bool in_width_o = std::abs(right_o) <= th * along_o;
    const bool in_height_o = std::abs(up_o) <= tv * along_o;
    const bool frustum_o = in_width_o & in_height_o;
    const bool cone_o = v2 - along_o2 <= tw2 * along_o2;
    const bool level_s = level[s] > 0.5F;
    const bool in_s = (along_s > 0.0F) & ((level_s & frustum_s) | (!level_s & cone_s));
    const bool in_o = (along_o > 0.0F) & ((o_level & frustum_o) | (!o_level & cone_o));
    const float seen = static_cast<float>(coincide | in_s) + static_cast<float>(coincide | in_o);
    costs[s] += w.diversity * distance_falloff(d, w.diversity_min, w.diversity_max) +
                w.collision * distance_falloff(d, w.collision_min, w.collision_max) + w.visibility * seen;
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
        const PairTerms t = pair_terms(s, paths[j][step], step);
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
         no_fly_.capacity() + ray_dirs_.capacity() * sizeof(Eigen::Vector3f);
}

}  // namespace cinemesh
