#pragma once
// How the planner reads the map that the mapping nodelet builds, in the same process (nodelet
// manager), without copying it over a topic and without locks around queries.
//
// After each update the writer (MappingNodelet) publishes an immutable MapSnapshot under a name
// (ROS parameter `map_name` of both nodelets, e.g. "local_map"). A reader calls
// MapRegistry::latest(name) once per planning cycle and keeps the returned shared_ptr for the whole
// cycle: that snapshot never changes and stays alive while held, however many updates happen in the
// meantime. Both calls are thread-safe (one mutex held only to swap or copy a pointer).
//
//   auto map = active_hpe::mapping::MapRegistry::latest("local_map");
//   if (!map) return;                                   // nothing mapped yet
//   if (map->grid.isInflatedOccupied(p)) ...            // front end
//   double d = map->esdf.distanceWithGradient(p, &g);   // optimizer
//
// The registry lives in libactive_hpe_mapping.so, which is a shared library so that every nodelet
// library of the process sees the same registry.

#include <cstdint>
#include <memory>
#include <string>

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"

namespace active_hpe::mapping {

struct MapSnapshot {
  OccupancyGrid grid;          // occupancy and inflation of the local window
  EsdfMap esdf;                // signed distance over the same window
  double stamp = 0.0;          // s (sim time): stamp of the last depth image integrated
  std::uint64_t sequence = 0;  // increases with every published snapshot of one writer
};

class MapRegistry {
 public:
  static void publish(const std::string& name, std::shared_ptr<const MapSnapshot> snapshot);
  // Empty until something was published under `name`.
  static std::shared_ptr<const MapSnapshot> latest(const std::string& name);
  // Forgets `name` (the writer shutting down); readers keep what they hold.
  static void remove(const std::string& name);
};

}  // namespace active_hpe::mapping
