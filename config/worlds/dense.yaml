# The paper's "dense" setting: a person walking through a dense forest of about 30 x 30 m.
name: dense
person_yaw: 0.0                # rad; the person starts at the origin and walks along +x
drone_start_distance: 3.0      # m
drone_start_height: 1.5        # m
drone_start_clearance: 0.8     # m
octomap_resolution: 0.1        # m
forest:
  size_x: 30.0
  size_y: 30.0
  trunks_per_square_metre: 0.2    # ~180 trees, ~2.2 m apart
  min_radius: 0.15
  max_radius: 0.35
  min_height: 5.0
  max_height: 10.0
  clearing_radius: 3.0
  min_trunk_gap: 0.8              # the drone (~0.5 m wide) still fits between trunks
  path_half_width: 1.2
  canopy_probability: 0.5
  min_canopy_radius: 1.0
  max_canopy_radius: 2.0
