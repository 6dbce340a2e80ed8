#include "cinemesh/common/signed_distance_field.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cinemesh {
namespace {

// A 2 m cube at the origin, its faces on voxel faces of a 0.25 m grid.
SignedDistanceField cube_field() {
  const Obstacle cube{"box", {OrientedBox{Vec3(0, 0, 0), Vec3(1, 1, 1), 0.0}}, 1.0};
  return SignedDistanceField(rasterize({cube}, {Vec3(-4, -4, -4), Vec3(4, 4, 4)}, 0.25));
}

TEST(SignedDistanceField, DistanceToTheFacesOutsideAndInside) {
  const SignedDistanceField field = cube_field();
  EXPECT_NEAR(field.value(Vec3(2.125, 0.125, 0.125)), 1.125, 1e-6);   // 1.125 m from the face x = 1
  EXPECT_NEAR(field.value(Vec3(1.125, 0.125, 0.125)), 0.125, 1e-6);
  EXPECT_NEAR(field.value(Vec3(0.125, 0.125, 0.125)), -0.875, 1e-6);  // inside: 0.875 m to the face
  EXPECT_NEAR(field.value(Vec3(1.0, 0.125, 0.125)), 0.0, 1e-6);       // on the face, between centres
  EXPECT_NEAR(field.value(Vec3(1.6, 0.125, 0.125)), 0.6, 1e-6);       // linear along the axis
  // Off a corner the half-voxel correction is an approximation: centre-to-centre
  // distance less half a voxel, within a few centimetres of the true 1.95 m.
  EXPECT_NEAR(field.value(Vec3(2.125, 2.125, 2.125)), std::sqrt(3.0) * 1.25 - 0.125, 1e-6);
  EXPECT_NEAR(field.value(Vec3(2.125, 2.125, 2.125)), std::sqrt(3.0) * 1.125, 0.1);
}

TEST(SignedDistanceField, GradientMatchesFiniteDifferencesAndPointsOutwards) {
  const SignedDistanceField field = cube_field();
  SeededRandom random(5);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(random.uniform(-3.5, 3.5), random.uniform(-3.5, 3.5), random.uniform(-3.5, 3.5));
    Vec3 gradient;
    field.value(p, gradient);
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 step = Vec3::Zero();
      step[axis] = 1e-5;
      const double numeric = (field.value(p + step) - field.value(p - step)) / 2e-5;
      // Trilinear cells meet with kinks: skip points within the step of a cell boundary.
      const double cell = (p[axis] + 4.0) / 0.25 - 0.5;
      if (std::abs(cell - std::round(cell)) < 1e-3) continue;
      EXPECT_NEAR(gradient[axis], numeric, 1e-4) << p.transpose();
    }
  }
  Vec3 gradient;
  field.value(Vec3(2.1, 0.1, 0.1), gradient);
  EXPECT_GT(gradient.x(), 0.9);
  EXPECT_NEAR(gradient.y(), 0.0, 1e-9);
  field.value(Vec3(-0.6, 0.1, 0.1), gradient);  // inside, nearer the face x = -1
  EXPECT_LT(gradient.x(), -0.9);
}

TEST(SignedDistanceField, OutsideTheGridAndBadPointsAreSafe) {
  const SignedDistanceField field = cube_field();
  const double edge = field.value(Vec3(3.875, 0.125, 0.125));
  EXPECT_NEAR(field.value(Vec3(13.875, 0.125, 0.125)), edge + 10.0, 1e-6);
  Vec3 gradient;
  EXPECT_TRUE(std::isnan(field.value(Vec3(std::nan(""), 0.0, 0.0), gradient)));
  EXPECT_EQ(gradient, Vec3::Zero());
  EXPECT_TRUE(std::isnan(field.value(Vec3(INFINITY, 0.0, 0.0))));
}

TEST(SignedDistanceField, EmptyWorldIsFreeEverywhere) {
  const SignedDistanceField field(OccupancyGrid({Vec3(0, 0, 0), Vec3(2, 2, 2)}, 0.5, 0.0F));
  EXPECT_GT(field.value(Vec3(1, 1, 1)), 5.0);
}

}  // namespace
}  // namespace cinemesh
