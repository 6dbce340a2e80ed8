#pragma once
/// @file
/// The planner's cost terms on single cells and cell pairs (paper, Sec. IV-A).

#include "cinemesh/common/planner_config.hpp"
#include "cinemesh/master/planning_world.hpp"
#include "cinemesh/master/spherical_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace cinemesh {

/// Penalty added to cells a drone must not use (below the floor, outside the world,
/// inside an obstacle). Finite, so a drone that starts in such a cell still gets the
/// cheapest way out.
inline constexpr float kNoFlyCost = 1.0e4F;

/// Distance falloff shared by the shot-diversity and collision terms:
/// 1 below @p d_min, falling linearly to 0 at @p d_max, 0 beyond.
/// The paper prints the middle case as d / (d_max - d_min), which rises with
/// distance and contradicts its own text ("prevents ... close to each other");
/// the decreasing form (d_max - d) / (d_max - d_min) is used instead.
/// Needs d_min < d_max (the scenario loader enforces it). Branch-free, so that the
/// cost loops over all cells vectorize.
template <typename Real>
Real distance_falloff(Real d, Real d_min, Real d_max) {
  return std::min(Real(1), std::max(Real(0), (d_max - d) / (d_max - d_min)));
}

/// Binary inter-drone visibility V(camera -> other): 1 when @p other lies inside the
/// image of a camera at @p camera looking at @p actor (a level frustum whose half-angle
/// tangents are @p tan_h and @p tan_v; straight above the actor, where any yaw may be
/// flown, the cone of the wider half-angle); also 1 when the two coincide.
template <typename Vector, typename Real>
Real sees(const Vector& camera, const Vector& other, const Vector& actor, Real tan_h, Real tan_v) {
  const Vector to_other = other - camera;
  if (to_other.squaredNorm() <= Real(1e-12)) return Real(1);
  const CameraAxes<Vector> axes = camera_axes(camera, actor);
  const Real along = axes.forward.dot(to_other);
  if (along <= Real(0)) return Real(0);
  if (!axes.level) {
    const Real tan_wide = std::max(tan_h, tan_v);
    return to_other.squaredNorm() - along * along <= tan_wide * tan_wide * along * along ? Real(1) : Real(0);
  }
  const bool inside = std::abs(axes.right.dot(to_other)) <= tan_h * along && std::abs(axes.up.dot(to_other)) <= tan_v * along;
  return inside ? Real(1) : Real(0);
}

/// Occlusion is sampled along the camera-actor segment at distances (k + 1/2) h from
/// the actor; this is the number of samples closer than @p rho.
inline int occlusion_samples_before(float rho, float h) {
  int k = 0;
  while ((static_cast<float>(k) + 0.5F) * h < rho) ++k;
  return k;
}

/// Sampling step along camera-actor segments [m]: the configured one, or the voxel size.
inline float occlusion_step(const PlannerConfig& config, const OccupancyGrid& grid) {
  return static_cast<float>(config.occlusion_step > 0.0 ? config.occlusion_step : grid.resolution());
}

/// True when a sight-field value marks a cell as no-fly: at least half likely occupied.
inline bool is_no_fly_sight(std::int8_t sight) { return 2 * sight >= kOccupancyLevels; }

/// A ray from the actor along a lattice direction, in the voxel coordinates that all
/// of a PlanningWorld's grids share. Both the fast and the reference planner read
/// the world through this, so they compute bit-identical unary costs.
struct VoxelRay {
  float u0, v0, w0;  ///< The actor, in voxels from the grid origin.
  float du, dv, dw;  ///< The direction, in voxels per metre.
  float z0, dz;      ///< World height of the actor [m] and its change per metre along the ray.
  int nx, ny, nz;    ///< Grid extent.

  /// Ray from @p actor along the world direction (@p x, @p y, @p z) (unit length).
  static VoxelRay make(const OccupancyGrid& grid, const Vec3& actor, float x, float y, float z) {
    const float inverse = static_cast<float>(1.0 / grid.resolution());
    const auto& dims = grid.dims();
    return {static_cast<float>((actor.x() - grid.origin().x()) / grid.resolution()),
            static_cast<float>((actor.y() - grid.origin().y()) / grid.resolution()),
            static_cast<float>((actor.z() - grid.origin().z()) / grid.resolution()),
            x * inverse, y * inverse, z * inverse, static_cast<float>(actor.z()), z, dims[0], dims[1], dims[2]};
  }

  /// The voxel at distance @p s [m] along the ray; false outside the grid.
  bool voxel(float s, int& i, int& j, int& k) const {
    // +8 / -8 turns truncation into floor for everything above -8 voxels; lower is outside anyway.
    i = static_cast<int>(u0 + s * du + 8.0F) - 8;
    j = static_cast<int>(v0 + s * dv + 8.0F) - 8;
    k = static_cast<int>(w0 + s * dw + 8.0F) - 8;
    return (static_cast<unsigned>(i) < static_cast<unsigned>(nx)) &
           (static_cast<unsigned>(j) < static_cast<unsigned>(ny)) &
           (static_cast<unsigned>(k) < static_cast<unsigned>(nz));
  }

  /// World height of the point at distance @p s [m].
  float height(float s) const { return z0 + s * dz; }
};

/// World direction of a lattice ray (actor frame @p d) for an actor heading with the given cosine and sine.
inline Eigen::Vector3f heading_rotated(const Eigen::Vector3f& d, float cos_heading, float sin_heading) {
  return {cos_heading * d.x() - sin_heading * d.y(), sin_heading * d.x() + cos_heading * d.y(), d.z()};
}

/// True for a camera position a drone must not take: lower than @p min_altitude,
/// outside the world (@p inside false), or at least half likely occupied (@p sight).
inline bool is_no_fly(float height, bool inside, std::int8_t sight, float min_altitude) {
  return height < min_altitude || !inside || is_no_fly_sight(sight);
}

/// The summed cinematography priors of one lattice cell, unweighted by lambda_prior.
double prior_cost(const SphericalLattice& lattice, int index, const std::vector<PriorSpec>& priors);

}  // namespace cinemesh
