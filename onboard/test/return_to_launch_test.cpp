#include "cinemesh/onboard/flight_controller.hpp"

#include "cinemesh/common/occupancy_grid.hpp"

#include "test_obstacles.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace cinemesh {
namespace {

using testing::box;

// A shelter round the drone: a roof, walls on three sides, and inside it a baffle
// that leaves only a way round its end; the open side faces away from launch.
std::vector<Obstacle> shelter() {
  return {box(Vec3(0, 0, 3.5), Vec3(6, 6, 0.4)),     box(Vec3(-3, 0, 1.75), Vec3(0.4, 6.4, 3.5)),
          box(Vec3(0, 3, 1.75), Vec3(6, 0.4, 3.5)),  box(Vec3(0, -3, 1.75), Vec3(6, 0.4, 3.5)),
          box(Vec3(1.5, -1.25, 1.75), Vec3(0.4, 3.5, 3.5))};
}

double closest_approach(const std::vector<Vec3>& path, const SignedDistanceField& field) {
  double closest = 1e9;
  for (std::size_t k = 1; k < path.size(); ++k) {
    for (int s = 0; s <= 10; ++s) closest = std::min(closest, field.value(path[k - 1] + (path[k] - path[k - 1]) * (s / 10.0)));
  }
  return closest;
}

TEST(ReturnToLaunch, FindsTheWayOutFromUnderCoverRoundABaffle) {
  const SignedDistanceField field(rasterize(shelter(), {Vec3(-12, -8, 0), Vec3(12, 8, 10)}, 0.2));
  const Vec3 from(0, 0, 1.8), launch(-9, 0, 0);
  const std::vector<Vec3> path = return_to_launch_path(from, launch, 6.0, field);
  ASSERT_GE(path.size(), 2U);
  EXPECT_EQ(path.front(), from);
  EXPECT_LT((path.back() - launch).norm(), 1e-9);
  EXPECT_GT(closest_approach(path, field), 0.5) << "the way out keeps clear of roof, walls and baffle";
  // It leaves the shelter by the open side (x > 3) before it climbs above the roof.
  const auto first_high = std::find_if(path.begin(), path.end(), [](const Vec3& p) { return p.z() > 3.0; });
  ASSERT_NE(first_high, path.end());
  EXPECT_GT(first_high->x(), 3.0);
  EXPECT_NEAR(std::max_element(path.begin(), path.end(), [](const Vec3& a, const Vec3& b) { return a.z() < b.z(); })->z(),
              6.0, 1e-9);
}

TEST(ReturnToLaunch, UnderOpenSkyClimbsWhereItIs) {
  const SignedDistanceField field(rasterize({box(Vec3(5, 5, 1), Vec3(1, 1, 2))}, {Vec3(-12, -8, 0), Vec3(12, 8, 10)}, 0.2));
  const Vec3 from(0, 0, 2), launch(-6, 2, 0);
  const std::vector<Vec3> path = return_to_launch_path(from, launch, 5.0, field);
  // Straight up at 1 m/s (waypoints every 0.5 s), across at 2 m/s, straight down.
  ASSERT_GE(path.size(), 8U);
  for (std::size_t k = 1; k <= 6; ++k) {
    EXPECT_NEAR(path[k].x(), 0.0, 1e-9);
    EXPECT_NEAR(path[k].z(), 2.0 + 0.5 * static_cast<double>(k), 1e-9);
  }
  EXPECT_LT((path.back() - launch).norm(), 1e-9);
  for (std::size_t k = 1; k < path.size(); ++k) EXPECT_LE((path[k] - path[k - 1]).norm(), 1.0 + 1e-9);
}

TEST(LandingPath, LandsWhereItIsUnderOpenSky) {
  const SignedDistanceField field(rasterize({box(Vec3(5, 5, 1), Vec3(1, 1, 2))}, {Vec3(-12, -8, 0), Vec3(12, 8, 10)}, 0.2));
  const std::vector<Vec3> path = landing_path(Vec3(0, 0, 4), field);
  ASSERT_EQ(path.size(), 1U);
  EXPECT_EQ(path.front(), Vec3(0, 0, 4));
}

TEST(LandingPath, OverARoofItFirstFliesToTheNearestOpenColumn) {
  // A roof 2 m up under a drone at 4 m: landing straight down would put it on the roof.
  const SignedDistanceField field(rasterize({box(Vec3(0, 0, 2), Vec3(4, 4, 0.4))}, {Vec3(-12, -8, 0), Vec3(12, 8, 10)}, 0.2));
  const Vec3 from(0.5, 0, 4);
  const std::vector<Vec3> path = landing_path(from, field);
  ASSERT_GE(path.size(), 2U);
  EXPECT_EQ(path.front(), from);
  for (const Vec3& p : path) EXPECT_NEAR(p.z(), 4.0, 1e-9) << "it keeps its height until it is clear";
  for (std::size_t k = 1; k < path.size(); ++k) EXPECT_LE((path[k] - path[k - 1]).norm(), 0.5 + 1e-9) << "1 m/s";
  const Vec3& spot = path.back();
  EXPECT_GT(std::max(std::abs(spot.x()), std::abs(spot.y())), 2.0) << "off the roof";
  EXPECT_LT((spot - from).head<2>().norm(), 5.0) << "the nearest open column, not a far one";
  for (double z = 0.5; z <= 4.0; z += 0.25) EXPECT_GT(field.value(Vec3(spot.x(), spot.y(), z)), 0.9) << z;
}

}  // namespace
}  // namespace cinemesh
