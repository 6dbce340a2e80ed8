#include "cinemesh/onboard/local_planner.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include "test_obstacles.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace cinemesh {
namespace {

SignedDistanceField field_with(const std::vector<Obstacle>& obstacles) {
  return SignedDistanceField(rasterize(obstacles, {Vec3(-5, -8, 0), Vec3(15, 8, 8)}, 0.2));
}

using testing::box;

// A straight shot from `from` to `to` over the horizon, the actor 4 m beside it.
LocalPlanInput line_input(const LocalPlannerConfig& config, const Vec3& from, const Vec3& to) {
  LocalPlanInput input;
  input.start = from;
  for (int i = 0; i <= config.free_waypoints; ++i) {
    const double t = static_cast<double>(i) / config.free_waypoints;
    input.shot.emplace_back(from + t * (to - from));
    input.actor.emplace_back(input.shot.back() + Vec3(0.0, -4.0, -1.0));
  }
  return input;
}

TEST(MarginCost, MatchesTheThreeCases) {
  double slope = 0.0;
  EXPECT_DOUBLE_EQ(margin_cost(-0.5, 1.0, slope), 1.0);
  EXPECT_DOUBLE_EQ(slope, -1.0);
  EXPECT_DOUBLE_EQ(margin_cost(0.0, 1.0, slope), 0.5);  // continuous at the surface
  EXPECT_DOUBLE_EQ(margin_cost(0.5, 1.0, slope), 0.125);
  EXPECT_DOUBLE_EQ(slope, -0.5);
  EXPECT_DOUBLE_EQ(margin_cost(1.5, 1.0, slope), 0.0);
  EXPECT_DOUBLE_EQ(slope, 0.0);
}

TEST(LocalPlanner, AStepCannotHopOverAThinWall) {
  // Waypoints 2 m apart on either side of a 0.2 m wall, each 1 m clear of it: the
  // cost along the step sees the wall even though neither waypoint is near it.
  const SignedDistanceField field = field_with({box(Vec3(5, 0, 2), Vec3(0.2, 10, 4))});
  LocalPlannerConfig config;
  config.free_waypoints = 2;
  const LocalPlanner planner(config, field);
  LocalPlanInput input;
  input.start = Vec3(3.5, 0, 2);
  input.shot = {Vec3(3.5, 0, 2), Vec3(6.5, 0, 2), Vec3(8.5, 0, 2)};
  input.actor = {Vec3(3.5, 5, 2), Vec3(6.5, 5, 2), Vec3(8.5, 5, 2)};
  const LocalCosts crossing = planner.evaluate(input, input.shot, nullptr);
  EXPECT_GT(crossing.obstacle, 1.0);
  std::vector<Vec3> beside = input.shot;
  for (Vec3& p : beside) p.x() -= 6.0;  // the same steps, far from the wall
  EXPECT_DOUBLE_EQ(planner.evaluate(input, beside, nullptr).obstacle, 0.0);
}

/// How many components of evaluate()'s gradient at @p w match central finite
/// differences of the total cost within @p tolerance (relative, at least absolute).
int gradient_components_matching(const LocalPlanner& planner, const LocalPlanInput& input, const std::vector<Vec3>& w,
                                 double tolerance) {
  Eigen::MatrixX3d gradient;
  planner.evaluate(input, w, &gradient);
  int matching = 0;
  for (int i = 1; i <= planner.config().free_waypoints; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<Vec3> plus = w;
      std::vector<Vec3> minus = w;
      plus[i][axis] += 1e-6;
      minus[i][axis] -= 1e-6;
      const double numeric =
          (planner.evaluate(input, plus, nullptr).total() - planner.evaluate(input, minus, nullptr).total()) / 2e-6;
      if (std::abs(gradient(i - 1, axis) - numeric) <= tolerance * std::max(1.0, std::abs(numeric))) ++matching;
    }
  }
  return matching;
}

TEST(LocalPlanner, GradientsMatchFiniteDifferences) {
  const SignedDistanceField field = field_with({box(Vec3(5, 0, 2), Vec3(2, 2, 2)), box(Vec3(2, -3, 1), Vec3(1, 1, 2))});
  LocalPlannerConfig config;
  const LocalPlanner planner(config, field);
  LocalPlanInput input = line_input(config, Vec3(0, 0.3, 2.2), Vec3(10, 0.5, 2.5));
  input.others.push_back(input.shot);
  for (Vec3& p : input.others[0]) p += Vec3(0.4, 0.5, 0.2);
  SeededRandom random(3);
  std::vector<Vec3> w = input.shot;
  w[0] = input.start;
  for (std::size_t i = 1; i < w.size(); ++i) {
    w[i] += Vec3(random.uniform(-0.4, 0.4), random.uniform(-0.4, 0.4), random.uniform(-0.4, 0.4));
  }
  // The distance field is piecewise trilinear: allow for the rare kink inside a step.
  const int checked = gradient_components_matching(planner, input, w, 1e-3);
  EXPECT_GE(checked, 3 * config.free_waypoints - 3);
}

TEST(LocalPlanner, LeavesTheOtherCamerasImages) {
  // Another drone films the actor from behind us: we start in the middle of its image.
  const SignedDistanceField field = field_with({box(Vec3(40, 40, 2), Vec3(1, 1, 2))});
  LocalPlannerConfig config;
  const LocalPlanner planner(config, field);
  LocalPlanInput input = line_input(config, Vec3(0, 0, 3), Vec3(6, 0, 3));
  std::vector<Vec3> behind;
  for (std::size_t i = 0; i < input.shot.size(); ++i) {
    behind.emplace_back(input.actor[i] + 2.2 * (input.shot[i] - input.actor[i]) + Vec3(0.3, 0.0, 0.2));
  }
  input.others.push_back(behind);
  const LocalPlan plan = planner.plan(input);
  EXPECT_GT(plan.start_costs.out_of_shot, 1.0);
  EXPECT_LT(plan.costs.out_of_shot, 0.1 * plan.start_costs.out_of_shot);
  // Its gradient, alone, against finite differences (off the image's centre line).
  config.smooth_velocity = config.smooth_acceleration = 1e-3;
  config.shot = config.obstacle = config.occlusion = config.separation = 0.0;
  const LocalPlanner only_view(config, field);
  std::vector<Vec3> w = input.shot;
  for (std::size_t i = 1; i < w.size(); ++i) w[i] += Vec3(0.2, 0.1 * static_cast<double>(i % 3), -0.1);
  EXPECT_GT(only_view.evaluate(input, w, nullptr).out_of_shot, 0.0);
  EXPECT_EQ(gradient_components_matching(only_view, input, w, 1e-4), 3 * config.free_waypoints);
}

TEST(LocalPlanner, PushesAPathOutOfAnObstacle) {
  const SignedDistanceField field = field_with({box(Vec3(5, 0, 2), Vec3(2, 2, 2))});
  LocalPlannerConfig config;
  config.occlusion = 0.0;
  config.shot = 0.1;
  const LocalPlanner planner(config, field);
  // Off the box's centre line: in its middle the inside distance pushes only along
  // the path, a saddle no gradient method leaves (the master's plan avoids it).
  const LocalPlanInput input = line_input(config, Vec3(0, 0.5, 2), Vec3(10, 0.5, 2));
  EXPECT_LT(field.value(input.shot[10]), 0.0);  // the shot goes through the box
  const LocalPlan plan = planner.plan(input);
  double closest = 1e9;  // along the whole path, not only at the waypoints
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    for (int k = 0; k <= 10; ++k) {
      closest = std::min(closest, field.value(plan.waypoints[i - 1] + 0.1 * k * (plan.waypoints[i] - plan.waypoints[i - 1])));
    }
  }
  EXPECT_GE(closest, config.obstacle_clearance + 0.9 * config.obstacle_margin) << "the body clear of the box by the margin";
  EXPECT_LT(plan.costs.total(), plan.start_costs.total());
}

TEST(LocalPlanner, ACameraBehindAPillarMovesToSeeTheActor) {
  const SignedDistanceField field = field_with({box(Vec3(3, 0, 2), Vec3(1.2, 1.2, 4))});
  LocalPlannerConfig config;
  const LocalPlanner planner(config, field);
  LocalPlanInput input;
  input.start = Vec3(0, 0.3, 2);
  for (int i = 0; i <= config.free_waypoints; ++i) {
    input.shot.emplace_back(0, 0.3, 2);
    input.actor.emplace_back(6, 0, 1);
  }
  const LocalPlan plan = planner.plan(input);
  EXPECT_GT(plan.start_costs.occlusion, 0.0);
  EXPECT_LT(plan.costs.occlusion, 0.2 * plan.start_costs.occlusion);
  // By the end of the horizon the line of sight is clear of the pillar.
  const Vec3& last = plan.waypoints.back();
  for (int k = 0; k <= 20; ++k) EXPECT_GT(field.value(last + (k / 20.0) * (input.actor.back() - last)), 0.0);
}

TEST(LocalPlanner, TwoDronesKeepAMetreApart) {
  const SignedDistanceField field = field_with({});
  LocalPlannerConfig config;
  const LocalPlanner planner(config, field);
  LocalPlanInput input = line_input(config, Vec3(0, 0, 2), Vec3(10, 0, 2));
  input.others.push_back(line_input(config, Vec3(10, 0.1, 2), Vec3(0, 0.1, 2)).shot);  // head-on
  const LocalPlan plan = planner.plan(input);
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    EXPECT_GE((plan.waypoints[i] - input.others[0][i]).norm(), 1.0) << "waypoint " << i;
  }
}

TEST(LocalPlanner, NeverReturnsWorseThanItsStartAndCovariantBeatsPlain) {
  const SignedDistanceField field = field_with({box(Vec3(5, 0, 2), Vec3(2, 2, 2)), box(Vec3(8, 2, 1), Vec3(1, 1, 3))});
  LocalPlannerConfig config;
  config.max_iterations = 5000;
  const LocalPlanner planner(config, field);
  SeededRandom random(9);
  int covariant_iterations = 0;
  int plain_iterations = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Vec3 from(random.uniform(-1, 1), random.uniform(-2, 2), random.uniform(1.5, 3));
    const Vec3 to(random.uniform(8, 11), random.uniform(-2, 2), random.uniform(1.5, 3));
    const LocalPlanInput input = line_input(config, from, to);
    const LocalPlan covariant = planner.plan(input);
    EXPECT_LE(covariant.costs.total(), covariant.start_costs.total());
    EXPECT_EQ(covariant.waypoints.front(), from);
    // Plain descent, asked to reach the same cost (1 % slack).
    const LocalPlan plain = planner.plan_plain(input, 0.002, 1.01 * covariant.costs.total());
    EXPECT_LE(plain.costs.total(), plain.start_costs.total());
    covariant_iterations += covariant.iterations;
    plain_iterations += plain.iterations;
  }
  // Over all trials (single cases may go either way).
  EXPECT_LT(covariant_iterations, plain_iterations);
  std::cout << "covariant " << covariant_iterations << " iterations, plain " << plain_iterations << "\n";
  EXPECT_THROW(planner.plan(LocalPlanInput{}), std::invalid_argument);
}

}  // namespace
}  // namespace cinemesh
