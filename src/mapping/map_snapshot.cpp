#include "active_hpe/mapping/map_snapshot.h"

#include <mutex>
#include <unordered_map>

namespace active_hpe::mapping {
namespace {

struct Registry {
  std::mutex mutex;
  std::unordered_map<std::string, std::shared_ptr<const MapSnapshot>> snapshots;
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

void MapRegistry::publish(const std::string& name, std::shared_ptr<const MapSnapshot> snapshot) {
  std::shared_ptr<const MapSnapshot> replaced;  // released outside the lock: freeing maps takes time
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  replaced = std::move(r.snapshots[name]);
  r.snapshots[name] = std::move(snapshot);
}

std::shared_ptr<const MapSnapshot> MapRegistry::latest(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.snapshots.find(name);
  return it == r.snapshots.end() ? nullptr : it->second;
}

void MapRegistry::remove(const std::string& name) {
  std::shared_ptr<const MapSnapshot> removed;
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.snapshots.find(name);
  if (it == r.snapshots.end()) return;
  removed = std::move(it->second);
  r.snapshots.erase(it);
}

}  // namespace active_hpe::mapping
