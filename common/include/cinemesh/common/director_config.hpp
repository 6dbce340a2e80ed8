#pragma once
/// @file
/// The director's rules, as a scenario sets them (`director:`) and the director
/// (master/director.hpp) follows them: how long a shot lasts and how fast the live
/// camera's score decays and an idle one's recovers.

namespace cinemesh {

struct DirectorConfig {
  double min_shot_s = 3.0;  ///< A shot lasts at least this, unless the camera loses the actor [s].
  double max_shot_s = 8.0;  ///< ... and at most this [s].
  double decay_s = 4.0;     ///< Time constant of the live camera's decay [s].
  double recovery_s = 2.0;  ///< Time constant of an idle camera's recovery to its full score [s].
};

}  // namespace cinemesh
