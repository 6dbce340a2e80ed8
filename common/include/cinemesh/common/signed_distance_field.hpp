#pragma once
/// @file
/// Signed Euclidean distance to the obstacles' surface, for the onboard trajectory
/// optimizer's obstacle and occlusion costs (Bonatti et al. 2020).

#include "cinemesh/common/occupancy_grid.hpp"

namespace cinemesh {

/// Distance [m] to the nearest obstacle surface: positive in free space, negative
/// inside obstacles, from exact Euclidean distance transforms of the occupancy grid.
///
/// At voxel centres the value is the distance to the nearest voxel centre of the
/// other kind, less half a voxel, so that the zero level falls on voxel faces;
/// between centres it is trilinear. Outside the grid the world is free: the value
/// at the nearest point of the grid plus the distance to it.
class SignedDistanceField {
 public:
  /// Voxels whose occupancy is at least @p inside_threshold count as inside.
  explicit SignedDistanceField(const OccupancyGrid& occupancy, float inside_threshold = 0.5F);

  /// Signed distance at @p p [m]; NaN for a non-finite @p p.
  double value(const Vec3& p) const;

  /// Signed distance at @p p and its gradient (of the trilinear interpolant; outside
  /// the grid the gradient at the nearest grid point); NaN and zero gradient for a
  /// non-finite @p p.
  double value(const Vec3& p, Vec3& gradient) const;

  /// The distances at voxel centres.
  const VoxelGrid<float>& grid() const { return centres_; }

 private:
  VoxelGrid<float> centres_;
};

}  // namespace cinemesh
