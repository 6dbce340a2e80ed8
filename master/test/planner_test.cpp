#include "cinemesh/master/exact_planner.hpp"
#include "cinemesh/master/director.hpp"
#include "cinemesh/master/greedy_planner.hpp"
#include "cinemesh/master/reference_planner.hpp"

#include "test_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <limits>
#include <random>
#include <set>

namespace cinemesh {
namespace {

using test::random_input;
using test::small_world;

std::vector<std::vector<int>> paths_of(const Plan& plan) {
  std::vector<std::vector<int>> paths;
  for (const DronePlan& d : plan.drones) paths.push_back(d.cells);
  return paths;
}

void expect_neighbour_steps(const SphericalLattice& lattice, const Plan& plan) {
  for (const DronePlan& d : plan.drones) {
    ASSERT_EQ(d.cells.size(), static_cast<std::size_t>(lattice.steps()) + 1);
    for (std::size_t t = 1; t < d.cells.size(); ++t) {
      EXPECT_TRUE(lattice.are_neighbours(d.cells[t - 1], d.cells[t])) << "drone " << d.id << " step " << t;
    }
  }
}

TEST(GreedyPlanner, EqualsExactForOneDrone) {
  const Scenario s = small_world();
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  GreedyPlanner greedy(s.planner, world);
  ExactPlanner exact(s.planner, world, 1);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const PlanningInput input = random_input(s, seed, 1);
    const Plan g = greedy.plan(input);
    const Plan e = exact.plan(input);
    EXPECT_EQ(paths_of(g), paths_of(e)) << "seed " << seed;
    EXPECT_NEAR(g.costs.total(), e.costs.total(), 1e-4);
  }
}

TEST(ExactPlanner, NeverWorseThanGreedyOrRefined) {
  const Scenario s = small_world();
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  GreedyPlanner greedy(s.planner, world);
  PlannerConfig refined_config = s.planner;
  refined_config.refine = true;
  GreedyPlanner refined(refined_config, world);
  ExactPlanner exact(s.planner, world, 2);
  int strictly_better = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const PlanningInput input = random_input(s, seed, 2);
    const double g = greedy.plan(input).costs.total();
    const Plan r = refined.plan(input);
    const Plan e = exact.plan(input);
    EXPECT_LE(e.costs.total(), g + 1e-4) << "seed " << seed;
    EXPECT_LE(e.costs.total(), r.costs.total() + 1e-4) << "seed " << seed;
    EXPECT_LE(r.costs.total(), g + 1e-4) << "seed " << seed;  // refinement never makes it worse
    expect_neighbour_steps(SphericalLattice(s.planner.lattice), e);
    expect_neighbour_steps(SphericalLattice(s.planner.lattice), r);
    if (e.costs.total() < g - 1e-3) ++strictly_better;
  }
  EXPECT_GT(strictly_better, 0);  // the greedy gap exists on these cases
}

TEST(ExactPlanner, ThreeDronesOnATinyLattice) {
  const Scenario s = small_world("{n_theta: 4, n_phi: 2, n_rho: 2, steps: 2}");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  GreedyPlanner greedy(s.planner, world);
  ExactPlanner exact(s.planner, world, 3);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PlanningInput input = random_input(s, seed, 3);
    EXPECT_LE(exact.plan(input).costs.total(), greedy.plan(input).costs.total() + 1e-4);
  }
}

TEST(ExactPlanner, MatchesEnumerationOfAllJointPaths) {
  const Scenario s = small_world("{n_theta: 4, n_phi: 2, n_rho: 2, steps: 2}");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  const SphericalLattice lattice(s.planner.lattice);
  ExactPlanner exact(s.planner, world, 2);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PlanningInput input = random_input(s, seed, 2);
    const int a0 = lattice.nearest_cell(input.drones[0], input.actor[0]);
    const int b0 = lattice.nearest_cell(input.drones[1], input.actor[0]);
    CostModel model(lattice, s.planner);
    model.update(world, input.actor, {a0, b0});
    double best = std::numeric_limits<double>::infinity();
    for (int a1 : lattice.neighbours(a0))
      for (int a2 : lattice.neighbours(a1))
        for (int b1 : lattice.neighbours(b0))
          for (int b2 : lattice.neighbours(b1)) best = std::min(best, model.evaluate({{a0, a1, a2}, {b0, b1, b2}}).total());
    EXPECT_NEAR(exact.plan(input).costs.total(), best, 1e-3 * std::max(1.0, best)) << "seed " << seed;
  }
}

TEST(ExactPlanner, RefusesProductsTooLargeToHold) {
  const Scenario s = small_world("{}");  // 576 cells: 576^3 joint states
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  EXPECT_THROW(ExactPlanner(s.planner, world, 3), std::invalid_argument);
}

TEST(GreedyPlanner, PathsMoveBetweenNeighboursAndStartAtTheDronesCells) {
  const Scenario s = small_world("{n_theta: 16, n_phi: 6, n_rho: 6, steps: 5, neighbour_radius: 2}");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  const SphericalLattice lattice(s.planner.lattice);
  GreedyPlanner planner(s.planner, world);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PlanningInput input = random_input(s, seed, 4);
    const Plan plan = planner.plan(input);
    expect_neighbour_steps(lattice, plan);
    const std::vector<ActorState> actor = in_lattice_frame(input, s.planner.lattice.follow_heading).actor;
    for (std::size_t i = 0; i < plan.drones.size(); ++i) {
      EXPECT_EQ(plan.drones[i].cells.front(), lattice.nearest_cell(input.drones[i], actor[0]));
      // The shot starts at the drone itself, then goes through its cells.
      EXPECT_EQ(plan.drones[i].positions.front(), input.drones[i]);
      for (std::size_t t = 1; t < plan.drones[i].cells.size(); ++t) {
        EXPECT_LT((plan.drones[i].positions[t] - lattice.world_position(plan.drones[i].cells[t], actor[t])).norm(),
                  1e-9);
      }
    }
  }
}

TEST(GreedyPlanner, IsDeterministic) {
  const Scenario s = small_world("{}");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  GreedyPlanner a(s.planner, world);
  GreedyPlanner b(s.planner, world);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PlanningInput input = random_input(s, seed, 3);
    const Plan first = a.plan(input);
    a.plan(random_input(s, seed + 100, 3));  // state from another plan must not leak
    const Plan again = a.plan(input);
    const Plan fresh = b.plan(input);
    EXPECT_EQ(paths_of(first), paths_of(again));
    EXPECT_EQ(paths_of(first), paths_of(fresh));
    EXPECT_EQ(first.costs.total(), again.costs.total());
    EXPECT_EQ(first.costs.total(), fresh.costs.total());
  }
}

TEST(ReferencePlanner, AgreesWithTheFastPlanner) {
  for (const char* lattice : {"{}", "{n_theta: 8, n_phi: 3, n_rho: 5, steps: 3}"}) {
    Scenario s = small_world(lattice);
    s.planner.refine = false;  // the reference is the paper's greedy pass
    const PlanningWorld world = PlanningWorld::from_scenario(s);
    GreedyPlanner fast(s.planner, world);
    ReferencePlanner reference(s.planner, world);
    int identical = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const PlanningInput input = random_input(s, seed, 3);
      const Plan f = fast.plan(input);
      const Plan r = reference.plan(input);
      EXPECT_NEAR(f.costs.total(), r.costs.total(), 1e-3 * std::max(1.0, r.costs.total())) << "seed " << seed;
      EXPECT_NEAR(f.costs.obstacle, r.costs.obstacle, 1e-3 * std::max(1.0, r.costs.obstacle));
      EXPECT_NEAR(f.costs.occlusion, r.costs.occlusion, 1e-3 * std::max(1.0, r.costs.occlusion));
      if (paths_of(f) == paths_of(r)) ++identical;
    }
    EXPECT_GE(identical, 9) << "float ties may split at most one case";
  }
}

// The same scene turned by 90 degrees and moved by whole voxels.
Scenario transformed_world(bool transform) {
  const auto p = [&](double x, double y) {
    const double tx = transform ? -y + 2.0 : x;
    const double ty = transform ? x - 1.5 : y;
    return "[" + std::to_string(tx) + ", " + std::to_string(ty) + "]";
  };
  const double yaw = transform ? 90.0 : 0.0;
  const std::string obstacles = "\n  - {type: box, center: " + p(2.6, 1.1).insert(p(2.6, 1.1).size() - 1, ", 1.5") +
                                ", size: [0.9, 2.3, 3.0], yaw_deg: " + std::to_string(yaw) + "}" +
                                "\n  - {type: tree, base: " + p(-2.1, 2.9) +
                                ", trunk_height: 2.5, crown_radius: 1.3, occupancy: 0.7}" +
                                "\n  - {type: wall, from: " + p(-3.1, -2.6) + ", to: " + p(1.9, -3.3) +
                                ", thickness: 0.4, height: 4.1}\n";
  Scenario s = small_world("{}", obstacles);
  if (transform) {
    s.world.bounds.min = Vec3(-8.0, -11.5, 0.0);
    s.world.bounds.max = Vec3(12.0, 8.5, 9.0);
  }
  return s;
}

// A quarter turn and a shift of the world, the actor and the drones: the same plan,
// in the heading-aligned lattice's cells and, in either frame, in world positions.
void expect_invariant_under_a_quarter_turn(bool follow_heading) {
  Scenario original = transformed_world(false);
  Scenario moved = transformed_world(true);
  original.planner.lattice.follow_heading = moved.planner.lattice.follow_heading = follow_heading;
  // The greedy pass: refinement keeps a change only for a relative gain, which the float
  // rounding of the moved world's cost maps can tip either way on a near tie.
  original.planner.refine = moved.planner.refine = false;
  const PlanningWorld world_a = PlanningWorld::from_scenario(original);
  const PlanningWorld world_b = PlanningWorld::from_scenario(moved);
  GreedyPlanner a(original.planner, world_a);
  GreedyPlanner b(moved.planner, world_b);
  const auto move = [](Vec3 v) { return Vec3(-v.y() + 2.0, v.x() - 1.5, v.z()); };
  int near_obstacles = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    PlanningInput input = random_input(original, seed, 3);
    PlanningInput turned = input;
    for (ActorState& state : turned.actor) {
      state.position = move(state.position);
      state.heading += std::numbers::pi / 2;
    }
    for (Vec3& drone : turned.drones) drone = move(drone);
    const Plan pa = a.plan(input);
    const Plan pb = b.plan(turned);
    if (follow_heading) {
      EXPECT_EQ(paths_of(pa), paths_of(pb)) << "seed " << seed;
    }
    for (std::size_t i = 0; i < pa.drones.size(); ++i) {
      for (std::size_t t = 0; t < pa.drones[i].positions.size(); ++t) {
        EXPECT_LT((move(pa.drones[i].positions[t]) - pb.drones[i].positions[t]).norm(), 1e-6) << "seed " << seed;
      }
    }
    EXPECT_NEAR(pa.costs.total(), pb.costs.total(), 1e-3 * std::max(1.0, pa.costs.total()));
    if (pa.costs.obstacle + pa.costs.occlusion + pa.costs.no_fly > 0.0) ++near_obstacles;
  }
  EXPECT_GE(near_obstacles, 2);  // the obstacles shaped some of these plans
}

TEST(GreedyPlanner, InvariantWhenWorldAndActorMoveTogether) {
  expect_invariant_under_a_quarter_turn(true);
  expect_invariant_under_a_quarter_turn(false);
}

TEST(GreedyPlanner, AWorldAlignedLatticeIgnoresTheActorsHeading) {
  Scenario s = transformed_world(false);
  s.planner.lattice.follow_heading = false;
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  GreedyPlanner planner(s.planner, world);
  PlanningInput input = random_input(s, 3, 3);
  const Plan facing = planner.plan(input);
  for (ActorState& state : input.actor) state.heading += 2.0;
  EXPECT_EQ(paths_of(planner.plan(input)), paths_of(facing));
  s.planner.lattice.follow_heading = true;
  GreedyPlanner turning(s.planner, world);
  EXPECT_NE(paths_of(turning.plan(input)), paths_of(facing));
}

TEST(GreedyPlanner, SuburbanDronesStayOffTheTreeLine) {
  const Scenario s = load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/suburban.yaml");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  GreedyPlanner planner(s.planner, world);
  const ActorScript script(s.actor, s.duration);
  for (double t = 5.0; t <= 25.0; t += 5.0) {
    PlanningInput input;
    input.actor = actor_forecast(script, t, s.planner.lattice.steps, s.planner.lattice.step_dt);
    for (int i = 0; i < 3; ++i) {
      input.drones.emplace_back(input.actor[0].position + Vec3(-3.0 + i, -3.0 - i, 2.0));
    }
    const Plan plan = planner.plan(input);
    EXPECT_EQ(plan.costs.no_fly, 0.0) << "t = " << t;
    for (const DronePlan& d : plan.drones) {
      for (std::size_t step = 1; step < d.positions.size(); ++step) {
        const Vec3& p = d.positions[step];
        // Trunks at y = 2.5, crowns 1 m wide from 2 to 4 m up: keep out of the band.
        const bool in_crowns = std::abs(p.y() - 2.5) < 1.0 && p.z() > 2.0 && p.z() < 4.0;
        EXPECT_FALSE(in_crowns) << "t = " << t << " drone " << d.id << " at " << p.transpose();
      }
    }
  }
}

TEST(PlanningWorld, AMoveCrossesAWallOnlyWhenItEntersIt) {
  const Scenario s = load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/narrow-gap.yaml");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  // The wall stands at x = 5 (0.4 m thick, 5 m high), its gap at |y| < 1.
  EXPECT_TRUE(world.crosses_no_fly(Vec3(4.0, 3.0, 3.0), Vec3(6.0, 3.0, 3.0))) << "through it";
  EXPECT_FALSE(world.crosses_no_fly(Vec3(4.0, 0.0, 3.0), Vec3(6.0, 0.0, 3.0))) << "through the gap";
  EXPECT_FALSE(world.crosses_no_fly(Vec3(4.0, 3.0, 6.0), Vec3(6.0, 3.0, 6.0))) << "over it";
  EXPECT_FALSE(world.crosses_no_fly(Vec3(4.0, 3.0, 3.0), Vec3(4.0, 8.0, 3.0))) << "along it";
  EXPECT_FALSE(world.crosses_no_fly(Vec3(5.0, 3.0, 3.0), Vec3(3.0, 3.0, 3.0))) << "out of it";
}

TEST(GreedyPlanner, NoPlanFliesADroneThroughTheWallBesideTheGap) {
  // She walks up to the 2 m gap and through it, drones beside her. Each of their cells
  // is outside the wall, but the paper's DP (cells only) moves some of them straight
  // through it (21 moves in these 11 plans); with the moves checked, none.
  Scenario s = load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/narrow-gap.yaml");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  const ActorScript script(s.actor, s.duration);
  const auto crossings = [&](bool check_moves) {
    PlannerConfig config = s.planner;
    config.check_moves = check_moves;
    GreedyPlanner planner(config, world);
    int crossed = 0;
    for (double t = 4.0; t <= 9.0; t += 0.5) {  // she nears the gap (x = -7.4 to -1.4 m): plans of 10 s
      PlanningInput input;
      input.actor = actor_forecast(script, t, config.lattice.steps, config.lattice.step_dt);
      const Vec3 her = input.actor.front().position;
      input.drones = {her + Vec3(0.5, 2.5, 2.0), her + Vec3(0.5, -2.5, 2.0), her + Vec3(-2.0, 0.0, 3.0)};
      for (const DronePlan& d : planner.plan(input).drones) {
        for (std::size_t step = 1; step < d.positions.size(); ++step) {
          if (world.crosses_no_fly(d.positions[step - 1], d.positions[step])) ++crossed;
        }
      }
    }
    return crossed;
  };
  EXPECT_GT(crossings(false), 0) << "the case the check is for";
  EXPECT_EQ(crossings(true), 0);
}

TEST(GreedyPlanner, TheDollyTermSweepsEachDronesDistance) {
  Scenario s = small_world("{n_theta: 8, n_phi: 3, n_rho: 5, steps: 5}");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  const SphericalLattice lattice(s.planner.lattice);
  PlannerConfig dolly = s.planner;
  dolly.dolly_weight = 5.0;
  dolly.dolly_period = 40.0;
  GreedyPlanner planner(dolly, world);
  GreedyPlanner paper(s.planner, world);
  // One drone: its sweep's phase is 0. Planned from t = 0 its last step (t = 10 s) is
  // wanted at rho_max; planned from t = 20 (its last step at 30 s), at rho_min.
  double far_end = 0.0, near_end = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    PlanningInput input = random_input(s, seed, 1);
    EXPECT_EQ(paper.plan(input).costs.dolly, 0.0) << "weight 0: the paper's cost";
    input.t = 0.0;
    far_end += lattice.rho(lattice.cell(planner.plan(input).drones[0].cells.back()).rho);
    input.t = 20.0;
    const Plan near = planner.plan(input);
    EXPECT_GE(near.costs.dolly, 0.0);
    near_end += lattice.rho(lattice.cell(near.drones[0].cells.back()).rho);
  }
  EXPECT_GT(far_end / 10.0, near_end / 10.0 + 1.5) << "the last steps' mean distance [m]";
  // The cost: 0 on the sweep, 1 a whole range off it; the drones' sweeps spread by phase.
  EXPECT_NEAR(dolly_cost(lattice, 0, 30.0, 40.0, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(dolly_cost(lattice, lattice.n_rho() - 1, 30.0, 40.0, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(dolly_cost(lattice, lattice.n_rho() - 1, 30.0, 40.0, 0.5), 0.0, 1e-12) << "half a turn on: at rho_max";
}

TEST(CellShotTypes, TypeEveryCellAsTheDronesNameTheirFrames) {
  const Scenario s = small_world("{n_theta: 16, n_phi: 6, n_rho: 6, steps: 5}");
  const SphericalLattice lattice(s.planner.lattice);
  CellShotTypes cells(lattice, s.planner.fov_vertical, s.planner.actor_height);
  std::vector<int> codes(static_cast<std::size_t>(lattice.size()));
  std::set<int> seen;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 20; ++trial) {
    const double lattice_heading = trial % 2 == 0 ? 0.0 : angle(random), her_heading = angle(random);
    cells.fill(lattice_heading, her_heading, codes.data());
    const ActorState in_lattice{Vec3(3, -2, 0.9), Vec3::Zero(), lattice_heading};
    for (int c = 0; c < lattice.size(); ++c) {
      const ShotType named = shot_type_of(s.planner.fov_vertical, lattice.world_position(c, in_lattice), in_lattice.position,
                                          s.planner.actor_height, her_heading);
      ASSERT_EQ(codes[static_cast<std::size_t>(c)], named.code()) << "cell " << c << ", trial " << trial;
      seen.insert(named.code());
    }
  }
  EXPECT_GE(seen.size(), 8U) << "two distances or more, each from her front, side, back and above";
}

TEST(GreedyPlanner, TheShotChangeTermMovesADroneOnFromAShotHeldLong) {
  const Scenario s = small_world("{n_theta: 16, n_phi: 4, n_rho: 4, steps: 5}");
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  PlannerConfig paper_config = s.planner;
  paper_config.shot_change_weight = 0.0;
  PlannerConfig changing = s.planner;
  changing.shot_change_weight = 5.0;
  changing.shot_change_time = 4.0;
  changing.shot_change_min_drones = 1;
  PlannerConfig too_few = changing;
  too_few.shot_change_min_drones = 2;
  int moved_on = 0, paper_moved_on = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    GreedyPlanner paper(paper_config, world);
    GreedyPlanner planner(changing, world);
    GreedyPlanner alone(too_few, world);
    PlanningInput input = random_input(s, seed, 1);
    const auto type_at = [&](const Vec3& camera, const ActorState& her) {
      return shot_type_of(s.planner.fov_vertical, camera, her.position, s.planner.actor_height, her.heading);
    };
    const ShotType held = type_at(input.drones[0], input.actor.front());
    EXPECT_EQ(planner.plan(input).costs.shot_change, 0.0) << "nothing shown yet";
    // The drone holds its shot for 12 s of plans, 5 a second (the master's rate).
    Plan last;
    for (int k = 1; k <= 60; ++k) {
      input.t = 0.2 * k;
      last = planner.plan(input);
      EXPECT_EQ(paper.plan(input).costs.shot_change, 0.0) << "weight 0: the paper's cost";
      EXPECT_EQ(alone.plan(input).costs.shot_change, 0.0) << "a team smaller than shot_change_min_drones";
    }
    const Plan paper_last = paper.plan(input);
    moved_on += type_at(last.drones[0].positions.back(), input.actor.back()) == held ? 0 : 1;
    paper_moved_on += type_at(paper_last.drones[0].positions.back(), input.actor.back()) == held ? 0 : 1;
  }
  EXPECT_EQ(moved_on, 10) << "every drone planned into another shot type";
  EXPECT_LT(paper_moved_on, 10) << "the case the term is for: the paper's plan keeps some in theirs";
}

TEST(GreedyPlanner, TheOrbitTermCirclesEveryDroneRoundHerTheSameWay) {
  const Scenario s = small_world();
  const PlanningWorld world = PlanningWorld::from_scenario(s);
  const SphericalLattice lattice(s.planner.lattice);
  GreedyPlanner paper(s.planner, world);
  PlannerConfig orbiting = s.planner;
  orbiting.orbit_weight = 5.0;
  // One yaw index (of 8) a step: a circle that a drone holding its yaw falls off at once.
  orbiting.orbit_rate = deg_to_rad(22.5);
  GreedyPlanner counter_clockwise(orbiting, world);
  orbiting.orbit_rate = -orbiting.orbit_rate;
  GreedyPlanner clockwise(orbiting, world);
  PlannerConfig still = s.planner;
  still.orbit_weight = 5.0;
  still.orbit_rate = 0.0;
  GreedyPlanner held(still, world);
  // The yaw a drone's plan turns round her from its first cell to its last, in (-pi, pi].
  const auto turned = [&](const DronePlan& d) {
    const double yaw = lattice.theta(lattice.cell(d.cells.back()).theta) - lattice.theta(lattice.cell(d.cells.front()).theta);
    return std::remainder(yaw, 2.0 * std::numbers::pi);
  };
  int ahead = 0, behind = 0, drones = 0;
  double held_turn = 0.0, orbit_turn = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const PlanningInput input = random_input(s, seed, 3);
    const Plan orbit_zero = GreedyPlanner(s.planner, world).plan(input);
    EXPECT_EQ(paths_of(paper.plan(input)), paths_of(orbit_zero));
    const Plan ccw = counter_clockwise.plan(input), cw = clockwise.plan(input), hold = held.plan(input);
    EXPECT_GE(ccw.costs.orbit, 0.0);
    EXPECT_EQ(paper.plan(input).costs.orbit, 0.0) << "weight 0: the paper's cost";
    for (std::size_t i = 0; i < input.drones.size(); ++i) {
      ++drones;
      if (turned(ccw.drones[i]) > 1e-9) ++ahead;
      if (turned(cw.drones[i]) < -1e-9) ++behind;
      held_turn += std::abs(turned(hold.drones[i]));
      orbit_turn += std::abs(turned(ccw.drones[i]));
    }
  }
  EXPECT_GE(ahead, drones * 3 / 4) << "most drones circle her counter-clockwise, " << ahead << " of " << drones;
  EXPECT_GE(behind, drones * 3 / 4) << "and clockwise with a negative rate, " << behind << " of " << drones;
  EXPECT_LT(held_turn, 0.5 * orbit_turn) << "at rate 0 the term holds each drone's yaw";
  // The cost: 0 on the circle, 1 opposite it; the target turns rate x step x step_dt.
  EXPECT_NEAR(orbit_cost(lattice, 3, 3, 1, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(orbit_cost(lattice, 0, lattice.n_theta() / 2, 2, 0.0), 1.0, 1e-12);
  const double one_yaw_in_two_steps = 2.0 * std::numbers::pi / lattice.n_theta() / (2.0 * s.planner.lattice.step_dt);
  EXPECT_NEAR(orbit_cost(lattice, 0, 1, 2, one_yaw_in_two_steps), 0.0, 1e-12);
  EXPECT_GT(orbit_cost(lattice, 0, 0, 2, one_yaw_in_two_steps), 0.0) << "left behind by the circle";
}

}  // namespace
}  // namespace cinemesh
