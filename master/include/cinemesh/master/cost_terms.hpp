#pragma once
/// @file
/// The planner's cost terms on single cells and cell pairs (paper, Sec. IV-A).

#include "cinemesh/common/planner_config.hpp"
#include "cinemesh/master/planning_world.hpp"
#include "cinemesh/master/spherical_lattice.hpp"

#include <algorithm>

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
template <typename Real>
Real distance_falloff(Real d, Real d_min, Real d_max) {
  if (d < d_min) return Real(1);
  if (d >= d_max) return Real(0);
  return (d_max - d) / (d_max - d_min);
}

/// Binary inter-drone visibility V(camera -> other): 1 when @p other lies inside the
/// cone of half-angle acos(@p cos_half_fov) whose apex is @p camera and whose axis
/// points at @p actor; also 1 when the two coincide.
template <typename Vector, typename Real>
Real sees(const Vector& camera, const Vector& other, const Vector& actor, Real cos_half_fov) {
  const Vector axis = actor - camera;
  const Vector to_other = other - camera;
  const Real along = axis.dot(to_other);
  const Real axis2 = axis.squaredNorm();
  const Real other2 = to_other.squaredNorm();
  if (other2 <= Real(1e-12)) return Real(1);
  const bool inside = along > Real(0) && along * along >= cos_half_fov * cos_half_fov * axis2 * other2;
  return inside ? Real(1) : Real(0);
}

/// Occlusion is sampled along the camera-actor segment at distances (k + 1/2) h from
/// the actor; this is the number of samples closer than @p rho.
inline int occlusion_samples_before(float rho, float h) {
  int k = static_cast<int>(rho / h - 0.5F);
  while (k > 0 && (static_cast<float>(k - 1) + 0.5F) * h >= rho) --k;
  while ((static_cast<float>(k) + 0.5F) * h < rho) ++k;
  return std::max(k, 0);
}

/// True for a camera position a drone must not take: lower than @p min_altitude,
/// outside the world, or in a voxel at least half likely occupied.
bool is_no_fly(const PlanningWorld& world, float x, float y, float z, float min_altitude);

/// The summed cinematography priors of one lattice cell, unweighted by lambda_prior.
double prior_cost(const SphericalLattice& lattice, int cell, const std::vector<PriorSpec>& priors);

}  // namespace cinemesh
