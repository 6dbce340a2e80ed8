#include "cinemesh/common/occupancy_grid.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace cinemesh {
namespace {

OccupancyGrid random_grid(std::uint64_t seed, double fill) {
  OccupancyGrid grid({Vec3(0, 0, 0), Vec3(3.0, 2.5, 2.0)}, 0.25, 0.0F);
  SeededRandom random(seed);
  for (float& v : grid.data()) v = random.uniform(0.0, 1.0) < fill ? 1.0F : 0.0F;
  return grid;
}

TEST(Rasterize, BoxCoversTheVoxelsWhoseCentresItContains) {
  Obstacle box{"box", {OrientedBox{Vec3(1.0, 1.0, 1.0), Vec3(0.5, 0.5, 0.5), 0.0}}, 1.0};
  const OccupancyGrid grid = rasterize({box}, {Vec3(0, 0, 0), Vec3(2, 2, 2)}, 0.25);
  int occupied = 0;
  for (float v : grid.data()) occupied += v > 0.0F ? 1 : 0;
  EXPECT_EQ(occupied, 4 * 4 * 4);  // centres 0.625 .. 1.375 on each axis
  EXPECT_FLOAT_EQ(grid.value_at(Vec3(1.0, 1.0, 1.0), -1.0F), 1.0F);
  EXPECT_FLOAT_EQ(grid.value_at(Vec3(0.2, 1.0, 1.0), -1.0F), 0.0F);
  EXPECT_FLOAT_EQ(grid.value_at(Vec3(5.0, 1.0, 1.0), -1.0F), -1.0F);
}

TEST(Rasterize, KeepsTheHighestQuantizedOccupancy) {
  Obstacle foliage{"tree", {Sphere{Vec3(1, 1, 1), 0.6}}, 0.6};
  Obstacle trunk{"cylinder", {VerticalCylinder{Vec3(1, 1, 0), 0.2, 1.0}}, 1.0};
  const OccupancyGrid grid = rasterize({foliage, trunk}, {Vec3(0, 0, 0), Vec3(2, 2, 2)}, 0.1);
  EXPECT_FLOAT_EQ(grid.value_at(Vec3(1.03, 1.03, 0.55), 0.0F), 1.0F);
  EXPECT_FLOAT_EQ(grid.value_at(Vec3(1.03, 1.03, 1.45), 0.0F), 76.0F / 127.0F);  // 0.6 quantized
  EXPECT_EQ(occupancy_level(0.001), 1);
  EXPECT_EQ(occupancy_level(0.0), 0);
  EXPECT_EQ(occupancy_level(1.0), kOccupancyLevels);
}

TEST(Rasterize, RotatedBoxAndWallYaw) {
  // A 4 m x 0.2 m box turned by 90 degrees lies along y.
  Obstacle box{"box", {OrientedBox{Vec3(2.0, 2.0, 0.5), Vec3(2.0, 0.1, 0.5), std::numbers::pi / 2}}, 1.0};
  const OccupancyGrid grid = rasterize({box}, {Vec3(0, 0, 0), Vec3(4, 4, 1)}, 0.1);
  EXPECT_GT(grid.value_at(Vec3(2.02, 3.5, 0.5), 0.0F), 0.0F);
  EXPECT_EQ(grid.value_at(Vec3(3.5, 2.02, 0.5), 0.0F), 0.0F);
}

TEST(DistanceToOccupied, MatchesBruteForce) {
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    const OccupancyGrid grid = random_grid(seed, 0.02);
    const VoxelGrid<float> distance = distance_to_occupied(grid);
    const auto& d = grid.dims();
    for (int k = 0; k < d[2]; ++k) {
      for (int j = 0; j < d[1]; ++j) {
        for (int i = 0; i < d[0]; ++i) {
          double best = std::numeric_limits<double>::infinity();
          for (int kk = 0; kk < d[2]; ++kk)
            for (int jj = 0; jj < d[1]; ++jj)
              for (int ii = 0; ii < d[0]; ++ii)
                if (grid.at(ii, jj, kk) > 0.0F) best = std::min(best, (grid.center(i, j, k) - grid.center(ii, jj, kk)).norm());
          ASSERT_NEAR(distance.at(i, j, k), best, 1e-4) << "seed " << seed << " voxel " << i << "," << j << "," << k;
        }
      }
    }
  }
}

TEST(DistanceToOccupied, EmptyGridIsFarEverywhere) {
  const OccupancyGrid grid({Vec3(0, 0, 0), Vec3(2, 2, 2)}, 0.5, 0.0F);
  const VoxelGrid<float> distance = distance_to_occupied(grid);
  for (float v : distance.data()) EXPECT_GE(v, 6.0F);
}

TEST(OccupancyWithinRadius, MatchesBruteForceBallSum) {
  const OccupancyGrid grid = random_grid(7, 0.1);
  const double radius = 0.6;
  const VoxelGrid<float> field = occupancy_within_radius(grid, radius);
  const auto& d = grid.dims();
  const double volume = std::pow(grid.resolution(), 3);
  for (int k = 0; k < d[2]; ++k) {
    for (int j = 0; j < d[1]; ++j) {
      for (int i = 0; i < d[0]; ++i) {
        double sum = 0.0;
        for (int kk = 0; kk < d[2]; ++kk)
          for (int jj = 0; jj < d[1]; ++jj)
            for (int ii = 0; ii < d[0]; ++ii)
              if ((grid.center(i, j, k) - grid.center(ii, jj, kk)).norm() <= radius + 1e-9) sum += grid.at(ii, jj, kk);
        ASSERT_NEAR(field.at(i, j, k), sum * volume, 1e-5);
      }
    }
  }
}

TEST(OccupancyWithinRadius, OneVoxelGivesItsVolumeAroundIt) {
  OccupancyGrid grid({Vec3(0, 0, 0), Vec3(3, 3, 3)}, 0.5, 0.0F);
  grid.at(3, 3, 3) = 1.0F;
  const VoxelGrid<float> field = occupancy_within_radius(grid, 1.0);
  EXPECT_FLOAT_EQ(field.at(3, 3, 3), 0.125F);
  EXPECT_FLOAT_EQ(field.at(5, 3, 3), 0.125F);  // 1.0 m away: inside
  EXPECT_FLOAT_EQ(field.at(5, 4, 3), 0.0F);    // 1.12 m away: outside
}

}  // namespace
}  // namespace cinemesh

namespace cinemesh {
namespace {

TEST(Rasterize, ThinPostsAreKept) {
  // A 0.24 m post centred on a voxel corner touches four voxels, none at its centre.
  Obstacle post{"cylinder", {VerticalCylinder{Vec3(5.0, -4.0, 0.0), 0.12, 4.0}}, 1.0};
  const OccupancyGrid grid = rasterize({post}, {Vec3(0, -8, 0), Vec3(8, 0, 6)}, 0.25);
  int occupied = 0;
  for (float v : grid.data()) occupied += v > 0.0F ? 1 : 0;
  EXPECT_EQ(occupied, 4 * 16);
}

TEST(ClosestPoint, OnEachShape) {
  EXPECT_LT((closest_point(Sphere{Vec3(0, 0, 0), 1.0}, Vec3(3, 0, 0)) - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((closest_point(VerticalCylinder{Vec3(0, 0, 0), 1.0, 2.0}, Vec3(0, 3, 5)) - Vec3(0, 1, 2)).norm(), 1e-12);
  const OrientedBox turned{Vec3(0, 0, 0), Vec3(2, 0.5, 1), std::numbers::pi / 2};
  EXPECT_LT((closest_point(turned, Vec3(3, 0, 0)) - Vec3(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((closest_point(turned, Vec3(0.1, 0.2, 0.3)) - Vec3(0.1, 0.2, 0.3)).norm(), 1e-12);
}

}  // namespace
}  // namespace cinemesh
