#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <unistd.h>

#include "active_hpe/mapping/octomap_io.h"
#include "grid_config.h"

using active_hpe::mapping::insertOctree;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;
using active_hpe::mapping::readOctomap;
using active_hpe::mapping::saveOctomap;
using Eigen::Vector3d;
using Eigen::Vector3i;

namespace {

OccupancyGridConfig config() {
  return active_hpe::mapping::test_support::gridConfig(0.1, Vector3d(3.0, 2.0, 1.5));
}

std::string temporaryPath(const std::string& name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) + name + "_" +
         std::to_string(::getpid()) + ".bt";
}

}  // namespace

TEST(OctomapIo, SaveLoadRoundTripKeepsEveryKnownCell) {
  OccupancyGrid grid(config());
  grid.moveWindowTo(Vector3d(10.37, -4.21, 1.3));  // away from the origin, wrapped ring buffer
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const double u = unit(rng);
        const Vector3d c = grid.cellCentre(Vector3i(x, y, z));
        if (u < 0.1) grid.setOccupied(c);
        else if (u < 0.6) grid.setFree(c);
      }
  // A cell in between: one hit on an unknown cell (p = 0.7) is not occupied for the grid (0.8), so
  // it must not be occupied in the file either (OctoMap's own threshold is 0.5).
  Vector3i unknown = lo;
  while (!grid.isUnknownCell(unknown)) ++unknown.z();
  const Vector3d one_hit = grid.cellCentre(unknown);
  grid.integrate(one_hit, {one_hit});
  ASSERT_NEAR(*grid.occupancyProbability(one_hit), 0.7, 1e-6);
  const std::string path = temporaryPath("round_trip");
  saveOctomap(grid, path);

  OccupancyGrid loaded(config());
  loaded.moveWindowTo(Vector3d(10.37, -4.21, 1.3));
  const auto tree = readOctomap(path);
  EXPECT_NEAR(tree->getResolution(), 0.1, 1e-9);
  EXPECT_GT(insertOctree(*tree, &loaded), 0u);
  std::remove(path.c_str());
  int occupied = 0;
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const Vector3i g(x, y, z);
        ASSERT_EQ(loaded.isOccupiedCell(g), grid.isOccupiedCell(g)) << x << " " << y << " " << z;
        ASSERT_EQ(loaded.isUnknownCell(g), grid.isUnknownCell(g)) << x << " " << y << " " << z;
        occupied += grid.isOccupiedCell(g);
      }
  EXPECT_GT(occupied, 500);
}

TEST(OctomapIo, CoarseLeavesCoverTheGridCellsInside) {
  octomap::OcTree tree(0.2);
  tree.updateNode(octomap::point3d(0.3f, 0.1f, 0.1f), true);   // leaf [0.2, 0.4) x [0, 0.2) x [0, 0.2)
  tree.updateNode(octomap::point3d(-0.3f, 0.1f, 0.1f), false);  // a free leaf
  OccupancyGrid grid(config());
  EXPECT_EQ(insertOctree(tree, &grid), 16u);  // 8 cells of 0.1 m per leaf
  for (int x = 2; x <= 3; ++x)
    for (int y = 0; y <= 1; ++y)
      for (int z = 0; z <= 1; ++z) EXPECT_TRUE(grid.isOccupiedCell(Vector3i(x, y, z)));
  EXPECT_FALSE(grid.isOccupiedCell(Vector3i(4, 0, 0)));
  EXPECT_TRUE(grid.isUnknownCell(Vector3i(4, 0, 0)));
  EXPECT_FALSE(grid.isUnknownCell(Vector3i(-3, 1, 1)));
  EXPECT_FALSE(grid.isOccupiedCell(Vector3i(-3, 1, 1)));
}

TEST(OctomapIo, OnlyTheWindowIsFilled) {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  tree.updateNode(octomap::point3d(20.05f, 0.05f, 0.05f), true);  // far outside the window
  OccupancyGrid grid(config());
  EXPECT_EQ(insertOctree(tree, &grid), 1u);
  EXPECT_TRUE(grid.isOccupied(Vector3d(0.05, 0.05, 0.05)));
  grid.moveWindowTo(Vector3d(20.0, 0.0, 0.0));  // the prior fills the window where it now is
  EXPECT_EQ(insertOctree(tree, &grid), 1u);
  EXPECT_TRUE(grid.isOccupied(Vector3d(20.05, 0.05, 0.05)));
}

TEST(OctomapIo, ReinsertingCanKeepWhatTheSensorSaw) {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  tree.updateNode(octomap::point3d(0.15f, 0.05f, 0.05f), true);
  OccupancyGrid grid(config());
  grid.setFree(Vector3d(0.05, 0.05, 0.05));  // observed free since the prior was made
  EXPECT_EQ(insertOctree(tree, &grid, false), 1u);
  EXPECT_FALSE(grid.isOccupied(Vector3d(0.05, 0.05, 0.05)));
  EXPECT_TRUE(grid.isOccupied(Vector3d(0.15, 0.05, 0.05)));
  EXPECT_EQ(insertOctree(tree, &grid), 2u);
  EXPECT_TRUE(grid.isOccupied(Vector3d(0.05, 0.05, 0.05)));
}

TEST(OctomapIo, TheAccumulatorSavesWhatTheWindowForgot) {
  OccupancyGrid grid(config());  // 3 x 2 x 1.5 m
  active_hpe::mapping::OctomapAccumulator accumulator(grid.resolution());
  const Vector3d early(-1.25, 0.05, 0.05), late(9.05, 0.05, 0.05), seen_free(-1.05, 0.05, 0.05);
  grid.setOccupied(early);
  grid.setFree(seen_free);
  for (double x = 0.0; x <= 9.0; x += 0.25) {  // fly 9 m along x: `early` leaves the window
    accumulator.rememberCellsLeaving(grid, Vector3d(x, 0, 0));
    grid.moveWindowTo(Vector3d(x, 0, 0));
  }
  grid.setOccupied(late);
  ASSERT_FALSE(grid.inWindow(early));
  EXPECT_EQ(accumulator.rememberedLeaves(), 2u);
  const std::string path = temporaryPath("accumulated");
  accumulator.save(grid, path);
  const auto tree = readOctomap(path);
  std::remove(path.c_str());

  OccupancyGridConfig everything = config();
  everything.window_size = Vector3d(30.0, 2.0, 1.5);
  OccupancyGrid loaded(everything);
  insertOctree(*tree, &loaded);
  EXPECT_TRUE(loaded.isOccupied(early));
  EXPECT_TRUE(loaded.isOccupied(late));
  EXPECT_FALSE(loaded.isUnknown(seen_free));
  EXPECT_FALSE(loaded.isOccupied(seen_free));
  EXPECT_TRUE(loaded.isUnknown(Vector3d(4.05, 0.05, 0.05)));
}

TEST(OctomapIo, MissingFilesThrow) {
  EXPECT_THROW(readOctomap("/nonexistent/dir/map.bt"), std::runtime_error);
  EXPECT_THROW(saveOctomap(OccupancyGrid(config()), "/nonexistent/dir/map.bt"), std::runtime_error);
}
