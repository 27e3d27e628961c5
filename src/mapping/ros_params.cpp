#include "ros_params.h"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "active_hpe/ros/param_reader.h"

namespace active_hpe::mapping {
namespace {

template <typename T>
void read(ParamReader& params, const std::string& name, T* value) {
  params.read(name, *value);
}

// The Configs name their fields; say which ROS parameter that is.
template <typename Config>
void validateAs(const Config& config, const std::string& namespace_name) {
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("bad parameter in " + namespace_name + ": " + e.what());
  }
}

}  // namespace

MappingNodeConfig readMappingParameters(ParamReader& params) {
  const ros::NodeHandle& nh = params.nodeHandle();
  MappingNodeConfig c;
  OccupancyGridConfig& g = c.grid;
  read(params, "resolution", &g.resolution);
  std::vector<double> window_size{g.window_size.x(), g.window_size.y(), g.window_size.z()};
  read(params, "window_size", &window_size);
  if (window_size.size() != 3)
    throw std::invalid_argument("parameter " + nh.resolveName("window_size") + " must have 3 entries (x, y, z in m)");
  g.window_size = Eigen::Vector3d(window_size[0], window_size[1], window_size[2]);
  read(params, "probability_hit", &g.probability_hit);
  read(params, "probability_miss", &g.probability_miss);
  read(params, "clamp_min", &g.clamp_min);
  read(params, "clamp_max", &g.clamp_max);
  read(params, "occupancy_threshold", &g.occupancy_threshold);
  read(params, "inflation_radius", &g.inflation_radius);
  read(params, "merge_rays_by_end_cell", &g.merge_rays_by_end_cell);
  read(params, "sensor_clear_radius", &g.sensor_clear_radius);

  DepthProjectorConfig& p = c.projector;
  read(params, "skip_pixel", &p.skip_pixel);
  read(params, "min_range", &p.min_range);
  read(params, "max_range", &p.max_range);
  read(params, "clear_no_return", &p.clear_no_return);
  read(params, "min_return_fraction", &p.min_return_fraction);

  read(params, "unknown_as_occupied", &c.esdf.unknown_as_occupied);
  read(params, "max_distance", &c.esdf.max_distance);

  read(params, "world_frame", &c.world_frame);
  read(params, "map_name", &c.map_name);
  read(params, "visualization_rate", &c.visualization_rate);
  read(params, "frame_ack", &c.frame_ack);
  read(params, "esdf_slice_height", &c.esdf_slice_height);
  read(params, "prior_map", &c.prior_map);
  read(params, "save_map_path", &c.save_map_path);

  const std::string ns = nh.getNamespace();
  validateAs(c.grid, ns);
  validateAs(c.projector, ns);
  validateAs(c.esdf, ns);
  if (c.world_frame.empty()) throw std::invalid_argument("parameter " + nh.resolveName("world_frame") + " is empty");
  if (c.map_name.empty()) throw std::invalid_argument("parameter " + nh.resolveName("map_name") + " is empty");
  if (!(c.visualization_rate >= 0.0 && std::isfinite(c.visualization_rate)))
    throw std::invalid_argument("parameter " + nh.resolveName("visualization_rate") + " must be >= 0 (0: off)");
  if (!c.prior_map.empty() && !std::ifstream(c.prior_map))
    throw std::invalid_argument("parameter " + nh.resolveName("prior_map") + " names no readable file: " + c.prior_map);
  if (!std::isfinite(c.esdf_slice_height))
    throw std::invalid_argument("parameter " + nh.resolveName("esdf_slice_height") + " must be finite");
  return c;
}

}  // namespace active_hpe::mapping
