# Narrow gap (paper, Fig. 2a): a 5 m high wall with a 2 m gap that the actor
# walks through; the drones must go over or around, never through it.
name: narrow-gap
description: The actor walks through a 2 m gap in a long 5 m high wall.
world:
  bounds: {min: [-20, -18, 0], max: [30, 18, 12]}
  resolution: 0.25
obstacles:
  - {type: wall, from: [5, -18], to: [5, -1], thickness: 0.4, height: 5}
  - {type: wall, from: [5, 1], to: [5, 18], thickness: 0.4, height: 5}
actor:
  start: [-10, 0]
  path:
    - {to: [20, 0], speed: 1.2}
drones:
  count: 3
  start: [[-15, -3, 3], [-15, 3, 3], [-13, 0, 5]]
planner:
  # Beyond the paper: the drones move on to shot types the team has not shown lately
  # (docs/performance.md, "The shot-change term").
  shot_change_weight: 0.2
  shot_change_time_s: 20
  priors:
    - {type: no_overhead, max_phi_deg: 30}

director:
  new_type: 1   # a cut prefers a camera bringing a shot type the film has not shown lately
