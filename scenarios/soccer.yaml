# Soccer (paper, E5): an erratic actor, running and turning abruptly like a
# player, on a pitch with goals and a dugout.
name: soccer
description: A player runs erratically over a 40 m x 25 m pitch with goals at both ends.
duration: 60
world:
  bounds: {min: [-30, -20, 0], max: [30, 20, 12]}
  resolution: 0.25
obstacles:
  - {type: cylinder, base: [-20, -3.66], radius: 0.06, height: 2.44}
  - {type: cylinder, base: [-20, 3.66], radius: 0.06, height: 2.44}
  - {type: box, center: [-20, 0, 2.44], size: [0.12, 7.44, 0.12]}
  - {type: cylinder, base: [20, -3.66], radius: 0.06, height: 2.44}
  - {type: cylinder, base: [20, 3.66], radius: 0.06, height: 2.44}
  - {type: box, center: [20, 0, 2.44], size: [0.12, 7.44, 0.12]}
  - {type: box, center: [0, -15, 1.25], size: [8, 2, 2.5]}
  - {type: cylinder, base: [-20, -12.5], radius: 0.05, height: 1.5}
  - {type: cylinder, base: [20, 12.5], radius: 0.05, height: 1.5}
actor:
  start: [0, 0]
  erratic:
    seed: 7
    speed: [1.0, 5.5]
    turn_interval: [0.8, 3.0]
    region: {min: [-17, -11], max: [17, 11]}
drones:
  count: 3
  start: [[-6, -4, 3], [-6, 4, 3], [0, -7, 4]]
planner:
  # Her dashes cannot be foreseen: each step's visibility image is widened by the angle
  # her forecast's spread makes, up to 4 degrees (docs/performance.md, "Her forecast's
  # spread in the visibility term"). On her script the spread is 0 and this changes nothing.
  spread_margin_max_deg: 4
  priors:
    - {type: no_overhead, max_phi_deg: 30}
