#pragma once
/// @file
/// Backward-induction dynamic programming over a time-expanded lattice whose steps
/// may change every coordinate by at most a radius (a box neighbourhood).
///
/// The box neighbourhood makes "min over the neighbours" separable: one 1-D min
/// filter per axis instead of (2r+1)^d comparisons per cell. The same code serves
/// one drone's lattice (3 axes) and the exact planner's product lattice (3n axes).

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace cinemesh {

/// Shape of a flattened N-D grid: axis 0 is the fastest in memory.
struct GridShape {
  std::vector<int> dims;    ///< Extent per axis.
  std::vector<bool> wraps;  ///< Whether the axis is cyclic (yaw).
  std::size_t size() const;
};

/// Most axes a GridShape may have (four drones' product lattice).
inline constexpr std::size_t kMaxGridAxes = 12;

/// `count` consecutive coordinates of one axis from `start`, cyclic on wrapping axes.
struct AxisRange {
  int start = 0;
  int count = 0;
};

/// A box of a grid: one range per axis.
using GridRegion = std::vector<AxisRange>;

/// The cells @p steps steps can reach from @p index: each coordinate within
/// steps x radius (clamped at edges, cyclic on wrapping axes).
GridRegion reachable_region(const GridShape& shape, std::size_t index, int radius, int steps);

/// Calls @p run(begin, end) for every run of consecutive flat indices [begin, end) in
/// @p region, in increasing order. Leading axes the region covers whole merge into
/// longer runs (a whole grid is one run).
template <typename Run>
void for_each_run(const GridShape& shape, const GridRegion& region, Run&& run) {
  const std::size_t axes = shape.dims.size();
  std::size_t inner = 1;  // length of one step along the run axis
  std::size_t k = 0;      // the run axis: the first one not covered whole
  while (k < axes && region[k].count == shape.dims[k]) inner *= static_cast<std::size_t>(shape.dims[k++]);
  if (k == axes) {
    run(std::size_t{0}, inner);
    return;
  }
  const int n = shape.dims[k];
  const int first = region[k].start;
  const int last = first + region[k].count;  // may pass the end of a wrapping axis
  std::array<int, kMaxGridAxes> offset{};
  while (true) {
    std::size_t base = 0;
    std::size_t stride = inner * static_cast<std::size_t>(n);
    for (std::size_t a = k + 1; a < axes; ++a) {
      int c = region[a].start + offset[a];
      if (c >= shape.dims[a]) c -= shape.dims[a];
      base += static_cast<std::size_t>(c) * stride;
      stride *= static_cast<std::size_t>(shape.dims[a]);
    }
    run(base + static_cast<std::size_t>(first) * inner, base + static_cast<std::size_t>(std::min(last, n)) * inner);
    if (last > n) run(base, base + static_cast<std::size_t>(last - n) * inner);
    std::size_t a = k + 1;
    while (a < axes && ++offset[a] == region[a].count) offset[a++] = 0;
    if (a >= axes) break;
  }
}

/// out[i] = min of in[j] over all j whose every coordinate differs from i's by at
/// most @p radius (cyclically on wrapping axes). @p scratch needs shape.size() floats.
void neighbourhood_min(const GridShape& shape, int radius, const float* in, float* out, float* scratch);

/// Calls @p visit for every grid index one step away from @p index (itself included),
/// each once. Allocates nothing: it runs on every step of every extracted path.
template <typename Visit>
void for_each_neighbour(const GridShape& shape, int radius, std::size_t index, Visit&& visit) {
  const std::size_t axes = shape.dims.size();
  std::array<int, kMaxGridAxes> low{};
  std::array<int, kMaxGridAxes> count{};
  std::array<int, kMaxGridAxes> offset{};
  std::array<std::size_t, kMaxGridAxes> strides{};
  std::size_t rest = index;
  std::size_t stride = 1;
  for (std::size_t a = 0; a < axes; ++a) {
    const int n = shape.dims[a];
    const int coordinate = static_cast<int>(rest % static_cast<std::size_t>(n));
    rest /= static_cast<std::size_t>(n);
    strides[a] = stride;
    stride *= static_cast<std::size_t>(n);
    if (shape.wraps[a] && 2 * radius + 1 >= n) {
      low[a] = 0;  // the window covers the whole cycle
      count[a] = n;
    } else if (shape.wraps[a]) {
      low[a] = coordinate - radius;
      count[a] = 2 * radius + 1;
    } else {
      low[a] = std::max(0, coordinate - radius);
      count[a] = std::min(n - 1, coordinate + radius) - low[a] + 1;
    }
  }
  while (true) {
    std::size_t neighbour = 0;
    for (std::size_t a = 0; a < axes; ++a) {
      int c = low[a] + offset[a];
      const int n = shape.dims[a];
      if (c < 0) c += n;
      if (c >= n) c -= n;
      neighbour += static_cast<std::size_t>(c) * strides[a];
    }
    visit(neighbour);
    std::size_t a = 0;
    while (a < axes && ++offset[a] == count[a]) offset[a++] = 0;
    if (a == axes) break;
  }
}

/// Number of axis steps between grid indices @p a and @p b (L1 over the axes, cyclic on wrapping ones).
int index_distance(const GridShape& shape, std::size_t a, std::size_t b);

/// Cost-to-go over steps 1..T and the optimal path from a given start.
class LatticeDP {
 public:
  LatticeDP(GridShape shape, int radius, int steps);

  /// Backward induction: @p step_costs(t) points at the cost map of step t (1..T).
  /// V_T = C_T, V_t = C_t + min over neighbours of V_{t+1}. It is called once per
  /// step, from T down to 1, and its pointer need only stay valid until the next call.
  /// Only the cells reachable from @p start are computed (and only they need costs):
  /// a path from there never visits any other.
  void solve(std::size_t start, const std::function<const float*(int)>& step_costs);

  /// Cells reachable from the start of the last solve() at step @p t (1..T).
  const GridRegion& region(int t) const { return regions_[t - 1]; }

  /// The regions solve(@p start, ...) will use, per step 1..T.
  std::vector<GridRegion> regions_from(std::size_t start) const;

  /// The optimal path from the start of the last solve(): at each step the neighbour
  /// with the least cost-to-go. Among equally good neighbours the one that moves
  /// least wins (a drone does not wander when nothing is gained), then the lowest
  /// index. Returns T + 1 indices, the first being the start.
  std::vector<std::size_t> path() const;

  /// Cost-to-go map of step @p t (1..T).
  const float* cost_to_go(int t) const { return &value_[(t - 1) * shape_.size()]; }
  std::size_t memory_bytes() const { return (value_.capacity() + buffer_.capacity()) * sizeof(float); }

 private:
  GridShape shape_;
  int radius_;
  int steps_;
  std::vector<float> value_;   // steps x size
  std::vector<float> buffer_;  // 2 x size: min result and filter scratch
  std::vector<GridRegion> regions_;
  std::size_t start_ = 0;
};

}  // namespace cinemesh
