# Suburban street (paper, Fig. 2b): a line of trees 1 m apart along the actor's
# left forces the drones to its right; houses and posts along the street.
name: suburban
description: The actor walks 40 m down a street beside a line of trees 1 m apart, past houses and posts.
world:
  bounds: {min: [-10, -20, 0], max: [50, 20, 12]}
  resolution: 0.25
obstacles:
  # the line of trees, 2.5 m left of the actor's path
  - {type: tree, base: [0, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [1, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [2, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [3, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [4, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [5, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [6, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [7, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [8, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [9, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [10, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [11, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [12, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [13, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [14, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [15, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [16, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [17, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [18, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [19, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [20, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [21, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [22, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [23, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [24, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [25, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [26, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [27, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [28, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [29, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [30, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [31, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [32, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [33, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [34, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [35, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [36, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [37, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [38, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [39, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  - {type: tree, base: [40, 2.5], trunk_radius: 0.15, trunk_height: 3, crown_radius: 1.0, occupancy: 0.8}
  # houses beyond the trees and across the street
  - {type: box, center: [6, 11, 3], size: [9, 7, 6]}
  - {type: box, center: [20, 12, 3.5], size: [10, 8, 7]}
  - {type: box, center: [34, 11, 3], size: [9, 7, 6]}
  - {type: box, center: [12, -14, 3], size: [10, 6, 6]}
  - {type: box, center: [30, -15, 4], size: [12, 6, 8]}
  # street posts on the right side
  - {type: cylinder, base: [5, -4], radius: 0.12, height: 4}
  - {type: cylinder, base: [15, -4], radius: 0.12, height: 4}
  - {type: cylinder, base: [25, -4], radius: 0.12, height: 4}
  - {type: cylinder, base: [35, -4], radius: 0.12, height: 4}
actor:
  start: [0, 0]
  path:
    - {to: [40, 0], speed: 1.3, pause: 3}
drones:
  count: 3
  start: [[-5, -3, 3], [-6, 0, 4], [-3, -6, 3], [-8, -4, 3.5], [-1, -9, 4]]
planner:
  # Beyond the paper: the drones move on to shot types the team has not shown lately
  # (docs/performance.md, "The shot-change term").
  shot_change_weight: 0.2
  shot_change_time_s: 20
  priors:
    - {type: no_overhead, max_phi_deg: 30}

director:
  new_type: 1   # a cut prefers a camera bringing a shot type the film has not shown lately
