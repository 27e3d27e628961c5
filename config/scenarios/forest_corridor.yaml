# Walking to and fro along the corridor the world generator keeps free (large_scale and dense worlds),
# with gestures at the ends. Needs a world with a person_path: give it as human_sim_node's ~world
# (launch/human.launch world:=...) since world descriptions are generated (scripts/generate_world).
seed: 1
body_shape: 2
appearance_seed: 8
world: ""
speed: 1.2
clearance: 0.8
script:
  - {walk: {person_path: forward}}
  - {gesture: wave, duration: 3.0}
  - {walk: {person_path: back}}
  - {gesture: raise_arm_over_face, duration: 3.0}
