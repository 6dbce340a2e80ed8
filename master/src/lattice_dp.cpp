#include "cinemesh/master/lattice_dp.hpp"

#include "cinemesh/master/vector_clones.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace cinemesh {

std::size_t GridShape::size() const {
  std::size_t n = 1;
  for (int d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

namespace {

AxisRange range_around(int center, int reach, int n, bool wraps) {
  if (wraps) {
    if (2 * reach + 1 >= n) return {0, n};
    return {((center - reach) % n + n) % n, 2 * reach + 1};
  }
  const int lo = std::max(0, center - reach);
  const int hi = std::min(n - 1, center + reach);
  return {lo, hi - lo + 1};
}

}  // namespace

GridRegion reachable_region(const GridShape& shape, std::size_t index, int radius, int steps) {
  GridRegion region;
  for (std::size_t a = 0; a < shape.dims.size(); ++a) {
    const auto n = static_cast<std::size_t>(shape.dims[a]);
    region.push_back(range_around(static_cast<int>(index % n), radius * steps, shape.dims[a], shape.wraps[a]));
    index /= n;
  }
  return region;
}

namespace {

// 1-D min filter along one axis of stride `stride` and length `n`, for all lines at once.
CINEMESH_VECTOR_CLONES
void min_along_axis(const float* in, float* out, std::size_t total, std::size_t stride, int n, bool wrap,
                    int radius) {
  const int reach = wrap ? std::min(radius, n / 2) : radius;
  if (stride == 1) {
    // The fastest axis: treat the whole array as one line (vectorizes), then redo the
    // first and last `reach` elements of every line, whose windows wrap or stop at the edge.
    std::copy_n(in, total, out);
    for (int d = 1; d <= reach; ++d) {
      for (std::size_t i = static_cast<std::size_t>(d); i + d < total; ++i) {
        out[i] = std::min(out[i], std::min(in[i - d], in[i + d]));
      }
    }
    const int edge = std::min(reach, n);
    for (std::size_t base = 0; base < total; base += static_cast<std::size_t>(n)) {
      for (int l = 0; l < n; ++l) {
        if (l == edge && n - reach > edge) l = n - reach;  // jump over the interior
        float m = in[base + l];
        for (int d = -reach; d <= reach; ++d) {
          int other = l + d;
          if (wrap) other = (other + n) % n;
          if (other >= 0 && other < n) m = std::min(m, in[base + other]);
        }
        out[base + l] = m;
      }
    }
    return;
  }
  const std::size_t block = stride * static_cast<std::size_t>(n);
  for (std::size_t base = 0; base < total; base += block) {
    const float* src = in + base;
    float* dst = out + base;
    for (int l = 0; l < n; ++l) {
      float* row = dst + static_cast<std::size_t>(l) * stride;
      std::copy_n(src + static_cast<std::size_t>(l) * stride, stride, row);
      for (int d = -reach; d <= reach; ++d) {
        if (d == 0) continue;
        int other = l + d;
        if (wrap) other = (other % n + n) % n;
        if (other < 0 || other >= n) continue;
        const float* neighbour = src + static_cast<std::size_t>(other) * stride;
        for (std::size_t x = 0; x < stride; ++x) row[x] = std::min(row[x], neighbour[x]);
      }
    }
  }
}

}  // namespace

void neighbourhood_min(const GridShape& shape, int radius, const float* in, float* out, float* scratch) {
  const std::size_t total = shape.size();
  const std::size_t axes = shape.dims.size();
  // Ping-pong between out and scratch so that the last pass writes into out.
  float* targets[2] = {out, scratch};
  int target = axes % 2 == 1 ? 0 : 1;
  const float* source = in;
  std::size_t stride = 1;
  for (std::size_t axis = 0; axis < axes; ++axis) {
    min_along_axis(source, targets[target], total, stride, shape.dims[axis], shape.wraps[axis], radius);
    source = targets[target];
    target ^= 1;
    stride *= static_cast<std::size_t>(shape.dims[axis]);
  }
  if (axes == 0) std::copy_n(in, total, out);
}

int index_distance(const GridShape& shape, std::size_t a, std::size_t b) {
  int distance = 0;
  for (std::size_t axis = 0; axis < shape.dims.size(); ++axis) {
    const auto n = static_cast<std::size_t>(shape.dims[axis]);
    int d = std::abs(static_cast<int>(a % n) - static_cast<int>(b % n));
    if (shape.wraps[axis]) d = std::min(d, shape.dims[axis] - d);
    distance += d;
    a /= n;
    b /= n;
  }
  return distance;
}

LatticeDP::LatticeDP(GridShape shape, int radius, int steps)
    : shape_(std::move(shape)), radius_(radius), steps_(steps) {
  if (shape_.dims.size() != shape_.wraps.size() || shape_.dims.empty() || shape_.dims.size() > kMaxGridAxes) {
    throw std::invalid_argument("grid shape needs 1 to 12 axes, each with a wrap flag");
  }
  if (radius < 1 || radius > 8 || steps < 1) throw std::invalid_argument("DP needs radius 1..8 and steps >= 1");
  value_.resize(static_cast<std::size_t>(steps) * shape_.size());
  buffer_.resize(2 * shape_.size());
}

std::vector<GridRegion> LatticeDP::regions_from(std::size_t start) const {
  std::vector<GridRegion> regions;
  for (int t = 1; t <= steps_; ++t) regions.push_back(reachable_region(shape_, start, radius_, t));
  return regions;
}

void LatticeDP::solve(std::size_t start, const std::function<const float*(int)>& step_costs) {
  const std::size_t n = shape_.size();
  float* best_next = buffer_.data();
  float* scratch = buffer_.data() + n;
  regions_ = regions_from(start);
  start_ = start;
  {
    const float* cost = step_costs(steps_);
    float* value = &value_[(steps_ - 1) * n];
    for_each_run(shape_, regions_[steps_ - 1],
                 [&](std::size_t begin, std::size_t end) { std::copy(cost + begin, cost + end, value + begin); });
  }
  for (int t = steps_ - 1; t >= 1; --t) {
    const GridRegion& region = regions_[t - 1];
    // The filter runs over the whole grid (cheaper than clipping it at these sizes);
    // outside the region it reads stale but finite values that no path uses.
    neighbourhood_min(shape_, radius_, &value_[t * n], best_next, scratch);
    const float* cost = step_costs(t);
    float* value = &value_[(t - 1) * n];
    for_each_run(shape_, region, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) value[i] = cost[i] + best_next[i];
    });
  }
}

std::vector<std::size_t> LatticeDP::path() const {
  std::vector<std::size_t> path{start_};
  for (int t = 1; t <= steps_; ++t) {
    const float* value = cost_to_go(t);
    const std::size_t from = path.back();
    std::size_t best = std::numeric_limits<std::size_t>::max();
    float best_value = std::numeric_limits<float>::infinity();
    int best_move = std::numeric_limits<int>::max();
    for_each_neighbour(shape_, radius_, from, [&](std::size_t candidate) {
      const float v = value[candidate];
      if (v > best_value) return;
      const int move = index_distance(shape_, from, candidate);
      if (v < best_value || move < best_move || (move == best_move && candidate < best)) {
        best_value = v;
        best = candidate;
        best_move = move;
      }
    });
    path.push_back(best);
  }
  return path;
}

}  // namespace cinemesh
