#pragma once
/// @file
/// The static world as the viewpoint planner sees it.

#include "cinemesh/common/occupancy_grid.hpp"
#include "cinemesh/common/scenario.hpp"

#include <cstdint>
#include <vector>

namespace cinemesh {

/// The planner's compact view of occupancy: one signed byte per voxel, stored in
/// 4 x 4 x 4 bricks of one cache line each, so that the samples of an occlusion ray
/// (one voxel apart, in any direction) share cache lines. The value is the
/// occupancy level (1..kOccupancyLevels) where occupied; elsewhere minus the
/// distance to the nearest occupied voxel centre in whole voxels, rounded down and
/// capped at kOccupancyLevels (so never 0 inside the grid).
class SightField {
 public:
  SightField() = default;
  explicit SightField(const OccupancyGrid& occupancy);

  /// Value of in-grid voxel (i, j, k).
  std::int8_t at(int i, int j, int k) const {
    const std::size_t brick = (static_cast<std::size_t>(k >> 2) * bricks_y_ + static_cast<std::size_t>(j >> 2)) *
                                  bricks_x_ +
                              static_cast<std::size_t>(i >> 2);
    return data_[brick * 64 + static_cast<std::size_t>(((k & 3) << 4) | ((j & 3) << 2) | (i & 3))];
  }
  std::size_t memory_bytes() const { return data_.capacity(); }

 private:
  std::size_t bricks_x_ = 0;
  std::size_t bricks_y_ = 0;
  std::vector<std::int8_t> data_;
};

/// Occupancy and the world-fixed fields derived from it once, when the world loads:
/// the obstacle cost field (occupancy within r_max of each voxel) and the sight
/// field, which lets occlusion rays read occupancy and skip free space exactly
/// with one lookup per sample.
class PlanningWorld {
 public:
  /// Derives the fields from @p occupancy; @p obstacle_radius is the planner's r_max [m].
  PlanningWorld(OccupancyGrid occupancy, double obstacle_radius);

  /// Rasterizes @p scenario's obstacles and derives the fields.
  static PlanningWorld from_scenario(const Scenario& scenario);

  const OccupancyGrid& occupancy() const { return occupancy_; }
  /// Sum of occupancy x volume within r_max of each voxel [m^3].
  const VoxelGrid<float>& obstacle_field() const { return obstacle_field_; }
  /// Occupancy and free distance in one byte per voxel, for the occlusion rays.
  const SightField& sight_field() const { return sight_field_; }
  double obstacle_radius() const { return obstacle_radius_; }
  /// Whether the straight move from @p from to @p to enters a no-fly voxel (at least
  /// half likely occupied), sampled every half voxel; outside the grid is free. Leaving
  /// the no-fly voxels @p from is in does not count.
  bool crosses_no_fly(const Vec3& from, const Vec3& to) const;
  /// The region the grid covers.
  AlignedBox bounds() const;
  std::size_t memory_bytes() const;

 private:
  OccupancyGrid occupancy_;
  double obstacle_radius_;
  VoxelGrid<float> obstacle_field_;
  SightField sight_field_;
};

}  // namespace cinemesh
