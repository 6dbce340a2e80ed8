#pragma once
/// @file
/// The actor's motion over time, from its scenario script.

#include "cinemesh/common/scenario.hpp"

#include <vector>

namespace cinemesh {

/// Where the actor is at one instant.
struct ActorState {
  Vec3 position = Vec3::Zero();  ///< Centre of the body (half its height above the ground) [m].
  Vec3 velocity = Vec3::Zero();  ///< [m/s]
  double heading = 0.0;          ///< ENU yaw [rad]; follows the motion, kept while standing.
  /// How far she may be from position: its standard deviation on the ground [m]; 0 where
  /// she is known (her script), a forecast's spread from the cameras.
  double position_sigma = 0.0;
};

/// Piecewise-linear motion of the actor: scripted legs or seeded erratic running.
class ActorScript {
 public:
  /// Builds the motion; erratic mode is generated up to @p duration seconds.
  ActorScript(const ActorSpec& spec, double duration);

  /// State at time @p t [s]; before 0 the start, after the end the last position.
  ActorState state_at(double t) const;

  /// Time at which the script's last leg ends [s].
  double end_time() const;

 private:
  struct Segment {
    double t0;
    double t1;
    Vec2 from;
    Vec2 to;
    double heading;
  };
  std::vector<Segment> segments_;
  double center_height_;
  Vec2 start_;
  double start_heading_;
};

}  // namespace cinemesh
