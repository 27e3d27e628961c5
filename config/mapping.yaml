# MappingNodelet (src/mapping): private parameters; names are the library's Config fields.
# Defaults are the paper's local map (0.2 m cells, 10 x 10 x 4 m window following the drone).
# A key it does not know (a misspelling) stops it at start, naming the key.

world_frame: world
map_name: local_map             # MapRegistry name: the planner nodelet reads the same one

# OccupancyGridConfig
resolution: 0.2                 # m
window_size: [16.0, 16.0, 4.0]  # m, centred on the camera, moves with it (ring buffer); wider than the
                                #   paper's 10 x 10 so that what the camera sees beyond the person (up to
                                #   max_range) stays known: the far side of the orbit the drone flies
                                #   around the person, 8.5 m away
probability_hit: 0.70
probability_miss: 0.35
clamp_min: 0.12
clamp_max: 0.97
occupancy_threshold: 0.80
inflation_radius: 0.3           # m, isInflatedOccupied (planner front end)
merge_rays_by_end_cell: true    # one ray per end cell and frame (much faster, covers the frustum)
sensor_clear_radius: 0.4        # m around the camera marked free: the drone occupies it (arms and propellers
                                #   reach ~0.38 m from its centre), and the camera never sees its own flanks

# DepthProjectorConfig
skip_pixel: 2
min_range: 0.2                  # m
max_range: 8.0                  # m: farther returns only clear free space up to here (a D435 is usable to
                                #   about 8 m; the camera stops at 10 m)
clear_no_return: false          # true: pixels without a return (depth 0 or +Inf) clear free space up to
                                #   max_range (config/online_map.yaml turns it on)
min_return_fraction: 0.1        # a frame with fewer returns than this share of its pixels clears nothing by
                                #   its no-return pixels (a blind sensor, not an empty world)

# EsdfConfig
unknown_as_occupied: false
max_distance: 100.0             # m

visualization_rate: 2.0         # Hz (sim time) of ~occupied_voxels, ~inflated_voxels, ~esdf_slice; 0: off
esdf_slice_height: 1.5          # m (world z)
prior_map: ""                   # .bt (e.g. config/worlds/<name>/world.bt) loaded as the window moves
save_map_path: active_hpe_map.bt  # ~save_map writes here (relative paths: the node's working dir)
frame_ack: false                # true (config/lockstep.yaml): acknowledge every depth frame on /sim/frame_ack once mapped
