#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "active_hpe/mapping/occupancy_grid.h"
#include "grid_config.h"

using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;
using Eigen::Vector3d;
using Eigen::Vector3i;

namespace {

using CellSet = std::set<std::tuple<int, int, int>>;

OccupancyGridConfig smallConfig() {
  return active_hpe::mapping::test_support::gridConfig(0.1, Vector3d(4.0, 4.0, 2.0), 0.0);
}

Vector3d centreOf(const OccupancyGrid& grid, int x, int y, int z) { return grid.cellCentre(Vector3i(x, y, z)); }

// Every known cell of the window.
CellSet knownCells(const OccupancyGrid& grid) {
  CellSet known;
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z)
        if (!grid.isUnknownCell(Vector3i(x, y, z))) known.emplace(x, y, z);
  return known;
}

// Cells a segment passes through with a chord longer than 1e-9 m, by testing every cell of its
// bounding box (brute force for the DDA).
CellSet crossedCells(const OccupancyGrid& grid, const Vector3d& a, const Vector3d& b) {
  CellSet cells;
  const Vector3i lo = grid.globalIndex(a.cwiseMin(b)), hi = grid.globalIndex(a.cwiseMax(b));
  const double res = grid.resolution(), length = (b - a).norm();
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const Vector3d box_lo = Vector3i(x, y, z).cast<double>() * res, box_hi = box_lo.array() + res;
        double t0 = 0.0, t1 = 1.0;
        for (int k = 0; k < 3; ++k) {
          const double ta = (box_lo[k] - a[k]) / (b[k] - a[k]), tb = (box_hi[k] - a[k]) / (b[k] - a[k]);
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        if ((t1 - t0) * length > 1e-9) cells.emplace(x, y, z);
      }
  return cells;
}

double logit(double p) { return std::log(p / (1 - p)); }
double probability(double l) { return 1 / (1 + std::exp(-l)); }

}  // namespace

TEST(OccupancyGridConfig, RejectsBadFieldsByName) {
  OccupancyGridConfig config;
  config.resolution = 0.0;
  try {
    config.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
  }
  config = OccupancyGridConfig();
  config.probability_hit = 0.4;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = OccupancyGridConfig();
  config.occupancy_threshold = 0.99;  // above clamp_max: nothing could ever be occupied
  EXPECT_THROW(OccupancyGrid grid(config), std::invalid_argument);
  EXPECT_NO_THROW(OccupancyGridConfig().validate());
}

TEST(OccupancyGrid, AxisAlignedRayMarksFreeCellsAndTheHitCell) {
  OccupancyGrid grid(smallConfig());
  const Vector3d sensor = centreOf(grid, 0, 0, 0);
  grid.integrate(sensor, {centreOf(grid, 10, 0, 0)});
  for (int x = 0; x < 10; ++x) {
    ASSERT_TRUE(grid.occupancyProbability(centreOf(grid, x, 0, 0)).has_value()) << x;
    EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, x, 0, 0)), 0.35, 1e-6) << x;
  }
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 10, 0, 0)), 0.70, 1e-6);
  EXPECT_FALSE(grid.isOccupied(centreOf(grid, 10, 0, 0)));  // one hit at 0.7 < 0.8
  EXPECT_EQ(knownCells(grid).size(), 11u);                  // nothing beside the ray

  grid.integrate(sensor, {centreOf(grid, 10, 0, 0)});
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 10, 0, 0)), probability(2 * logit(0.7)), 1e-6);
  EXPECT_TRUE(grid.isOccupied(centreOf(grid, 10, 0, 0)));
  EXPECT_FALSE(grid.isOccupied(centreOf(grid, 9, 0, 0)));
  EXPECT_TRUE(grid.isUnknown(centreOf(grid, 11, 0, 0)));
}

TEST(OccupancyGrid, DdaVisitsExactlyTheCellsASegmentCrosses) {
  OccupancyGridConfig config = smallConfig();
  config.merge_rays_by_end_cell = false;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-1.5, 1.5), height(-0.8, 0.8);
  for (int trial = 0; trial < 200; ++trial) {
    OccupancyGrid grid(config);
    const Vector3d a(coordinate(rng), coordinate(rng), height(rng));
    const Vector3d b(coordinate(rng), coordinate(rng), height(rng));
    grid.integrate(a, {}, {b});
    const CellSet traced = knownCells(grid), sampled = crossedCells(grid, a, b);
    std::string difference;
    for (const auto& [x, y, z] : traced)
      if (!sampled.count({x, y, z})) difference += " +(" + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z) + ")";
    for (const auto& [x, y, z] : sampled)
      if (!traced.count({x, y, z})) difference += " -(" + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z) + ")";
    EXPECT_TRUE(difference.empty()) << "trial " << trial << " from " << a.transpose() << " to " << b.transpose() << ":" << difference;
  }
}

TEST(OccupancyGrid, HitWinsOverMissInOneScan) {
  OccupancyGridConfig config = smallConfig();
  config.probability_hit = 0.9;  // one hit is enough to be occupied
  OccupancyGrid grid(config);
  const Vector3d sensor = centreOf(grid, 0, 0, 0);
  // The second ray passes through the first one's hit cell.
  grid.integrate(sensor, {centreOf(grid, 5, 0, 0), centreOf(grid, 12, 0, 0)});
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 5, 0, 0)), 0.9, 1e-6);
  EXPECT_TRUE(grid.isOccupied(centreOf(grid, 5, 0, 0)));
  EXPECT_TRUE(grid.isOccupied(centreOf(grid, 12, 0, 0)));
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 8, 0, 0)), 0.35, 1e-6);  // one miss only
}

TEST(OccupancyGrid, EachCellGetsOneUpdatePerScan) {
  OccupancyGrid grid(smallConfig());
  const Vector3d sensor = centreOf(grid, 0, 0, 0);
  // Ten rays to the same cell: one hit, and one miss for each cell on the way.
  grid.integrate(sensor, std::vector<Vector3d>(10, centreOf(grid, 6, 0, 0)));
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 6, 0, 0)), 0.7, 1e-6);
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 3, 0, 0)), 0.35, 1e-6);
}

TEST(OccupancyGrid, LogOddsAreClamped) {
  OccupancyGrid grid(smallConfig());
  const Vector3d sensor = centreOf(grid, 0, 0, 0), target = centreOf(grid, 8, 0, 0);
  for (int i = 0; i < 100; ++i) grid.integrate(sensor, {target});
  EXPECT_NEAR(*grid.occupancyProbability(target), 0.97, 1e-6);
  EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, 4, 0, 0)), 0.12, 1e-6);
  // From the upper clamp, ceil((logit(0.97) - logit(0.8)) / -logit(0.35)) = 4 misses free the cell.
  for (int i = 0; i < 3; ++i) grid.integrate(sensor, {}, {centreOf(grid, 9, 0, 0)});
  EXPECT_TRUE(grid.isOccupied(target));
  grid.integrate(sensor, {}, {centreOf(grid, 9, 0, 0)});
  EXPECT_FALSE(grid.isOccupied(target));
}

TEST(OccupancyGrid, RaysAreClippedToTheWindow) {
  OccupancyGrid grid(smallConfig());  // x in [-2, 2)
  const Vector3d sensor = centreOf(grid, 0, 0, 0);
  grid.integrate(sensor, {Vector3d(5.0, 0.05, 0.05)});
  const CellSet known = knownCells(grid);
  EXPECT_EQ(known.size(), 20u);  // cells 0..19 along x
  for (int x = 0; x < 20; ++x) EXPECT_NEAR(*grid.occupancyProbability(centreOf(grid, x, 0, 0)), 0.35, 1e-6);
  EXPECT_FALSE(grid.isOccupied(Vector3d(5.0, 0.05, 0.05)));
  EXPECT_TRUE(grid.isUnknown(Vector3d(5.0, 0.05, 0.05)));
  EXPECT_FALSE(grid.inWindow(Vector3d(5.0, 0.05, 0.05)));
  // A sensor outside the window still clears the part of its ray that crosses the window.
  OccupancyGrid other(smallConfig());
  other.integrate(Vector3d(-3.0, 0.05, 0.05), {}, {Vector3d(-1.95, 0.05, 0.05)});
  EXPECT_EQ(knownCells(other).size(), 1u);
}

TEST(OccupancyGrid, NonFiniteInputIsIgnored) {
  OccupancyGrid grid(smallConfig());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  grid.integrate(Vector3d(nan, 0, 0), {Vector3d(1, 0, 0)});
  grid.integrate(Vector3d(0, 0, 0), {Vector3d(nan, 0, 0)}, {Vector3d(0, std::numeric_limits<double>::infinity(), 0)});
  grid.moveWindowTo(Vector3d(nan, 0, 0));
  EXPECT_TRUE(knownCells(grid).empty());
  EXPECT_FALSE(grid.isOccupied(Vector3d(nan, 0, 0)));
  EXPECT_TRUE(grid.isUnknown(Vector3d(nan, 0, 0)));
}

TEST(OccupancyGrid, InflationCoversExactlyTheRadius) {
  OccupancyGridConfig config = smallConfig();
  config.inflation_radius = 0.25;
  OccupancyGrid grid(config);
  const Vector3i obstacle(3, -2, 1);
  grid.setOccupied(grid.cellCentre(obstacle));
  for (int dx = -4; dx <= 4; ++dx)
    for (int dy = -4; dy <= 4; ++dy)
      for (int dz = -4; dz <= 4; ++dz) {
        const Vector3i g = obstacle + Vector3i(dx, dy, dz);
        const bool within = std::sqrt(double(dx * dx + dy * dy + dz * dz)) * 0.1 <= 0.25;
        EXPECT_EQ(grid.isInflatedOccupiedCell(g), within) << dx << " " << dy << " " << dz;
      }
  EXPECT_TRUE(grid.isInflatedOccupied(grid.cellCentre(obstacle) + Vector3d(0.2, 0.0, 0.0)));
  EXPECT_TRUE(grid.isInflatedOccupied(grid.cellCentre(obstacle) + Vector3d(0.2, 0.1, 0.1)));   // 0.245 m
  EXPECT_FALSE(grid.isInflatedOccupied(grid.cellCentre(obstacle) + Vector3d(0.2, 0.2, 0.0)));  // 0.283 m
  grid.setFree(grid.cellCentre(obstacle));
  for (int dx = -3; dx <= 3; ++dx) EXPECT_FALSE(grid.isInflatedOccupiedCell(obstacle + Vector3i(dx, 0, 0)));
}

TEST(OccupancyGrid, RingBufferKeepsCellsThatStayInTheWindow) {
  OccupancyGrid grid(smallConfig());  // 40 x 40 x 20 cells
  const Vector3d kept(1.55, -0.45, 0.35), lost(-1.85, 0.05, 0.05), free_cell(1.25, 1.25, -0.55);
  grid.setOccupied(kept);
  grid.setOccupied(lost);
  grid.setFree(free_cell);
  grid.moveWindowTo(Vector3d(0.62, -0.31, 0.1));
  EXPECT_TRUE(grid.isOccupied(kept));
  EXPECT_FALSE(grid.isUnknown(free_cell));
  EXPECT_FALSE(grid.isOccupied(free_cell));
  EXPECT_FALSE(grid.inWindow(lost));
  EXPECT_EQ(knownCells(grid).size(), 2u);
  // The storage of the lost cell is reused by cells entering on the other side: they are unknown.
  grid.moveWindowTo(Vector3d(0.0, 0.0, 0.0));
  EXPECT_TRUE(grid.inWindow(lost));
  EXPECT_TRUE(grid.isUnknown(lost));
  EXPECT_TRUE(grid.isOccupied(kept));
  EXPECT_EQ(knownCells(grid).size(), 2u);
  // A jump further than the window forgets everything.
  grid.moveWindowTo(Vector3d(100.0, 0.0, 0.0));
  EXPECT_TRUE(knownCells(grid).empty());
  grid.moveWindowTo(Vector3d(0.0, 0.0, 0.0));
  EXPECT_TRUE(knownCells(grid).empty());
}

TEST(OccupancyGrid, InflationStaysExactWhileTheWindowMoves) {
  OccupancyGridConfig config = smallConfig();
  config.window_size = Vector3d(2.0, 1.6, 1.2);
  config.inflation_radius = 0.22;
  OccupancyGrid grid(config);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> step(-0.35, 0.35), unit(0.0, 1.0);
  Vector3d centre = Vector3d::Zero();
  for (int round = 0; round < 30; ++round) {
    // Scatter a few obstacles (and clear a few) inside the window, then move it.
    for (int i = 0; i < 15; ++i) {
      const Vector3d p = grid.windowMinCorner() +
                         (grid.windowMaxCorner() - grid.windowMinCorner()).cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
      if (unit(rng) < 0.8) grid.setOccupied(p); else grid.setFree(p);
    }
    centre += Vector3d(step(rng), step(rng), step(rng));
    grid.moveWindowTo(centre);
    const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
    for (int x = lo.x(); x < hi.x(); ++x)
      for (int y = lo.y(); y < hi.y(); ++y)
        for (int z = lo.z(); z < hi.z(); ++z) {
          bool expected = false;  // brute force: an occupied window cell within the radius
          for (int dx = -2; dx <= 2 && !expected; ++dx)
            for (int dy = -2; dy <= 2 && !expected; ++dy)
              for (int dz = -2; dz <= 2 && !expected; ++dz)
                expected = std::sqrt(double(dx * dx + dy * dy + dz * dz)) * 0.1 <= 0.22 &&
                           grid.isOccupiedCell(Vector3i(x + dx, y + dy, z + dz));
          ASSERT_EQ(grid.isInflatedOccupiedCell(Vector3i(x, y, z)), expected)
              << "round " << round << " cell " << x << " " << y << " " << z;
        }
  }
}

TEST(OccupancyGrid, CopyOccupancyIsInWindowOrder) {
  OccupancyGrid grid(smallConfig());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  grid.moveWindowTo(Vector3d(0.77, -1.23, 0.41));  // non-zero ring offsets on every axis
  for (int i = 0; i < 300; ++i) {
    const Vector3d p = grid.windowMinCorner() +
                       (grid.windowMaxCorner() - grid.windowMinCorner()).cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    if (i % 3) grid.setOccupied(p); else grid.setFree(p);
  }
  std::vector<std::uint8_t> occupied, blocked;
  grid.copyOccupancy(false, &occupied);
  grid.copyOccupancy(true, &blocked);
  const Vector3i n = grid.windowCells();
  ASSERT_EQ(occupied.size(), size_t(n.prod()));
  for (int x = 0; x < n.x(); ++x)
    for (int y = 0; y < n.y(); ++y)
      for (int z = 0; z < n.z(); ++z) {
        const Vector3i g = grid.windowOrigin() + Vector3i(x, y, z);
        const size_t i = (size_t(x) * n.y() + y) * n.z() + z;
        ASSERT_EQ(bool(occupied[i]), grid.isOccupiedCell(g));
        ASSERT_EQ(bool(blocked[i]), grid.isOccupiedCell(g) || grid.isUnknownCell(g));
      }
}

TEST(OccupancyGrid, MergedRaysClearAlmostEveryCellThePointRaysCross) {
  OccupancyGridConfig exact = smallConfig(), fast = smallConfig();
  exact.merge_rays_by_end_cell = false;
  OccupancyGrid a(exact), b(fast);
  const Vector3d sensor(0.03, 0.02, 0.01);
  // A fan as dense as a 640 x 480 depth image at skip 2 (fx = 385): 0.9 cm between rays at 1.7 m.
  std::vector<Vector3d> hits;
  for (int i = 0; i < 160; ++i)
    for (int j = 0; j < 100; ++j) hits.emplace_back(1.7, -0.72 + 0.009 * i, -0.45 + 0.009 * j);
  a.integrate(sensor, hits);
  b.integrate(sensor, hits);
  const CellSet all = knownCells(a), some = knownCells(b);
  EXPECT_GT(some.size(), all.size() * 95 / 100) << some.size() << " of " << all.size();  // most of the fan's cells
  for (const auto& cell : some) EXPECT_TRUE(all.count(cell));
  for (const Vector3d& h : hits) EXPECT_EQ(a.occupancyProbability(h), b.occupancyProbability(h));
}

TEST(OccupancyGrid, TheSpaceAroundTheSensorBecomesKnownFree) {
  OccupancyGridConfig config = smallConfig();
  config.sensor_clear_radius = 0.25;
  OccupancyGrid grid(config);
  const Vector3d sensor(0.03, -0.02, 0.01);
  const Vector3d hit = sensor + Vector3d(0.1, 0.0, 0.0);  // a return inside the radius stays a hit
  grid.integrate(sensor, {hit});
  CellSet expected;
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z)
        if ((centreOf(grid, x, y, z) - sensor).norm() <= 0.25) expected.emplace(x, y, z);
  const Vector3i hit_cell = grid.globalIndex(hit);
  CellSet known = knownCells(grid);
  EXPECT_EQ(known, expected);  // the ray from the sensor to the hit lies inside the sphere
  for (const auto& [x, y, z] : expected) {
    const Vector3i g(x, y, z);
    EXPECT_EQ(grid.occupancyProbability(grid.cellCentre(g)).value() > 0.5, g == hit_cell);
  }
  OccupancyGrid plain(smallConfig());  // radius 0: only the ray's cells
  plain.integrate(sensor, {hit});
  EXPECT_LT(knownCells(plain).size(), expected.size());
}

TEST(OccupancyGrid, ObservedFreeMeansMoreMissesThanHits) {
  OccupancyGrid grid(smallConfig());  // hit 0.7 (log-odds 0.85), miss 0.35 (-0.62), occupied from 0.8
  const Vector3d sensor(0.05, 0.05, 0.05), cell(0.55, 0.05, 0.05), beyond(1.05, 0.05, 0.05);
  EXPECT_FALSE(grid.isObservedFree(cell));  // unknown
  grid.integrate(sensor, {cell});
  EXPECT_FALSE(grid.isObservedFree(cell));  // one return: p = 0.7, not occupied, not free
  EXPECT_FALSE(grid.isOccupied(cell));
  grid.integrate(sensor, {beyond});          // the ray passes through: a miss
  EXPECT_FALSE(grid.isObservedFree(cell));  // log-odds 0.85 - 0.62 > 0
  grid.integrate(sensor, {beyond});
  EXPECT_TRUE(grid.isObservedFree(cell));
  EXPECT_TRUE(grid.isObservedFree(centreOf(grid, 3, 0, 0)));  // the first miss of the ray
  EXPECT_FALSE(grid.isObservedFree(Vector3d(50.0, 0.0, 0.0)));  // outside the window
}
