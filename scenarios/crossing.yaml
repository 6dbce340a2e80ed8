# Crossing: on an open field a bystander walks across her path and passes her close
# (half a metre apart as they cross). The cameras must keep her, not him: no planner
# knows of him, and the fused track must not follow him.
name: crossing
description: Open field; a bystander crosses the actor's path half a metre from her.
world:
  bounds: {min: [-25, -25, 0], max: [25, 25, 12]}
  resolution: 0.25
actor:
  start: [-12, 0]
  path:
    - {to: [12, 0], speed: 1.4}
    - {to: [12, 6], speed: 1.4}
bystanders:
  # At the crossing point (0, 0) 8.6 s into the shoot, as she is.
  - start: [0.5, -10.3]
    path:
      - {to: [0.5, 12], speed: 1.2}
  # And another coming her way along her line, passing her on her left.
  - start: [14, 1.2]
    start_heading_deg: 180
    path:
      - {to: [-14, 1.2], speed: 1.3}
drones:
  count: 3
  start: [[-16, -3, 3], [-16, 3, 3], [-9, -6, 3]]
planner:
  # Beyond the paper: the drones move on to shot types the team has not shown lately
  # (docs/performance.md, "The shot-change term").
  shot_change_weight: 0.2
  shot_change_time_s: 20
  priors:
    - {type: no_overhead, max_phi_deg: 30}

director:
  new_type: 1   # a cut prefers a camera bringing a shot type the film has not shown lately
