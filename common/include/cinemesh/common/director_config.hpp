#pragma once
/// @file
/// The director's rules, as a scenario sets them (`director:`) and the director
/// (master/director.hpp) follows them: how long a shot lasts, how fast the live
/// camera's score decays and an idle one's recovers, and what makes a cut worth it,
/// a shot of a type not seen for a while too.

namespace cinemesh {

struct DirectorConfig {
  double min_shot_s = 3.0;  ///< A shot lasts at least this, unless the camera loses the actor [s].
  double max_shot_s = 8.0;  ///< ... and at most this [s].
  double decay_s = 15.0;    ///< Time constant of the live camera's decay [s].
  double recovery_s = 2.0;  ///< Time constant of an idle camera's recovery to its full score [s].
  /// Another camera is clearly better when it weighs this much more than the live one
  /// (0.5: half as much again); only then does it end a shot that is still good.
  double clearly_better = 0.5;
  /// The live shot has degraded once its quality falls below this fraction of its best
  /// in the shot: then any camera that weighs more takes over, once the shot had its least length.
  double degraded = 0.5;
  /// Beyond the paper: when a cut comes, a camera showing a shot type (close-front,
  /// wide-high, ...) that the cut has not shown for new_type_window_s is preferred as if it
  /// weighed this much more (1: twice as much), so that the film changes its shots as a
  /// viewer expects; it brings no cut sooner. 0 (the default): the type is not weighed;
  /// at 0.5 and 1 it made narrow-gap's shot lengths too even (docs/performance.md).
  double new_type = 0.0;
  double new_type_window_s = 60.0;  ///< [s]
};

}  // namespace cinemesh
