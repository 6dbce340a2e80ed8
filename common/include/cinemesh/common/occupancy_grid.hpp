#pragma once
/// @file
/// Occupancy grid and the fields derived from it.

#include "cinemesh/common/obstacles.hpp"
#include "cinemesh/common/voxel_grid.hpp"

#include <vector>

namespace cinemesh {

/// Occupancy probability in [0, 1] per voxel.
using OccupancyGrid = VoxelGrid<float>;

/// Rasterizes @p obstacles into a grid over @p bounds: a voxel takes the highest
/// occupancy of the obstacles that contain its centre, 0 elsewhere.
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
