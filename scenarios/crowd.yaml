# Crowd: she walks through a small group of people standing and milling about on an
# open field. The cameras must keep her among them.
name: crowd
description: Open field; the actor walks through a group of five bystanders.
world:
  bounds: {min: [-25, -25, 0], max: [25, 25, 12]}
  resolution: 0.25
actor:
  start: [-12, -2]
  path:
    - {to: [12, -2], speed: 1.3}
    - {to: [12, 4], speed: 1.3}
bystanders:
  # The group around (0, -2): two talking on her left, two on her right, one strolling.
  - {start: [-0.5, -0.8], start_heading_deg: -90, path: [{to: [-0.3, -0.9], speed: 0.2}]}
  - {start: [0.6, -0.9], start_heading_deg: -100, path: [{to: [0.8, -0.8], speed: 0.2}]}
  - {start: [-0.8, -3.4], start_heading_deg: 80, path: [{to: [-0.6, -3.3], speed: 0.2}]}
  - {start: [0.5, -3.3], start_heading_deg: 100, path: [{to: [0.3, -3.2], speed: 0.2}]}
  - {start: [3, -4], start_heading_deg: 150, path: [{to: [-4, -1], speed: 0.7}]}
drones:
  count: 3
  start: [[-16, -5, 3], [-16, 1, 3], [-9, -8, 3]]
planner:
  # Beyond the paper: the drones move on to shot types the team has not shown lately
  # (docs/performance.md, "The shot-change term").
  shot_change_weight: 0.2
  shot_change_time_s: 20
  priors:
    - {type: no_overhead, max_phi_deg: 30}

director:
  new_type: 1   # a cut prefers a camera bringing a shot type the film has not shown lately
