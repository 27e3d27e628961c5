# The paper's "large-scale" setting: a person walking through a sparse forest of about 60 x 60 m.
name: large_scale
person_yaw: 0.0                # rad; the person starts at the origin and walks along +x
drone_start_distance: 4.0      # m
drone_start_height: 1.5        # m
drone_start_clearance: 1.0     # m
octomap_resolution: 0.2        # m (the paper's map resolution; keeps the 60 x 60 m file small)
forest:
  size_x: 60.0
  size_y: 60.0
  trunks_per_square_metre: 0.04   # ~144 trees, ~5 m apart
  min_radius: 0.2
  max_radius: 0.4
  min_height: 6.0
  max_height: 12.0
  clearing_radius: 4.0
  min_trunk_gap: 1.5
  path_half_width: 1.5            # a free walking corridor along +x
  canopy_probability: 0.6
  min_canopy_radius: 1.5
  max_canopy_radius: 3.0
