#include "cinemesh/onboard/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cinemesh {
namespace {

// A Bebop-like point mass: tilt gives horizontal acceleration (with drag), gaz a
// vertical speed reached with a short lag, yaw a rotation rate.
struct PointMass {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw = 0.0;

  void apply(const TrackerCommand& c, const TrackerConfig& config, double dt) {
    const double g = 9.81;
    const double forward = g * std::tan(c.pitch / 100.0 * config.max_tilt);
    const double right = g * std::tan(c.roll / 100.0 * config.max_tilt);
    Vec3 a(forward * std::cos(yaw) + right * std::sin(yaw), forward * std::sin(yaw) - right * std::cos(yaw), 0.0);
    a.x() -= 0.3 * velocity.x();
    a.y() -= 0.3 * velocity.y();
    a.z() = (c.gaz / 100.0 * config.max_vertical_speed - velocity.z()) / 0.2;
    velocity += a * dt;
    position += velocity * dt;
    yaw = wrap_angle(yaw - c.yaw / 100.0 * config.max_rotation_speed * dt);
  }
};

TEST(Trajectory, SamplesPositionsAndVelocitiesLinearly) {
  const Trajectory t(10.0, 0.5, {Vec3(0, 0, 2), Vec3(1, 0, 2), Vec3(1, 2, 2)});
  EXPECT_DOUBLE_EQ(t.end_time(), 11.0);
  EXPECT_LT((t.position(10.25) - Vec3(0.5, 0, 2)).norm(), 1e-12);
  EXPECT_LT((t.velocity(10.25) - Vec3(2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((t.velocity(10.75) - Vec3(0, 4, 0)).norm(), 1e-12);
  EXPECT_LT((t.position(20.0) - Vec3(1, 2, 2)).norm(), 1e-12);  // holds the last waypoint
  EXPECT_EQ(t.velocity(20.0), Vec3::Zero());
  EXPECT_LT((t.position(0.0) - Vec3(0, 0, 2)).norm(), 1e-12);
  EXPECT_THROW(Trajectory(0.0, 0.0, {Vec3::Zero()}), std::invalid_argument);
}

TEST(Tracker, StepResponseSettlesWithoutMuchOvershoot) {
  const TrackerConfig config;
  Tracker tracker(config);
  PointMass drone;
  drone.position = Vec3(0, 0, 2);
  const Vec3 target(3, 0, 3);
  double overshoot = 0.0;
  const double dt = 0.02;
  for (int tick = 0; tick < 500; ++tick) {
    TrackerInput in;
    in.position = drone.position;
    in.velocity = drone.velocity;
    in.yaw = drone.yaw;
    in.target_position = target;
    in.actor = Vec3(10, 0, 1);
    drone.apply(tracker.step(in, dt), config, dt);
    overshoot = std::max(overshoot, drone.position.x() - target.x());
  }
  EXPECT_LT((drone.position - target).norm(), 0.05);
  EXPECT_LT(overshoot, 0.3);  // 10 % of the 3 m step
  EXPECT_LT(drone.velocity.norm(), 0.05);
}

TEST(Tracker, CommandsSaturateAtTheLimitsAndTheIntegralDoesNotWindUp) {
  const TrackerConfig config;
  Tracker tracker(config);
  TrackerInput in;
  in.target_position = Vec3(100, 0, 50);
  in.actor = Vec3(200, 0, 0);
  TrackerCommand c;
  for (int tick = 0; tick < 5000; ++tick) c = tracker.step(in, 0.02);
  EXPECT_EQ(c.pitch, 100);
  EXPECT_EQ(c.roll, 0);
  EXPECT_EQ(c.gaz, 100);
  EXPECT_NEAR(c.velocity_command.head<2>().norm(), config.max_speed, 1e-9);
  EXPECT_EQ(tracker.integral(), Vec3::Zero());  // saturated all along: nothing integrated
  in.target_position = Vec3(-100, 0, -50);
  c = tracker.step(in, 0.02);
  EXPECT_EQ(c.pitch, -100);
  EXPECT_EQ(c.gaz, -100);
  in.yaw = std::numbers::pi / 2;  // facing north, target west: to the drone's left
  c = tracker.step(in, 0.02);
  EXPECT_EQ(c.roll, -100);
}

TEST(Tracker, YawAndGimbalKeepTheActorCentred) {
  Tracker tracker;
  TrackerInput in;
  in.position = Vec3(0, 0, 5);
  in.target_position = in.position;
  in.actor = Vec3(0, 5, 0);  // north, 45 degrees below
  TrackerCommand c = tracker.step(in, 0.02);
  EXPECT_EQ(c.yaw, -100);  // turn left (counter-clockwise), as fast as allowed
  EXPECT_NEAR(c.gimbal_tilt_deg, -45.0, 1e-9);
  in.yaw = std::numbers::pi / 2;
  c = tracker.step(in, 0.02);
  EXPECT_EQ(c.yaw, 0);
  in.actor = Vec3(0.0, 0.5, 0.0);  // almost straight below: the gimbal stops at -83
  EXPECT_DOUBLE_EQ(tracker.step(in, 0.02).gimbal_tilt_deg, -83.0);
  in.actor = Vec3(0.0, 1.0, 10.0);  // far above: +17 at most
  EXPECT_DOUBLE_EQ(tracker.step(in, 0.02).gimbal_tilt_deg, 17.0);
}

TEST(Tracker, FollowsAMovingTarget) {
  const TrackerConfig config;
  Tracker tracker(config);
  PointMass drone;
  drone.position = Vec3(0, 0, 3);
  std::vector<Vec3> waypoints;
  for (int i = 0; i <= 40; ++i) waypoints.emplace_back(0.5 * i, 0.0, 3.0);  // 1 m/s east
  const Trajectory trajectory(0.0, 0.5, waypoints);
  double worst = 0.0;
  for (int tick = 0; tick < 1000; ++tick) {
    const double t = tick * 0.02;
    TrackerInput in;
    in.position = drone.position;
    in.velocity = drone.velocity;
    in.yaw = drone.yaw;
    in.target_position = trajectory.position(t);
    in.target_velocity = trajectory.velocity(t);
    in.actor = trajectory.position(t) + Vec3(5, 0, -2);
    drone.apply(tracker.step(in, 0.02), config, 0.02);
    if (t > 3.0 && t < 19.0) worst = std::max(worst, (drone.position - in.target_position).norm());
  }
  EXPECT_LT(worst, 0.15);
}

}  // namespace
}  // namespace cinemesh
