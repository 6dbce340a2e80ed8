#pragma once
/// @file
/// What a camera tells of the actor, as the onboard detector sends it and the master's
/// fusion takes it: a ray from the camera through her middle, how tall she looks, and
/// how sure the detection is.

#include "cinemesh/common/geometry.hpp"

namespace cinemesh {

/// One camera's sighting of the actor's middle: a ray from the camera.
struct ActorRay {
  Vec3 origin = Vec3::Zero();     ///< The camera's position [m].
  Vec3 direction = Vec3::UnitX(); ///< Towards the actor's middle (need not be unit length).
  double angular_height = 0.0;    ///< The actor's apparent height seen from the camera [rad].
  double confidence = 1.0;        ///< The detection's, 0..1: a partly hidden or distant actor's is lower.
  int camera = -1;                ///< The drone whose camera saw her; -1: not said.
};

}  // namespace cinemesh
