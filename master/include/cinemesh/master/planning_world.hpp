#pragma once
/// @file
/// The static world as the viewpoint planner sees it.

#include "cinemesh/common/occupancy_grid.hpp"
#include "cinemesh/common/scenario.hpp"

#include <cstdint>

namespace cinemesh {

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
  /// One signed byte per voxel, small enough to stay in cache for the occlusion rays:
  /// the occupancy level (1..kOccupancyLevels) where occupied; elsewhere minus the
  /// distance to the nearest occupied voxel centre in whole voxels, rounded down
  /// and capped at kOccupancyLevels (so never 0 inside the grid).
  const VoxelGrid<std::int8_t>& sight_field() const { return sight_field_; }
  double obstacle_radius() const { return obstacle_radius_; }
  /// The region the grid covers.
  AlignedBox bounds() const;
  std::size_t memory_bytes() const;

 private:
  OccupancyGrid occupancy_;
  double obstacle_radius_;
  VoxelGrid<float> obstacle_field_;
  VoxelGrid<std::int8_t> sight_field_;
};

}  // namespace cinemesh
