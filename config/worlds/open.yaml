# The paper's "challenging pose" setting: a person standing still in an open field with a few trees.
name: open
person_yaw: 0.0                # rad; the person stands at the origin facing +x
drone_start_distance: 4.0      # m
drone_start_height: 1.5        # m
drone_start_clearance: 1.0     # m
octomap_resolution: 0.1        # m
forest:
  size_x: 30.0
  size_y: 30.0
  trunks_per_square_metre: 0.01   # ~9 trees
  min_radius: 0.2
  max_radius: 0.4
  min_height: 5.0
  max_height: 9.0
  clearing_radius: 7.0            # room to circle the person at the usual 3-6 m
  min_trunk_gap: 2.0
  path_half_width: 0.0            # the person does not walk
  canopy_probability: 0.8
  min_canopy_radius: 1.5
  max_canopy_radius: 2.5
