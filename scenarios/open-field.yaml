# Open field: no obstacles. The actor walks a rectangle; only the
# inter-drone terms and the priors shape the shots.
name: open-field
description: Empty field, the actor walks a 20 m x 10 m rectangle.
world:
  bounds: {min: [-25, -25, 0], max: [25, 25, 12]}
  resolution: 0.25
actor:
  start: [-10, -5]
  path:
    - {to: [10, -5], speed: 1.4}
    - {to: [10, 5], speed: 1.4, pause: 2}
    - {to: [-10, 5], speed: 1.4}
    - {to: [-10, -5], speed: 1.4}
drones:
  count: 3
  start: [[-14, -8, 3], [-14, -2, 3], [-7, -9, 3]]
planner:
  # Beyond the paper: the drones move on to shot types the team has not shown lately
  # (docs/performance.md, "The shot-change term").
  shot_change_weight: 0.2
  shot_change_time_s: 20
  priors:
    - {type: no_overhead, max_phi_deg: 30}

director:
  new_type: 1   # a cut prefers a camera bringing a shot type the film has not shown lately
