// libccd collision and occlusion checks against cases worked out by hand.

#include "cinemesh/hil/ground_truth.hpp"

#include <gtest/gtest.h>

namespace cinemesh::hil {
namespace {

const OrientedBox kBox{Vec3(0, 0, 1), Vec3(1, 2, 1), 0.0};  // x in [-1, 1], y in [-2, 2], z in [0, 2]

TEST(Intersects, SpheresAgainstABoxAtKnownDistances) {
  EXPECT_TRUE(intersects(kBox, Sphere{Vec3(1.4, 0, 1), 0.5}));   // 0.1 m deep
  EXPECT_FALSE(intersects(kBox, Sphere{Vec3(1.6, 0, 1), 0.5}));  // 0.1 m clear
  // Past the corner the clearance is diagonal: (1, 2, 2) to (1.4, 2.4, 2.4) is 0.69 m.
  EXPECT_FALSE(intersects(kBox, Sphere{Vec3(1.4, 2.4, 2.4), 0.6}));
  EXPECT_TRUE(intersects(kBox, Sphere{Vec3(1.4, 2.4, 2.4), 0.75}));
}

TEST(Intersects, RotatedBoxesAndCylinders) {
  const OrientedBox turned{Vec3(0, 0, 1), Vec3(1, 1, 1), deg_to_rad(45.0)};  // its corner reaches x = 1.414
  EXPECT_TRUE(intersects(turned, Sphere{Vec3(1.6, 0, 1), 0.25}));
  EXPECT_FALSE(intersects(turned, Sphere{Vec3(1.8, 0, 1), 0.25}));
  const VerticalCylinder trunk{Vec3(5, 5, 0), 0.5, 3.0};
  EXPECT_TRUE(intersects(trunk, Sphere{Vec3(5.7, 5, 2), 0.25}));
  EXPECT_FALSE(intersects(trunk, Sphere{Vec3(5.8, 5, 2), 0.25}));
  EXPECT_FALSE(intersects(trunk, Sphere{Vec3(5, 5, 3.3), 0.25})) << "above the top";
}

TEST(GroundTruth, NearestObstacleAndCollisionsNameTheObstacle) {
  const GroundTruth truth({Obstacle{"box", {kBox}, 1.0}, Obstacle{"tree", {VerticalCylinder{Vec3(6, 0, 0), 0.3, 4.0}, Sphere{Vec3(6, 0, 4), 1.5}}, 0.6}});
  const GroundTruth::Nearest near_box = truth.nearest_obstacle(Sphere{Vec3(2, 0, 1), 0.25});
  EXPECT_NEAR(near_box.distance, 0.75, 1e-9);
  EXPECT_EQ(near_box.obstacle, "box #0");
  const GroundTruth::Nearest near_crown = truth.nearest_obstacle(Sphere{Vec3(6, 0, 7), 0.25});
  EXPECT_NEAR(near_crown.distance, 3.0 - 1.5 - 0.25, 1e-9);
  EXPECT_EQ(near_crown.obstacle, "tree #1");
  EXPECT_TRUE(truth.collisions(Sphere{Vec3(3, 0, 1), 0.25}).empty());
  const std::vector<std::string> hit = truth.collisions(Sphere{Vec3(6.4, 0, 2), 0.25});
  ASSERT_EQ(hit.size(), 1U);
  EXPECT_EQ(hit[0], "tree #1");
  EXPECT_LT(truth.nearest_obstacle(Sphere{Vec3(0, 0, 1), 0.25}).distance, 0.0) << "inside";
}

TEST(GroundTruth, OcclusionOfTheLineOfSight) {
  const GroundTruth truth({Obstacle{"wall", {OrientedBox{Vec3(0, 0, 2), Vec3(0.1, 5, 2), 0.0}}, 1.0}});
  EXPECT_TRUE(truth.occluded(Vec3(-5, 0, 2), Vec3(5, 0, 1)));
  EXPECT_FALSE(truth.occluded(Vec3(-5, 0, 6), Vec3(5, 0, 4.5))) << "over the top (z 5.25 at the wall)";
  EXPECT_TRUE(truth.occluded(Vec3(-5, 0, 6), Vec3(5, 0, 1))) << "through it (z 3.5 at the wall, its top at 4)";
  EXPECT_FALSE(truth.occluded(Vec3(-5, 6, 2), Vec3(5, 6, 1))) << "beside it";
  EXPECT_FALSE(truth.occluded(Vec3(-5, 0, 2), Vec3(-1, 0, 1))) << "stops short of it";
}

}  // namespace
}  // namespace cinemesh::hil
