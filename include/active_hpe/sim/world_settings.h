#pragma once
// The paper's three simulation settings (`open`, `large_scale`, `dense`) as parameter files
// (config/worlds/<name>.yaml) and the seeded generation of a world description from one.

#include <cstdint>
#include <string>

#include "active_hpe/sim/forest_world.h"
#include "active_hpe/sim/world_description.h"

namespace active_hpe::sim {

struct WorldSettings {
  std::string name = "custom";
  // The person stands at the origin in the forest's clearing; forest.path_heading is set to
  // person_yaw (the path runs the way they face) and forest.seed to the seed of generateWorld.
  ForestConfig forest;
  double person_yaw = 0.0;             // rad, ccw from +x
  double drone_start_distance = 4.0;   // m, horizontal, from the person
  double drone_start_height = 1.5;     // m above the ground
  double drone_start_clearance = 1.0;  // m to the nearest obstacle surface
  double octomap_resolution = 0.1;     // m

  void validate() const;
};

// Reads a settings file: `name`, `person_yaw`, `drone_start_distance`, `drone_start_height`,
// `drone_start_clearance`, `octomap_resolution` and a `forest` map with ForestConfig's field names;
// a missing key keeps its default. Throws std::runtime_error naming the file and key, or
// std::invalid_argument from validate().
WorldSettings loadWorldSettings(const std::string& path);

// Deterministic by seed. The drone starts in front of the person (or as near to in front as a free
// spot at drone_start_distance allows), facing them. Throws std::runtime_error if no spot is free.
WorldDescription generateWorld(const WorldSettings& settings, uint32_t seed);

}  // namespace active_hpe::sim
