# The browser selection test's field (tests/ground/selection.test.mjs): the actor and a
# bystander walk side by side 3 m apart, slowly, so that a camera sees both and the
# operator can click either.
name: two-walkers
description: Open field; the actor and a bystander walk east side by side, 3 m apart.
world:
  bounds: {min: [-25, -25, 0], max: [25, 25, 12]}
  resolution: 0.25
actor:
  start: [-10, -1.5]
  path:
    - {to: [14, -1.5], speed: 0.8}
bystanders:
  - start: [-10, 1.5]
    path:
      - {to: [14, 1.5], speed: 0.8}
drones:
  count: 3
  start: [[-14, -5, 3], [-14, 1, 3], [-7, -6, 3]]
planner:
  priors:
    - {type: no_overhead, max_phi_deg: 30}
