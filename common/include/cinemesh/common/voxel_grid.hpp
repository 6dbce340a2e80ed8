#pragma once
/// @file
/// A dense 3-D grid of values over an axis-aligned region of the world.

#include "cinemesh/common/geometry.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

namespace cinemesh {

/// Integer voxel coordinates.
using VoxelIndex = std::array<int, 3>;

/// Dense voxel grid; voxel (i, j, k) covers origin + res * [i, i+1) x [j, j+1) x [k, k+1).
/// Storage is x-fastest: index = (k * ny + j) * nx + i.
template <typename T>
class VoxelGrid {
 public:
  VoxelGrid() = default;

  /// Grid covering @p bounds (rounded up to whole voxels) with cubic voxels of @p resolution metres.
  VoxelGrid(const AlignedBox& bounds, double resolution, T fill = T{})
      : origin_(bounds.min), resolution_(resolution) {
    if (!(resolution > 0.0)) throw std::invalid_argument("voxel resolution must be positive");
    for (int axis = 0; axis < 3; ++axis) {
      const double extent = bounds.max[axis] - bounds.min[axis];
      if (!(extent > 0.0)) throw std::invalid_argument("voxel grid bounds must have positive extent");
      dims_[axis] = static_cast<int>(std::ceil(extent / resolution - 1e-9));
    }
    data_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], fill);
  }

  /// Same geometry as @p other, every voxel set to @p fill.
  template <typename U>
  static VoxelGrid like(const VoxelGrid<U>& other, T fill = T{}) {
    VoxelGrid grid;
    grid.origin_ = other.origin();
    grid.resolution_ = other.resolution();
    grid.dims_ = other.dims();
    grid.data_.assign(other.size(), fill);
    return grid;
  }

  const Vec3& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  const VoxelIndex& dims() const { return dims_; }
  std::size_t size() const { return data_.size(); }
  std::size_t memory_bytes() const { return data_.capacity() * sizeof(T); }

  /// Flat storage index of an in-grid voxel.
  std::size_t flat(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * dims_[1] + j) * dims_[0] + i;
  }
  bool in_grid(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2];
  }

  /// Voxel containing @p p, or nothing when @p p is outside the grid.
  std::optional<VoxelIndex> voxel_of(const Vec3& p) const {
    VoxelIndex v;
    for (int axis = 0; axis < 3; ++axis) {
      v[axis] = static_cast<int>(std::floor((p[axis] - origin_[axis]) / resolution_));
    }
    if (!in_grid(v[0], v[1], v[2])) return std::nullopt;
    return v;
  }

  /// Centre of voxel (i, j, k).
  Vec3 center(int i, int j, int k) const {
    return origin_ + resolution_ * Vec3(i + 0.5, j + 0.5, k + 0.5);
  }

  T& at(int i, int j, int k) { return data_[flat(i, j, k)]; }
  const T& at(int i, int j, int k) const { return data_[flat(i, j, k)]; }

  /// Value of the voxel containing @p p; @p outside for points outside the grid.
  T value_at(const Vec3& p, T outside) const {
    const auto v = voxel_of(p);
    return v ? at((*v)[0], (*v)[1], (*v)[2]) : outside;
  }

  std::vector<T>& data() { return data_; }
  const std::vector<T>& data() const { return data_; }

 private:
  Vec3 origin_ = Vec3::Zero();
  double resolution_ = 1.0;
  VoxelIndex dims_{0, 0, 0};
  std::vector<T> data_;
};

}  // namespace cinemesh
