#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "active_hpe/mapping/map_snapshot.h"

using active_hpe::mapping::EsdfMap;
using active_hpe::mapping::MapRegistry;
using active_hpe::mapping::MapSnapshot;
using active_hpe::mapping::OccupancyGrid;
using Eigen::Vector3d;

namespace {

std::shared_ptr<const MapSnapshot> snapshotWithObstacleAt(const Vector3d& p, std::uint64_t sequence) {
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->grid.setOccupied(p);
  snapshot->esdf.update(snapshot->grid);
  snapshot->sequence = sequence;
  return snapshot;
}

// A cell centre that depends on the sequence number (the ESDF is exactly 0 there).
Vector3d obstacleOf(std::uint64_t sequence) { return Vector3d(0.2 * (sequence % 10) + 0.1, 0.1, 0.1); }

}  // namespace

TEST(MapRegistry, HandsOutTheLatestSnapshotByName) {
  EXPECT_EQ(MapRegistry::latest("test_map"), nullptr);
  MapRegistry::publish("test_map", snapshotWithObstacleAt(Vector3d(1, 0, 0), 1));
  const auto held = MapRegistry::latest("test_map");
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(held->sequence, 1u);
  MapRegistry::publish("test_map", snapshotWithObstacleAt(Vector3d(-1, 0, 0), 2));
  // The reader's snapshot is unchanged by the newer one.
  EXPECT_TRUE(held->grid.isOccupied(Vector3d(1, 0, 0)));
  EXPECT_FALSE(held->grid.isOccupied(Vector3d(-1, 0, 0)));
  EXPECT_EQ(MapRegistry::latest("test_map")->sequence, 2u);
  EXPECT_EQ(MapRegistry::latest("other_map"), nullptr);
  MapRegistry::remove("test_map");
  EXPECT_EQ(MapRegistry::latest("test_map"), nullptr);
  EXPECT_EQ(held->sequence, 1u);
}

TEST(MapRegistry, ACopiedGridDoesNotFollowTheOriginal) {
  OccupancyGrid working;
  working.setOccupied(Vector3d(1, 0, 0));
  MapSnapshot snapshot{working, EsdfMap(), 0.0, 0};
  working.setFree(Vector3d(1, 0, 0));
  working.integrate(Vector3d::Zero(), {Vector3d(0, 1, 0)});
  EXPECT_TRUE(snapshot.grid.isOccupied(Vector3d(1, 0, 0)));
  EXPECT_TRUE(snapshot.grid.isUnknown(Vector3d(0, 0.5, 0)));
  snapshot.grid.integrate(Vector3d::Zero(), {Vector3d(0, 1, 0)});  // the copy can integrate on its own
  EXPECT_FALSE(snapshot.grid.isUnknown(Vector3d(0, 0.5, 0)));
}

TEST(MapRegistry, ConcurrentReadersAlwaysSeeCompleteSnapshots) {
  std::atomic<bool> done{false};
  std::atomic<int> inconsistent{0};
  std::thread reader([&] {
    while (!done) {
      const auto snapshot = MapRegistry::latest("concurrent_map");
      if (!snapshot) continue;
      // Each snapshot has its obstacle where its sequence number says.
      const Vector3d p = obstacleOf(snapshot->sequence);
      if (!snapshot->grid.isOccupied(p) || snapshot->esdf.distance(p) != 0.0) ++inconsistent;
    }
  });
  for (std::uint64_t i = 0; i < 200; ++i)
    MapRegistry::publish("concurrent_map", snapshotWithObstacleAt(obstacleOf(i), i));
  done = true;
  reader.join();
  EXPECT_EQ(inconsistent, 0);
  MapRegistry::remove("concurrent_map");
}
