# A world description (format version 1) for camera_sim.test: one trunk at the origin.
format_version: 1
world: camera_sim_test
ground: {size_x: 10.0, size_y: 10.0, z: 0.0}
trunks: [[0.0, 0.0, 0.3, 2.0]]
canopies: []
