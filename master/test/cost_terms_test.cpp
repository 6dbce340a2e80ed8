#include "cinemesh/master/cost_model.hpp"
#include "cinemesh/master/cost_terms.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace cinemesh {
namespace {

TEST(DistanceFalloff, DecreasesFromOneToZero) {
  EXPECT_DOUBLE_EQ(distance_falloff(1.0, 2.0, 6.0), 1.0);
  EXPECT_DOUBLE_EQ(distance_falloff(2.0, 2.0, 6.0), 1.0);
  EXPECT_DOUBLE_EQ(distance_falloff(4.0, 2.0, 6.0), 0.5);
  EXPECT_DOUBLE_EQ(distance_falloff(5.0, 2.0, 6.0), 0.25);
  EXPECT_DOUBLE_EQ(distance_falloff(6.0, 2.0, 6.0), 0.0);
  EXPECT_DOUBLE_EQ(distance_falloff(9.0, 2.0, 6.0), 0.0);
}

TEST(Visibility, LevelFrustumLookingAtTheActor) {
  PlannerConfig config;
  config.visibility_margin = 0.0;
  const ViewTangents view = visibility_tangents(config);  // Bebop 2: 80 x 50 degrees
  EXPECT_NEAR(view.horizontal, std::tan(deg_to_rad(40.0)), 1e-12);
  EXPECT_NEAR(view.vertical, std::tan(deg_to_rad(25.0)), 1e-12);
  const Vec3 actor = Vec3::Zero();
  const Vec3 camera(5.0, 0.0, 0.0);
  const auto seen = [&](const Vec3& other) { return sees(camera, other, actor, view.horizontal, view.vertical); };
  EXPECT_EQ(seen(Vec3(-3.0, 0.0, 0.0)), 1.0);  // behind the actor, in the shot
  EXPECT_EQ(seen(Vec3(4.0, -0.5, 0.0)), 1.0);  // between camera and actor
  EXPECT_EQ(seen(Vec3(5.0, 5.0, 0.0)), 0.0);   // beside the camera
  EXPECT_EQ(seen(Vec3(8.0, 0.0, 0.0)), 0.0);   // behind the camera
  EXPECT_EQ(seen(camera), 1.0);
  // The image is wider than it is tall: 39 degrees to the side is in, 26 degrees up is out.
  const auto at = [&](double yaw_deg, double pitch_deg) -> Vec3 {
    const double yaw = deg_to_rad(yaw_deg);
    const double pitch = deg_to_rad(pitch_deg);
    return camera + 3.0 * Vec3(-std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), std::sin(pitch));
  };
  EXPECT_EQ(seen(at(39.0, 0.0)), 1.0);
  EXPECT_EQ(seen(at(-39.0, 0.0)), 1.0);
  EXPECT_EQ(seen(at(41.0, 0.0)), 0.0);
  EXPECT_EQ(seen(at(0.0, 24.0)), 1.0);
  EXPECT_EQ(seen(at(0.0, -26.0)), 0.0);
  // A camera above the actor pitches down: a drone level with it, beyond the actor, is
  // above the image; one as far below the axis is in it only within 25 degrees.
  const Vec3 high(4.0, 0.0, 3.0);  // looks down 36.9 degrees
  EXPECT_EQ(sees(high, Vec3(-4.0, 0.0, 3.0), actor, view.horizontal, view.vertical), 0.0);
  EXPECT_EQ(sees(high, Vec3(-4.0, 0.0, -3.0), actor, view.horizontal, view.vertical), 1.0);
  // The margin widens the image on every side.
  config.visibility_margin = deg_to_rad(3.0);
  const ViewTangents wide = visibility_tangents(config);
  EXPECT_EQ(sees(camera, at(41.0, 0.0), actor, wide.horizontal, wide.vertical), 1.0);
}

TEST(Priors, ReadyMadePriorsOnCells) {
  const SphericalLattice lattice{LatticeConfig{}};  // phi step 18 degrees, theta step 22.5
  PriorSpec no_overhead;
  no_overhead.max_phi = deg_to_rad(36.0);
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({3, 0, 0}), {no_overhead}), 1.0);
  EXPECT_NEAR(prior_cost(lattice, lattice.index({3, 1, 0}), {no_overhead}), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({3, 2, 0}), {no_overhead}), 0.0);

  PriorSpec left;
  left.kind = PriorSpec::Kind::ActionLine;
  left.side = 1;
  left.weight = 2.0;
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({4, 3, 0}), {left}), 0.0);   // theta 90: left of the actor
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({12, 3, 0}), {left}), 2.0);  // theta 270: right
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({0, 3, 0}), {left}), 0.0);   // on the line

  PriorSpec distance;
  distance.kind = PriorSpec::Kind::PreferredDistance;
  distance.distance = 4.0;
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({0, 3, 2}), {distance}), 0.0);
  EXPECT_NEAR(prior_cost(lattice, lattice.index({0, 3, 5}), {distance}), 3.0 / 5.0, 1e-12);

  PriorSpec region;
  region.kind = PriorSpec::Kind::Region;
  region.theta_from = deg_to_rad(-30.0);
  region.theta_to = deg_to_rad(30.0);
  region.phi_from = 0.0;
  region.phi_to = std::numbers::pi / 2;
  region.rho_from = 0.0;
  region.rho_to = 3.0;
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({15, 3, 1}), {region}), 1.0);  // theta 337.5 = -22.5
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({1, 3, 1}), {region}), 1.0);
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({2, 3, 1}), {region}), 0.0);
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({1, 3, 2}), {region}), 0.0);  // 4 m: too far
  EXPECT_DOUBLE_EQ(prior_cost(lattice, lattice.index({1, 3, 1}), {region, distance}), 1.0 + 1.0 / 5.0);
}

// One wall 3.0-3.5 m in front of an actor at the origin, facing +x.
struct WallFixture : ::testing::Test {
  WallFixture()
      : world(rasterize({Obstacle{"box", {OrientedBox{Vec3(3.25, 0.0, 2.0), Vec3(0.25, 2.0, 2.0), 0.0}}, 1.0}},
                        {Vec3(-8, -8, 0), Vec3(8, 8, 8)}, 0.25),
              1.0) {
    config.lattice.n_theta = 4;
    config.lattice.n_phi = 2;
    config.lattice.n_rho = 6;  // 2..7 m
    config.lattice.phi_min = std::numbers::pi / 4;
    config.lattice.steps = 1;
    config.min_altitude = 0.0;
    config.weights.obstacle = 2.0;
    config.weights.occlusion = 3.0;
    ActorState actor;
    actor.position = Vec3(0.0, 0.1, 2.1);
    input.actor = {actor, actor};
  }
  CostBreakdown evaluate_cell(const SphericalLattice& lattice, const LatticeCell& cell) {
    CostModel model(lattice, config);
    const int index = lattice.index(cell);
    model.update(world, input.actor, {index});
    return model.evaluate({{index, index}});
  }
  PlanningWorld world;
  PlannerConfig config;
  PlanningInput input;
};

TEST_F(WallFixture, OcclusionIsTheMeanOccupancyAlongTheSegment) {
  const SphericalLattice lattice(config.lattice);
  // theta 0, phi 90 degrees: straight ahead at actor height, through the wall.
  // Samples every 0.25 m at 0.125, 0.375, ...: two fall in the wall (3.125 and 3.375).
  EXPECT_FLOAT_EQ(evaluate_cell(lattice, {0, 1, 0}).occlusion, 0.0F);  // 2 m: short of the wall
  EXPECT_NEAR(evaluate_cell(lattice, {0, 1, 2}).occlusion, 3.0 * 2 * 0.25 / 4.0, 1e-6);
  EXPECT_NEAR(evaluate_cell(lattice, {0, 1, 5}).occlusion, 3.0 * 2 * 0.25 / 7.0, 1e-6);
  EXPECT_FLOAT_EQ(evaluate_cell(lattice, {2, 1, 5}).occlusion, 0.0F);  // behind the actor: clear
}

TEST_F(WallFixture, ObstacleSumsOccupancyWithinRadius) {
  const SphericalLattice lattice(config.lattice);
  // 3 m ahead: the cell's voxel centre (3.125, 0.125, 2.125) is inside the wall.
  const CostBreakdown inside = evaluate_cell(lattice, {0, 1, 1});
  EXPECT_GT(inside.no_fly, 0.0);
  // 2 m ahead: voxel centre x = 2.125; wall voxels at x = 3.125 (1.0 m) count, 3.375 do not.
  // Within 1 m: offsets (dx = 1.0, dy = dz = 0) only -> one voxel of 0.25^3 m^3, weight 2.
  const CostBreakdown before = evaluate_cell(lattice, {0, 1, 0});
  EXPECT_NEAR(before.obstacle, 2.0 * 0.25 * 0.25 * 0.25, 1e-6);
  EXPECT_EQ(before.no_fly, 0.0);
  EXPECT_FLOAT_EQ(evaluate_cell(lattice, {2, 1, 0}).obstacle, 0.0F);
}

TEST_F(WallFixture, NoFlyBelowTheFloorAndOutsideTheWorld) {
  config.min_altitude = 2.5;
  const SphericalLattice lattice(config.lattice);
  EXPECT_GT(evaluate_cell(lattice, {2, 1, 0}).no_fly, 0.0);   // at actor height 2.1 m
  EXPECT_EQ(evaluate_cell(lattice, {2, 0, 0}).no_fly, 0.0);   // 45 degrees up: 3.5 m
  input.actor[1].position = Vec3(-6.5, 0.0, 2.1);             // the far cells leave the world
  EXPECT_GT(evaluate_cell(lattice, {2, 0, 5}).no_fly, 0.0);
}

// Four yaws round her at her height, at 2 and 4 m; the image as the camera's alone.
PlannerConfig four_cells_round_her() {
  PlannerConfig config;
  config.lattice.n_theta = 4;
  config.lattice.n_phi = 1;
  config.lattice.phi_min = config.lattice.phi_max = std::numbers::pi / 2;
  config.lattice.n_rho = 2;
  config.lattice.rho_min = 2.0;
  config.lattice.rho_max = 4.0;
  config.visibility_margin = 0.0;
  return config;
}

TEST(PairCosts, DiversityCollisionAndVisibilityOfTwoCells) {
  PlannerConfig config = four_cells_round_her();
  config.weights = {1.0, 10.0, 3.0, 0.0, 0.0, 0.0};
  config.diversity_d_min = 2.0;
  config.diversity_d_max = 6.0;
  config.collision_d_min = 1.0;
  config.collision_d_max = 3.0;
  const SphericalLattice lattice(config.lattice);
  CostModel model(lattice, config);
  // Opposite sides at 2 m: 4 m apart; each sees the other behind the actor.
  const int front = lattice.index({0, 0, 0});
  const int back = lattice.index({2, 0, 0});
  EXPECT_NEAR(model.pair(front, back, 0), 1.0 * 0.5 + 10.0 * 0.0 + 3.0 * 2.0, 1e-5);
  // At right angles: 2.83 m apart, each 45 degrees off the other's axis, outside its
  // 40-degree half image.
  const int side = lattice.index({1, 0, 0});
  const double d = 2.0 * std::sqrt(2.0);
  EXPECT_NEAR(model.pair(front, side, 0), (6.0 - d) / 4.0 + 10.0 * (3.0 - d) / 2.0, 1e-5);
  // Same ray, 2 m and 4 m: the near one is in the far one's shot, not the other way round.
  const int behind = lattice.index({0, 0, 1});
  EXPECT_NEAR(model.pair(front, behind, 0), 1.0 + 10.0 * 0.5 + 3.0 * 1.0, 1e-5);
  // The vectorized row is the same function.
  std::vector<float> row(lattice.size(), 0.0F);
  model.add_pair_costs(front, 0, row.data(), 0, row.size());
  for (int s = 0; s < lattice.size(); ++s) EXPECT_NEAR(row[s], model.pair(s, front, 0), 1e-5);
}

TEST(PairCosts, HerForecastsSpreadWidensThatStepsImage) {
  PlannerConfig config = four_cells_round_her();
  config.lattice.steps = 2;
  config.weights = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0};  // visibility alone
  config.spread_margin_max = deg_to_rad(10.0);
  const SphericalLattice lattice(config.lattice);
  const PlanningWorld world(rasterize({}, {Vec3(-8, -8, 0), Vec3(8, 8, 8)}, 0.25), 1.0);
  // At right angles each camera is 45 degrees off the other's axis: outside the
  // 40-degree half image, inside it widened by atan(0.5 m / 3 m) = 9.5 degrees.
  const int front = lattice.index({0, 0, 0});
  const int side = lattice.index({1, 0, 0});
  ActorState known, unsure;
  known.position = unsure.position = Vec3(0.0, 0.0, 1.0);
  unsure.position_sigma = 0.5;
  CostModel model(lattice, config);
  model.update(world, {known, known, unsure}, {front, side});
  EXPECT_FLOAT_EQ(model.pair(front, side, 1), 0.0F) << "step 1: she is known";
  EXPECT_FLOAT_EQ(model.pair(front, side, 2), 2.0F) << "step 2: each may have the other in its shot";
  EXPECT_FLOAT_EQ(model.pair(front, side, 0), 0.0F) << "step 0: the image as configured";
  std::vector<float> row(lattice.size(), 0.0F);
  model.add_pair_costs(front, 2, row.data(), 0, row.size());
  for (int s = 0; s < lattice.size(); ++s) EXPECT_NEAR(row[s], model.pair(s, front, 2), 1e-5);
  // Capped: no spread widens the image past spread_margin_max.
  config.spread_margin_max = deg_to_rad(4.0);
  CostModel capped(lattice, config);
  unsure.position_sigma = 50.0;
  capped.update(world, {known, known, unsure}, {front, side});
  EXPECT_FLOAT_EQ(capped.pair(front, side, 2), 0.0F);
}

}  // namespace
}  // namespace cinemesh
