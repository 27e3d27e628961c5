# Test scenario: an unhurried walk along the world's person_path, forward only.
seed: 3
body_shape: 1
appearance_seed: 5
world: ""
speed: 0.8
clearance: 0.8
script:
  - {walk: {person_path: forward}}
