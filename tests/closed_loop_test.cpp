// The onboard FlightController flying the HIL's Bebop flight model in-process on a
// simulated clock, with telemetry at the Bebop's rates (GPS 1 Hz, the rest 5 Hz).

#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/onboard/failsafe.hpp"
#include "cinemesh/onboard/flight_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cinemesh {
namespace {

constexpr double kPhysicsDt = 0.005;
constexpr double kControlDt = 0.02;

struct Flight {
  double rms_error = 0.0;   ///< Drone vs the master's shot waypoints, after the first 3 s.
  double min_clearance = 1e9;  ///< Smallest signed distance to an obstacle.
  double yaw_error_rms = 0.0;  ///< Heading vs the bearing to the actor.
  std::uint64_t replans = 0;
  double seconds = 0.0;
  Vec3 highest_corner = Vec3::Constant(-1e9);  ///< The largest x, y and z the drone reached.
};

// Flies a hovering drone at `start` along `shot` (a function of time) filming `actor` for
// `seconds`; with `limits`, as cinemesh-onboard does: shots in its flight box, commands guarded.
template <typename Shot, typename Actor>
Flight fly(const SignedDistanceField& field, const Vec3& start, Shot shot, Actor actor, double seconds,
           const std::optional<CommandLimits>& limits = std::nullopt) {
  hil::BebopFlightModel drone({}, start, 0.0);
  drone.take_off();
  for (int i = 0; i < 800; ++i) drone.step(kPhysicsDt);  // 4 s: it hovers at 1 m
  EXPECT_EQ(drone.state().flying_state, arsdk::FlyingState::Hovering);

  FlightControllerConfig config;
  if (limits) config.geofence = flight_box(*limits);
  FlightController controller(config, field);
  GuardCounts guarded;
  StateEstimator estimator;
  Telemetry telemetry;
  Flight flight;
  double squared = 0.0;
  double yaw_squared = 0.0;
  int samples = 0;
  for (double t = 0.0; t < seconds; t += kControlDt) {
    // The master replans at 5 Hz: waypoints every 2 s; the forecast every 0.5 s.
    if (std::fmod(t + 1e-9, 0.2) < kControlDt) {
      std::vector<Vec3> waypoints;
      for (int k = 0; k <= 5; ++k) waypoints.push_back(shot(t + 2.0 * k));
      controller.set_shot(Trajectory(t, 2.0, waypoints));
      std::vector<Vec3> forecast;
      for (int k = 0; k <= 20; ++k) forecast.push_back(actor(t + 0.5 * k));
      controller.set_actor_forecast(Trajectory(t, 0.5, forecast));
    }
    // Telemetry as the Bebop sends it.
    const hil::BebopState& s = drone.state();
    const double phase = std::fmod(t + 1e-9, 1.0);
    if (std::fmod(t + 1e-9, 0.2) < kControlDt) {
      telemetry.velocity = s.velocity;
      telemetry.attitude = Vec3(-s.right_tilt, s.forward_tilt, s.yaw);
      telemetry.altitude = s.position.z();
      ++telemetry.altitude_updates;
    }
    if (phase < kControlDt) {
      telemetry.position = s.position;
      ++telemetry.position_fixes;
    }
    const std::optional<DroneEstimate> estimate = estimator.update(telemetry, t);
    EXPECT_TRUE(estimate.has_value());
    FlightCommand command = controller.tick(t, *estimate, kControlDt);
    if (limits) command.piloting = guard_command(command.piloting, *estimate, *limits, guarded);
    drone.set_pcmd(arsdk::Pcmd{1, command.piloting.roll, command.piloting.pitch, command.piloting.yaw,
                               command.piloting.gaz, 0});
    flight.highest_corner = flight.highest_corner.cwiseMax(drone.state().position);
    for (int i = 0; i < 4; ++i) drone.step(kPhysicsDt);
    if (std::getenv("CLOSED_LOOP_TRACE") != nullptr && std::fmod(t + 1e-9, 0.5) < kControlDt) {
      const Vec3 p = drone.state().position;
      const Vec3 r = controller.trajectory().position(t);
      std::printf("t %5.2f pos %6.2f %6.2f %5.2f ref %6.2f %6.2f %5.2f est %6.2f %6.2f %5.2f pcmd r%4d p%4d y%4d g%4d yaw %5.2f\n", t,
                  p.x(), p.y(), p.z(), r.x(), r.y(), r.z(), estimate->position.x(), estimate->position.y(),
                  estimate->position.z(), command.piloting.roll, command.piloting.pitch, command.piloting.yaw,
                  command.piloting.gaz, drone.state().yaw);
    }

    flight.min_clearance = std::min(flight.min_clearance, field.value(drone.state().position));
    if (t >= 3.0) {
      squared += (drone.state().position - shot(t)).squaredNorm();
      const Vec3 to_actor = actor(t) - drone.state().position;
      yaw_squared += std::pow(wrap_angle(std::atan2(to_actor.y(), to_actor.x()) - drone.state().yaw), 2);
      ++samples;
    }
  }
  flight.rms_error = std::sqrt(squared / samples);
  flight.yaw_error_rms = std::sqrt(yaw_squared / samples);
  flight.replans = controller.statistics().replans;
  flight.seconds = seconds;
  return flight;
}

SignedDistanceField open_field() { return SignedDistanceField(rasterize({}, {Vec3(-30, -30, 0), Vec3(30, 30, 10)}, 0.25)); }

TEST(ClosedLoop, FollowsAMovingShotAndFacesTheActor) {
  const SignedDistanceField field = open_field();
  // The actor walks east at 1.2 m/s; the shot keeps 6 m to its south, 3 m up.
  const auto actor = [](double t) -> Vec3 { return Vec3(-10.0 + 1.2 * t, 0.0, 1.0); };
  const auto shot = [&](double t) -> Vec3 { return actor(t) + Vec3(0.0, -6.0, 2.0); };
  const Flight flight = fly(field, shot(0.0) - Vec3(0, 0, 2.0), shot, actor, 15.0);
  EXPECT_LT(flight.rms_error, 0.6) << "tracking error RMS [m]";
  EXPECT_LT(flight.yaw_error_rms, 0.15) << "heading error RMS [rad]";
  EXPECT_NEAR(static_cast<double>(flight.replans), flight.seconds / 0.2, 2.0) << "replans at 5 Hz";
  std::cout << "closed loop: tracking RMS " << flight.rms_error << " m, heading RMS " << flight.yaw_error_rms
            << " rad, " << flight.replans << " replans in " << flight.seconds << " s\n";
}

TEST(ClosedLoop, AShotBeyondTheGeofenceAndCeilingHoldsTheDroneInside) {
  const SignedDistanceField field = open_field();
  WorldSpec world;
  world.bounds = {Vec3(-30, -30, 0), Vec3(30, 30, 10)};
  world.ceiling = 6.0;
  const CommandLimits limits = command_limits_for(world);
  // A plan gone wrong (or a failsafe's last shot): east at 3 m/s and up, 15 m past the fence, 4 m over the ceiling.
  const auto actor = [](double t) -> Vec3 { return Vec3(15.0 + 2.0 * t, 0.0, 1.0); };
  const auto shot = [](double t) -> Vec3 { return Vec3(std::min(20.0 + 3.0 * t, 45.0), -4.0, std::min(3.0 + 0.5 * t, 10.0)); };
  const Flight flight = fly(field, Vec3(20.0, -4.0, 0.0), shot, actor, 20.0, limits);
  EXPECT_LT(flight.highest_corner.x(), world.bounds.max.x()) << "it held inside the fence";
  EXPECT_LT(flight.highest_corner.z(), world.ceiling) << "and under the ceiling";
  EXPECT_GT(flight.highest_corner.x(), world.bounds.max.x() - 2.5) << "at its edge, not short of it";
  std::cout << "geofence: farthest east " << flight.highest_corner.x() << " m (fence at 30 m), highest "
            << flight.highest_corner.z() << " m (ceiling 6 m)\n";
}

TEST(ClosedLoop, APillarOnTheShotIsFlownAround) {
  // A 1 m wide pillar (a lamp post, a trunk) right on the shot's straight path.
  const Obstacle pillar{"pillar", {VerticalCylinder{Vec3(0.0, 0.0, 0.0), 0.5, 8.0}}, 1.0};
  const SignedDistanceField field(rasterize({pillar}, {Vec3(-20, -20, 0), Vec3(20, 20, 10)}, 0.2));
  const auto actor = [](double t) -> Vec3 { return Vec3(-8.0 + 1.0 * t, 6.0, 1.0); };
  const auto shot = [&](double t) -> Vec3 { return Vec3(-8.0 + 1.0 * t, 0.0, 3.0); };
  const Flight flight = fly(field, Vec3(-8.0, 0.0, 0.0), shot, actor, 16.0);
  EXPECT_GT(flight.min_clearance, 0.3) << "closest approach to the pillar [m]";
  EXPECT_LT(flight.rms_error, 1.0) << "and back on the shot after it";
  std::cout << "pillar: closest approach " << flight.min_clearance << " m, tracking RMS " << flight.rms_error << " m\n";
}

}  // namespace
}  // namespace cinemesh
