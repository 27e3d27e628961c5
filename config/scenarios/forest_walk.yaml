# Walking through a forest with gestures on the way (the paper's large-scale and dense tasks).
# world: set it to the simulator's world description (src/sim/README.md), relative to this file;
# "" walks in an open field.
seed: 3
body_shape: 1
appearance_seed: 4
world: ""
speed: 1.2
clearance: 0.8
script:
  - {walk: {random_goals: 2}}
  - {gesture: wave, duration: 3.0}
  - {walk: {random_goals: 1}}
  - {gesture: raise_arm_over_face, duration: 3.0}
  - {gesture: point, duration: 2.0}
  - {walk: {random_goals: 1}}
  - {gesture: crouch, duration: 3.0}
  - {gesture: arms_crossed, duration: 3.0}
  - {walk: {waypoints: [[0.0, 0.0]]}}
