#include "cinemesh/common/signed_distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cinemesh {

SignedDistanceField::SignedDistanceField(const OccupancyGrid& occupancy, float inside_threshold)
    : centres_(VoxelGrid<float>::like(occupancy, 0.0F)) {
  OccupancyGrid inside = VoxelGrid<float>::like(occupancy, 0.0F);
  OccupancyGrid outside = VoxelGrid<float>::like(occupancy, 0.0F);
  for (std::size_t i = 0; i < occupancy.size(); ++i) {
    const bool is_inside = occupancy.data()[i] >= inside_threshold;
    inside.data()[i] = is_inside ? 1.0F : 0.0F;
    outside.data()[i] = is_inside ? 0.0F : 1.0F;
  }
  const VoxelGrid<float> to_inside = distance_to_occupied(inside);    // 0 on inside voxels
  const VoxelGrid<float> to_outside = distance_to_occupied(outside);  // 0 on free voxels
  const auto half_voxel = static_cast<float>(occupancy.resolution() / 2.0);
  for (std::size_t i = 0; i < centres_.size(); ++i) {
    centres_.data()[i] = inside.data()[i] > 0.0F ? -(to_outside.data()[i] - half_voxel) : to_inside.data()[i] - half_voxel;
  }
}

double SignedDistanceField::value(const Vec3& p) const {
  Vec3 unused;
  return value(p, unused);
}

double SignedDistanceField::value(const Vec3& p, Vec3& gradient) const {
  gradient = Vec3::Zero();
  if (!p.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const double res = centres_.resolution();
  const auto& dims = centres_.dims();
  // Continuous voxel-centre coordinates, clamped to the grid's centres.
  const Vec3 g = (p - centres_.origin()) / res - Vec3::Constant(0.5);
  Vec3 clamped = g;
  for (int axis = 0; axis < 3; ++axis) clamped[axis] = std::clamp(g[axis], 0.0, static_cast<double>(dims[axis] - 1));
  const double beyond = (g - clamped).norm() * res;

  int lo[3];
  int hi[3];
  double t[3];
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = std::min(static_cast<int>(std::floor(clamped[axis])), dims[axis] - 1);
    hi[axis] = std::min(lo[axis] + 1, dims[axis] - 1);
    t[axis] = clamped[axis] - lo[axis];
  }
  const auto at = [&](int x, int y, int z) {
    return static_cast<double>(centres_.at(x ? hi[0] : lo[0], y ? hi[1] : lo[1], z ? hi[2] : lo[2]));
  };
  // Trilinear interpolation and its partial derivatives.
  double value = 0.0;
  for (int z = 0; z < 2; ++z) {
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 2; ++x) {
        const double wx = x ? t[0] : 1.0 - t[0];
        const double wy = y ? t[1] : 1.0 - t[1];
        const double wz = z ? t[2] : 1.0 - t[2];
        const double v = at(x, y, z);
        value += wx * wy * wz * v;
        gradient.x() += (x ? 1.0 : -1.0) * wy * wz * v;
        gradient.y() += wx * (y ? 1.0 : -1.0) * wz * v;
        gradient.z() += wx * wy * (z ? 1.0 : -1.0) * v;
      }
    }
  }
  gradient /= res;
  return value + beyond;
}

}  // namespace cinemesh
