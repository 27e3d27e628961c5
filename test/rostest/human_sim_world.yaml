# A hand-made world description (src/sim/README.md format) for the human_sim rostest.
format_version: 1
world: test
ground: {size_x: 30.0, size_y: 30.0, z: 0.0}
person_start: [0.0, 0.0, 0.0]
person_path: [[0.0, 0.0], [12.0, 0.0]]
path_half_width: 1.5
trunks:
  - [3.0, 2.0, 0.3, 8.0]
  - [6.0, -1.9, 0.25, 7.0]
  - [-4.0, 1.0, 0.3, 8.0]
canopies: []
