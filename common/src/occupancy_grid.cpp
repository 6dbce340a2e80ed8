#include "cinemesh/common/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cinemesh {

int occupancy_level(double p) {
  if (!(p > 0.0)) return 0;
  return std::clamp(static_cast<int>(std::lround(p * kOccupancyLevels)), 1, kOccupancyLevels);
}

OccupancyGrid rasterize(const std::vector<Obstacle>& obstacles, const AlignedBox& bounds,
                        double resolution) {
  OccupancyGrid grid(bounds, resolution, 0.0F);
  const auto& dims = grid.dims();
  for (const Obstacle& obstacle : obstacles) {
    const float occupancy = static_cast<float>(occupancy_level(obstacle.occupancy)) / kOccupancyLevels;
    const double half_voxel = resolution / 2.0;
    for (const ConvexPart& part : obstacle.parts) {
      const AlignedBox box = bounding_box(part);
      VoxelIndex lo;
      VoxelIndex hi;
      for (int axis = 0; axis < 3; ++axis) {
        lo[axis] = std::max(0, static_cast<int>(std::floor((box.min[axis] - grid.origin()[axis]) / resolution)));
        hi[axis] = std::min(dims[axis] - 1,
                            static_cast<int>(std::floor((box.max[axis] - grid.origin()[axis]) / resolution)));
      }
      for (int k = lo[2]; k <= hi[2]; ++k) {
        for (int j = lo[1]; j <= hi[1]; ++j) {
          for (int i = lo[0]; i <= hi[0]; ++i) {
            float& cell = grid.at(i, j, k);
            if (cell >= occupancy) continue;
            // Occupied when the part reaches into the voxel (its nearest point lies
            // strictly inside the cube), so thin posts and branches are not lost.
            const Vec3 center = grid.center(i, j, k);
            if ((closest_point(part, center) - center).cwiseAbs().maxCoeff() < half_voxel) cell = occupancy;
          }
        }
      }
    }
  }
  return grid;
}

namespace {

// One pass of the Felzenszwalb-Huttenlocher 1-D squared distance transform:
// out[q] = min_p (q - p)^2 + f[p], by the lower envelope of parabolas.
void distance_transform_1d(const std::vector<double>& f, std::vector<double>& out,
                           std::vector<int>& vertices, std::vector<double>& boundaries) {
  const int n = static_cast<int>(f.size());
  const double inf = std::numeric_limits<double>::infinity();
  int k = -1;  // index of the rightmost parabola of the envelope
  for (int q = 0; q < n; ++q) {
    if (f[q] == inf) continue;  // an infinitely high parabola never joins the envelope
    double s = -inf;
    while (k >= 0) {
      const int p = vertices[k];
      s = ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > boundaries[k]) break;
      --k;
    }
    ++k;
    vertices[k] = q;
    boundaries[k] = k == 0 ? -inf : s;
    boundaries[k + 1] = inf;
  }
  if (k < 0) {
    std::fill(out.begin(), out.end(), inf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (boundaries[k + 1] < q) ++k;
    const double d = q - vertices[k];
    out[q] = d * d + f[vertices[k]];
  }
}

}  // namespace

VoxelGrid<float> distance_to_occupied(const OccupancyGrid& occupancy) {
  const auto& dims = occupancy.dims();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> squared(occupancy.size());
  for (std::size_t index = 0; index < squared.size(); ++index) {
    squared[index] = occupancy.data()[index] > 0.0F ? 0.0 : inf;
  }
  const int longest = std::max({dims[0], dims[1], dims[2]});
  std::vector<double> line(longest);
  std::vector<double> result(longest);
  std::vector<int> vertices(longest);
  std::vector<double> boundaries(longest + 1);
  const std::size_t strides[3] = {1, static_cast<std::size_t>(dims[0]),
                                  static_cast<std::size_t>(dims[0]) * dims[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = dims[axis];
    line.resize(n);
    result.resize(n);
    const std::size_t stride = strides[axis];
    for (std::size_t start = 0; start < squared.size(); ++start) {
      // Visit each line once: its first element has coordinate 0 along this axis.
      if ((start / stride) % n != 0) continue;
      for (int q = 0; q < n; ++q) line[q] = squared[start + q * stride];
      distance_transform_1d(line, result, vertices, boundaries);
      for (int q = 0; q < n; ++q) squared[start + q * stride] = result[q];
    }
    line.resize(longest);
    result.resize(longest);
  }
  const double none_occupied = occupancy.resolution() * (dims[0] + dims[1] + dims[2]);
  VoxelGrid<float> distance = VoxelGrid<float>::like(occupancy, 0.0F);
  for (std::size_t index = 0; index < squared.size(); ++index) {
    const double d = squared[index] == inf ? none_occupied : std::sqrt(squared[index]) * occupancy.resolution();
    distance.data()[index] = static_cast<float>(d);
  }
  return distance;
}

VoxelGrid<float> occupancy_within_radius(const OccupancyGrid& occupancy, double radius) {
  const auto& dims = occupancy.dims();
  const double res = occupancy.resolution();
  const double voxel_volume = res * res * res;
  const double r_voxels = radius / res;
  const int reach = static_cast<int>(std::floor(r_voxels));

  // Prefix sums along x for every (j, k) row, and which rows hold any occupancy.
  const int nx = dims[0];
  const std::size_t rows = static_cast<std::size_t>(dims[1]) * dims[2];
  std::vector<double> prefix(rows * (nx + 1), 0.0);
  std::vector<char> row_occupied(rows, 0);
  for (std::size_t row = 0; row < rows; ++row) {
    const float* values = occupancy.data().data() + row * nx;
    double* sums = prefix.data() + row * (nx + 1);
    for (int i = 0; i < nx; ++i) {
      sums[i + 1] = sums[i] + values[i];
      if (values[i] > 0.0F) row_occupied[row] = 1;
    }
  }

  // The ball as rows: for each (dj, dk) offset, the half-width along x.
  struct BallRow {
    int dj;
    int dk;
    int half_width;
  };
  std::vector<BallRow> ball;
  for (int dk = -reach; dk <= reach; ++dk) {
    for (int dj = -reach; dj <= reach; ++dj) {
      const double remaining = r_voxels * r_voxels - static_cast<double>(dj) * dj - static_cast<double>(dk) * dk;
      if (remaining < 0.0) continue;
      ball.push_back({dj, dk, static_cast<int>(std::floor(std::sqrt(remaining) + 1e-9))});
    }
  }

  VoxelGrid<float> field = VoxelGrid<float>::like(occupancy, 0.0F);
  std::vector<double> accumulated(nx);
  for (int k = 0; k < dims[2]; ++k) {
    for (int j = 0; j < dims[1]; ++j) {
      std::fill(accumulated.begin(), accumulated.end(), 0.0);
      bool any = false;
      for (const BallRow& b : ball) {
        const int jj = j + b.dj;
        const int kk = k + b.dk;
        if (jj < 0 || kk < 0 || jj >= dims[1] || kk >= dims[2]) continue;
        const std::size_t row = static_cast<std::size_t>(kk) * dims[1] + jj;
        if (!row_occupied[row]) continue;
        any = true;
        const double* sums = prefix.data() + row * (nx + 1);
        for (int i = 0; i < nx; ++i) {
          const int lo = std::max(0, i - b.half_width);
          const int hi = std::min(nx, i + b.half_width + 1);
          accumulated[i] += sums[hi] - sums[lo];
        }
      }
      if (!any) continue;
      for (int i = 0; i < nx; ++i) {
        field.at(i, j, k) = static_cast<float>(accumulated[i] * voxel_volume);
      }
    }
  }
  return field;
}

}  // namespace cinemesh
