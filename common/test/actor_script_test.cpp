#include "cinemesh/common/actor_script.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace cinemesh {
namespace {

ActorSpec walk_square() {
  ActorSpec spec;
  spec.height = 1.8;
  spec.start = {0.0, 0.0};
  spec.path = {{{10.0, 0.0}, 2.0, 1.0}, {{10.0, 5.0}, 1.0, 0.0}};
  return spec;
}

TEST(ActorScript, FollowsLegsAtTheirSpeedsAndPauses) {
  const ActorScript script(walk_square(), 0.0);
  EXPECT_DOUBLE_EQ(script.end_time(), 5.0 + 1.0 + 5.0);
  const ActorState mid = script.state_at(2.5);
  EXPECT_NEAR(mid.position.x(), 5.0, 1e-12);
  EXPECT_NEAR(mid.position.z(), 0.9, 1e-12);  // the body's centre
  EXPECT_NEAR(mid.velocity.x(), 2.0, 1e-12);
  EXPECT_NEAR(mid.heading, 0.0, 1e-12);
  const ActorState paused = script.state_at(5.5);
  EXPECT_NEAR(paused.position.x(), 10.0, 1e-12);
  EXPECT_NEAR(paused.velocity.norm(), 0.0, 1e-12);
  EXPECT_NEAR(paused.heading, 0.0, 1e-12);  // keeps its heading while standing
  const ActorState turned = script.state_at(8.5);
  EXPECT_NEAR(turned.position.y(), 2.5, 1e-12);
  EXPECT_NEAR(turned.heading, std::numbers::pi / 2.0, 1e-12);
  EXPECT_NEAR(script.state_at(100.0).position.y(), 5.0, 1e-12);
  EXPECT_NEAR(script.state_at(-1.0).position.x(), 0.0, 1e-12);
}

TEST(ActorScript, ErraticIsSeededAndStaysInItsRegion) {
  ActorSpec spec;
  spec.mode = ActorSpec::Mode::Erratic;
  spec.erratic.seed = 42;
  spec.erratic.region_min = {-5.0, -3.0};
  spec.erratic.region_max = {5.0, 3.0};
  const ActorScript a(spec, 120.0);
  const ActorScript b(spec, 120.0);
  spec.erratic.seed = 43;
  const ActorScript c(spec, 120.0);
  int abrupt_turns = 0;
  double previous_heading = a.state_at(0.0).heading;
  bool differs = false;
  for (double t = 0.0; t <= 120.0; t += 0.1) {
    const ActorState sa = a.state_at(t);
    EXPECT_EQ(sa.position, b.state_at(t).position);
    differs = differs || (sa.position - c.state_at(t).position).norm() > 1e-6;
    EXPECT_GE(sa.position.x(), -5.0 - 1e-9);
    EXPECT_LE(sa.position.x(), 5.0 + 1e-9);
    EXPECT_GE(sa.position.y(), -3.0 - 1e-9);
    EXPECT_LE(sa.position.y(), 3.0 + 1e-9);
    EXPECT_LE(sa.velocity.norm(), spec.erratic.max_speed + 1e-9);
    if (std::abs(wrap_angle(sa.heading - previous_heading)) > std::numbers::pi / 4.0 - 1e-9) ++abrupt_turns;
    previous_heading = sa.heading;
  }
  EXPECT_TRUE(differs);
  EXPECT_GE(a.end_time(), 120.0);
  EXPECT_GT(abrupt_turns, 20);  // turns every 0.8 to 3 s
}

}  // namespace
}  // namespace cinemesh
