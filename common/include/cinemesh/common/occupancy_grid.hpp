#pragma once
/// @file
/// Occupancy grid and the fields derived from it.

#include "cinemesh/common/obstacles.hpp"
#include "cinemesh/common/voxel_grid.hpp"

#include <vector>

namespace cinemesh {

/// Occupancy probability in [0, 1] per voxel, in steps of 1 / kOccupancyLevels.
using OccupancyGrid = VoxelGrid<float>;

/// Occupancy is quantized to this many levels above 0, so that it also fits
/// exactly into one signed byte (the planner's compact sight field).
inline constexpr int kOccupancyLevels = 127;

/// Nearest representable occupancy level of probability @p p (at least one level when p > 0).
int occupancy_level(double p);

/// Rasterizes @p obstacles into a grid over @p bounds: a voxel takes the highest
/// occupancy (quantized) of the obstacles that reach into it, 0 elsewhere.
OccupancyGrid rasterize(const std::vector<Obstacle>& obstacles, const AlignedBox& bounds,
                        double resolution);

/// Exact Euclidean distance [m] from each voxel centre to the nearest occupied
/// voxel centre (occupancy > 0); 0 inside occupied voxels, a large value
/// (sum of the grid's extents) when nothing is occupied.
VoxelGrid<float> distance_to_occupied(const OccupancyGrid& occupancy);

/// For each voxel v: the sum of occupancy x voxel volume [m^3] over all voxels whose
/// centre lies within @p radius of v's centre (the paper's obstacle cost integrand).
VoxelGrid<float> occupancy_within_radius(const OccupancyGrid& occupancy, double radius);

}  // namespace cinemesh
