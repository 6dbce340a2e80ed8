#pragma once
/// @file
/// What a camera tells of the actor, as the onboard detector sends it and the master's
/// fusion takes it: a ray from the camera through her middle, and how tall she looks.

#include "cinemesh/common/geometry.hpp"

namespace cinemesh {

/// One camera's sighting of the actor's middle: a ray from the camera.
struct ActorRay {
  Vec3 origin = Vec3::Zero();     ///< The camera's position [m].
  Vec3 direction = Vec3::UnitX(); ///< Towards the actor's middle (need not be unit length).
  double angular_height = 0.0;    ///< The actor's apparent height seen from the camera [rad].
};

}  // namespace cinemesh
