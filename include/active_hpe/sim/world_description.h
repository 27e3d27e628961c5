#pragma once
// A generated world as files: the primitive description (YAML, for the renderer, rviz markers and
// true-geometry checks) beside its OctoMap .bt (for map priors and mapping tests).
//
// World description format, version 1 (also in src/sim/README.md; readers ignore unknown keys):
//
//   format_version: 1
//   world: dense                                 # name of the setting that made it
//   seed: 3                                      # generator seed: the same seed gives the same file
//   frame_id: world                              # z up, the ground is the plane z = 0
//   ground: {size_x: 30.0, size_y: 30.0, z: 0.0} # flat ground; extent of the generated area, centred
//                                                # on the origin (m); the plane itself is unbounded
//   trunks: [[x, y, radius, height], ...]        # vertical cylinders standing on z = 0 (m)
//   canopies: [[x, y, z, radius], ...]           # spheres of foliage, centre and radius (m)
//   person_start: [x, y, yaw]                    # where the person stands (m, rad ccw from +x), in a
//                                                # clearing of radius `clearing_radius`
//   person_path: [[x0, y0], [x1, y1]]            # a straight free corridor the person may walk along
//   path_half_width: 1.5                         # of that corridor (m); 0 with no corridor
//   clearing_radius: 3.0                         # no obstacle within this of person_start (m)
//   drone_start: [x, y, z, yaw]                  # a free start pose of the drone facing the person
//   octomap: world.bt                            # the OctoMap of the same obstacles, relative to
//                                                # this file; occupied = within half a voxel of a surface
//   octomap_resolution: 0.1                      # m
//
// Numbers are written with 6 decimals so that the same seed gives a byte-identical file.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "active_hpe/sim/forest_world.h"

namespace active_hpe::sim {

struct WorldDescription {
  std::string world = "custom";
  uint32_t seed = 0;
  double ground_size_x = 30.0, ground_size_y = 30.0;  // m
  std::vector<Trunk> trunks;
  std::vector<Canopy> canopies;
  Eigen::Vector3d person_start = Eigen::Vector3d::Zero();  // x, y, yaw
  Eigen::Vector2d person_path_start = Eigen::Vector2d::Zero(), person_path_end = Eigen::Vector2d::Zero();
  double path_half_width = 0.0;
  double clearing_radius = 0.0;
  Eigen::Vector4d drone_start = Eigen::Vector4d::Zero();  // x, y, z, yaw
  std::string octomap_file = "world.bt";
  double octomap_resolution = 0.1;

  ForestWorld forest() const { return ForestWorld(trunks, canopies); }
};

// Writes / reads the YAML above. Reading throws std::runtime_error naming the file and the bad key.
std::string toYaml(const WorldDescription& description);
void writeWorldDescription(const WorldDescription& description, const std::string& path);
WorldDescription readWorldDescription(const std::string& path);

}  // namespace active_hpe::sim
