#include "cinemesh/master/lattice_dp.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>

namespace cinemesh {
namespace {

std::vector<int> coordinates(const GridShape& shape, std::size_t index) {
  std::vector<int> c;
  for (int d : shape.dims) {
    c.push_back(static_cast<int>(index % d));
    index /= d;
  }
  return c;
}

bool one_step(const GridShape& shape, int radius, std::size_t a, std::size_t b) {
  const auto ca = coordinates(shape, a);
  const auto cb = coordinates(shape, b);
  for (std::size_t axis = 0; axis < ca.size(); ++axis) {
    int d = std::abs(ca[axis] - cb[axis]);
    if (shape.wraps[axis]) d = std::min(d, shape.dims[axis] - d);
    if (d > radius) return false;
  }
  return true;
}

std::vector<float> random_values(std::size_t n, std::uint64_t seed) {
  SeededRandom random(seed);
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(random.uniform(0.0, 10.0));
  return v;
}

TEST(NeighbourhoodMin, MatchesBruteForceOnManyShapes) {
  const std::vector<GridShape> shapes = {
      {{7, 3, 4}, {true, false, false}}, {{5, 5, 2}, {true, false, false}}, {{3, 2, 2}, {true, false, false}},
      {{2, 3, 1}, {true, false, false}}, {{4, 2, 3, 4, 2, 3}, {true, false, false, true, false, false}},
      {{9}, {true}},                     {{6, 6}, {false, false}}};
  for (const GridShape& shape : shapes) {
    for (int radius : {1, 2}) {
      const auto in = random_values(shape.size(), shape.size() * 31 + radius);
      std::vector<float> out(shape.size());
      std::vector<float> scratch(shape.size());
      neighbourhood_min(shape, radius, in.data(), out.data(), scratch.data());
      for (std::size_t i = 0; i < shape.size(); ++i) {
        float expected = std::numeric_limits<float>::infinity();
        for (std::size_t j = 0; j < shape.size(); ++j) {
          if (one_step(shape, radius, i, j)) expected = std::min(expected, in[j]);
        }
        ASSERT_EQ(out[i], expected) << "shape of " << shape.dims.size() << " axes, radius " << radius << ", cell " << i;
      }
    }
  }
}

TEST(GridRegion, ReachableRegionsAndTheirRuns) {
  const GridShape shape{{9, 5, 4}, {true, false, false}};
  const GridRegion reach = reachable_region(shape, 0, 1, 2);  // cell (0, 0, 0), two steps
  EXPECT_EQ(reach[0].start, 7);  // yaw wraps: 7, 8, 0, 1, 2
  EXPECT_EQ(reach[0].count, 5);
  EXPECT_EQ(reach[1].start, 0);
  EXPECT_EQ(reach[1].count, 3);
  std::vector<std::size_t> cells;
  for_each_run(shape, reach, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) cells.push_back(i);
  });
  std::vector<std::size_t> expected;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (one_step(shape, 2, 0, i)) expected.push_back(i);
  }
  std::sort(cells.begin(), cells.end());
  EXPECT_EQ(cells, expected);
  std::size_t runs = 0;
  for_each_run(shape, GridRegion{{0, 9}, {0, 5}, {0, 4}}, [&](std::size_t begin, std::size_t end) {
    ++runs;
    EXPECT_EQ(begin, 0U);
    EXPECT_EQ(end, shape.size());
  });
  EXPECT_EQ(runs, 1U);  // a whole grid is one run
}

TEST(ForEachNeighbour, VisitsEachNeighbourOnce) {
  const GridShape shape{{3, 4, 2, 5}, {true, false, false, true}};
  for (int radius : {1, 2}) {
    for (std::size_t i = 0; i < shape.size(); ++i) {
      std::multiset<std::size_t> seen;
      for_each_neighbour(shape, radius, i, [&](std::size_t j) { seen.insert(j); });
      std::size_t expected = 0;
      for (std::size_t j = 0; j < shape.size(); ++j) {
        if (!one_step(shape, radius, i, j)) continue;
        ++expected;
        EXPECT_EQ(seen.count(j), 1U);
      }
      EXPECT_EQ(seen.size(), expected);
    }
  }
}

// Cheapest path cost by enumerating every neighbour-to-neighbour path from start.
float brute_force(const GridShape& shape, int radius, const std::vector<std::vector<float>>& costs, std::size_t start,
                  int step) {
  if (step > static_cast<int>(costs.size())) return 0.0F;
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t next = 0; next < shape.size(); ++next) {
    if (!one_step(shape, radius, start, next)) continue;
    best = std::min(best, costs[step - 1][next] + brute_force(shape, radius, costs, next, step + 1));
  }
  return best;
}

TEST(LatticeDP, IsOptimalAgainstEnumerationOnTinyRandomLattices) {
  const GridShape shape{{4, 2, 3}, {true, false, false}};
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int steps = 1 + static_cast<int>(seed % 4);
    const int radius = seed % 3 == 0 ? 2 : 1;
    std::vector<std::vector<float>> costs;
    costs.reserve(static_cast<std::size_t>(steps));
    for (int t = 0; t < steps; ++t) costs.push_back(random_values(shape.size(), seed * 100 + t));
    LatticeDP dp(shape, radius, steps);
    const std::size_t start = seed % shape.size();
    dp.solve(start, [&](int t) { return costs[t - 1].data(); });
    const auto path = dp.path();
    ASSERT_EQ(path.size(), static_cast<std::size_t>(steps) + 1);
    EXPECT_EQ(path.front(), start);
    float cost = 0.0F;
    for (int t = 1; t <= steps; ++t) {
      EXPECT_TRUE(one_step(shape, radius, path[t - 1], path[t]));
      cost += costs[t - 1][path[t]];
    }
    EXPECT_NEAR(cost, brute_force(shape, radius, costs, start, 1), 1e-4) << "seed " << seed;
  }
}

TEST(LatticeDP, RejectsBadShapes) {
  EXPECT_THROW(LatticeDP(GridShape{{3}, {true, false}}, 1, 2), std::invalid_argument);
  EXPECT_THROW(LatticeDP(GridShape{{3, 4}, {true}}, 1, 2), std::invalid_argument);
  EXPECT_THROW(LatticeDP(GridShape{{3}, {true}}, 0, 2), std::invalid_argument);
}

}  // namespace
}  // namespace cinemesh
