# Forest (paper, Fig. 2c): dense trees on both sides of a trail; their crowns
# meet over it, so the drones fly a foliage tunnel or above the canopy.
name: forest
description: The actor walks a 40 m trail through dense forest whose crowns close over it.
world:
  bounds: {min: [-10, -16, 0], max: [50, 16, 14]}
  resolution: 0.25
obstacles:
  - {type: tree, base: [-6, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [-3, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [0, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [3, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [6, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [9, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [12, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [15, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [18, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [21, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [24, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [27, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [30, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [33, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [36, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [39, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [42, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [45, 3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [-4.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-1.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [1.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [4.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [7.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [10.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [13.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [16.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [19.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [22.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [25.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [28.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [31.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [34.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [37.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [40.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [43.5, 6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-6, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-3, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [0, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [3, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [6, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [9, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [12, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [15, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [18, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [21, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [24, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [27, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [30, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [33, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [36, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [39, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [42, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [45, 9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-4.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-1.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [1.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [4.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [7.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [10.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [13.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [16.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [19.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [22.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [25.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [28.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [31.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [34.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [37.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [40.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [43.5, 12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-6, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [-3, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [0, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [3, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [6, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [9, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [12, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [15, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [18, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [21, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [24, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [27, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [30, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [33, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [36, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [39, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [42, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [45, -3.6], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2.4, occupancy: 0.6}
  - {type: tree, base: [-4.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-1.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [1.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [4.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [7.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [10.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [13.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [16.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [19.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [22.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [25.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [28.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [31.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [34.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [37.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [40.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [43.5, -6.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-6, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-3, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [0, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [3, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [6, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [9, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [12, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [15, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [18, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [21, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [24, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [27, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [30, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [33, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [36, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [39, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [42, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [45, -9.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-4.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [-1.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [1.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [4.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [7.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [10.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [13.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [16.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [19.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [22.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [25.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [28.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [31.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [34.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [37.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [40.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
  - {type: tree, base: [43.5, -12.5], trunk_radius: 0.25, trunk_height: 5, crown_radius: 2, occupancy: 0.6}
actor:
  start: [-2, 0]
  path:
    - {to: [18, 0], speed: 1.2}
    - {to: [24, 0.8], speed: 1.0, pause: 2}
    - {to: [42, 0], speed: 1.2}
drones:
  count: 3
  # Take-off spots on the trail, 2 m and more apart, where the sky above is open:
  # behind the actor and ahead of it (the tunnel leaves no room to overtake her; the
  # one ahead high enough to stay out of the first shot behind her),
  # the fourth and fifth high over the trail, out of the others' first shots.
  start: [[-7, -1.2, 2.5], [3, 0, 5.5], [-9, 0, 3.5], [-5, 0, 5], [1, 0, 6.5]]
planner:
  # Beyond the paper: the drones move on to shot types the team has not shown lately
  # (docs/performance.md, "The shot-change term").
  shot_change_weight: 0.2
  shot_change_time_s: 20
  priors:
    - {type: no_overhead, max_phi_deg: 35}

director:
  new_type: 1   # a cut prefers a camera bringing a shot type the film has not shown lately
