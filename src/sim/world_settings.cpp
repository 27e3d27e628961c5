#include "active_hpe/sim/world_settings.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace active_hpe::sim {
namespace {

void require(bool condition, const std::string& field, const std::string& what, double value) {
  if (!condition) {
    throw std::invalid_argument("WorldSettings." + field + " " + what + ", got " + std::to_string(value));
  }
}

// Overwrites `value` with node[key] if present; the error names the file and the key.
template <typename T>
void readOptional(const YAML::Node& node, const std::string& key, const std::string& path, T& value) {
  if (!node[key]) return;
  try {
    value = node[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": bad value of '" + key + "': " + e.what());
  }
}

// Where the half-line from the origin along `direction` leaves the area [-sx/2, sx/2] x [-sy/2, sy/2].
Eigen::Vector2d exitPoint(const Eigen::Vector2d& direction, double size_x, double size_y) {
  double t = std::numeric_limits<double>::infinity();
  if (std::abs(direction.x()) > 1e-12) t = std::min(t, 0.5 * size_x / std::abs(direction.x()));
  if (std::abs(direction.y()) > 1e-12) t = std::min(t, 0.5 * size_y / std::abs(direction.y()));
  return t * direction;
}

}  // namespace

void WorldSettings::validate() const {
  forest.validate();
  require(std::isfinite(person_yaw), "person_yaw", "must be finite", person_yaw);
  require(std::isfinite(drone_start_distance) && drone_start_distance > 0.0, "drone_start_distance", "must be > 0",
          drone_start_distance);
  require(std::isfinite(drone_start_height) && drone_start_height > 0.0, "drone_start_height", "must be > 0",
          drone_start_height);
  require(std::isfinite(drone_start_clearance) && drone_start_clearance >= 0.0, "drone_start_clearance",
          "must be >= 0", drone_start_clearance);
  require(std::isfinite(octomap_resolution) && octomap_resolution > 0.0, "octomap_resolution", "must be > 0",
          octomap_resolution);
}

WorldSettings loadWorldSettings(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  WorldSettings s;
  readOptional(root, "name", path, s.name);
  readOptional(root, "person_yaw", path, s.person_yaw);
  readOptional(root, "drone_start_distance", path, s.drone_start_distance);
  readOptional(root, "drone_start_height", path, s.drone_start_height);
  readOptional(root, "drone_start_clearance", path, s.drone_start_clearance);
  readOptional(root, "octomap_resolution", path, s.octomap_resolution);
  if (const YAML::Node forest = root["forest"]) {
    ForestConfig& f = s.forest;
    readOptional(forest, "size_x", path, f.size_x);
    readOptional(forest, "size_y", path, f.size_y);
    readOptional(forest, "trunks_per_square_metre", path, f.trunks_per_square_metre);
    readOptional(forest, "min_radius", path, f.min_radius);
    readOptional(forest, "max_radius", path, f.max_radius);
    readOptional(forest, "min_height", path, f.min_height);
    readOptional(forest, "max_height", path, f.max_height);
    readOptional(forest, "clearing_radius", path, f.clearing_radius);
    readOptional(forest, "min_trunk_gap", path, f.min_trunk_gap);
    readOptional(forest, "path_half_width", path, f.path_half_width);
    readOptional(forest, "canopy_probability", path, f.canopy_probability);
    readOptional(forest, "min_canopy_radius", path, f.min_canopy_radius);
    readOptional(forest, "max_canopy_radius", path, f.max_canopy_radius);
  }
  s.validate();
  return s;
}

WorldDescription generateWorld(const WorldSettings& settings, uint32_t seed) {
  settings.validate();
  ForestConfig forest_config = settings.forest;
  forest_config.seed = seed;
  forest_config.path_heading = settings.person_yaw;
  const ForestWorld forest = ForestWorld::generate(forest_config);

  WorldDescription d;
  d.world = settings.name;
  d.seed = seed;
  d.ground_size_x = forest_config.size_x;
  d.ground_size_y = forest_config.size_y;
  d.trunks = forest.trunks();
  d.canopies = forest.canopies();
  d.person_start = Eigen::Vector3d(0.0, 0.0, settings.person_yaw);
  const Eigen::Vector2d heading(std::cos(settings.person_yaw), std::sin(settings.person_yaw));
  if (forest_config.path_half_width > 0.0) {
    d.person_path_end = exitPoint(heading, forest_config.size_x, forest_config.size_y);
    d.path_half_width = forest_config.path_half_width;
  }
  d.clearing_radius = forest_config.clearing_radius;
  d.octomap_resolution = settings.octomap_resolution;

  // In front of the person first, then alternately to either side in 15 degree steps.
  constexpr int kAzimuthSteps = 24;
  for (int i = 0; i < kAzimuthSteps; ++i) {
    const int side = (i + 1) / 2 * (i % 2 ? 1 : -1);
    const double azimuth = settings.person_yaw + side * 2.0 * M_PI / kAzimuthSteps;
    const Eigen::Vector3d position(settings.drone_start_distance * std::cos(azimuth),
                                   settings.drone_start_distance * std::sin(azimuth), settings.drone_start_height);
    if (forest.distanceToObstacles(position) >= settings.drone_start_clearance) {
      d.drone_start = Eigen::Vector4d(position.x(), position.y(), position.z(), std::atan2(-position.y(), -position.x()));
      return d;
    }
  }
  throw std::runtime_error("generateWorld(" + settings.name + ", seed " + std::to_string(seed) +
                           "): no free drone start at drone_start_distance");
}

}  // namespace active_hpe::sim
