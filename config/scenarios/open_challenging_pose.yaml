# The paper's first task: a static challenging pose in the open (no trees).
seed: 0
body_shape: 0
appearance_seed: 11
world: ""                 # or a world description; human_sim_node ~world overrides it. The person starts
                          # at the world's person_start (the origin in an open field).
script:
  - {pose: challenging}
