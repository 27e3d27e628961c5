#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "active_hpe/mapping/esdf_map.h"
#include "grid_config.h"

using active_hpe::mapping::EsdfConfig;
using active_hpe::mapping::EsdfMap;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;
using Eigen::Vector3d;
using Eigen::Vector3i;

namespace {

OccupancyGridConfig gridConfig(const Vector3d& window_size = Vector3d(1.4, 1.1, 0.8)) {  // 14 x 11 x 8 cells
  return active_hpe::mapping::test_support::gridConfig(0.1, window_size, 0.0);
}

// A random map in a window moved off the origin, so that the grid's ring buffer is wrapped.
OccupancyGrid randomGrid(unsigned seed, double occupied_fraction, double unknown_fraction,
                         const Vector3d& window_size = Vector3d(1.4, 1.1, 0.8)) {
  OccupancyGrid grid(gridConfig(window_size));
  grid.moveWindowTo(Vector3d(0.43, -0.27, 0.18));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const double u = unit(rng);
        const Vector3d c = grid.cellCentre(Vector3i(x, y, z));
        if (u < occupied_fraction) grid.setOccupied(c);
        else if (u < 1.0 - unknown_fraction) grid.setFree(c);
      }
  return grid;
}

// The definition, by brute force over every pair of cells.
double bruteForceDistance(const OccupancyGrid& grid, const Vector3i& cell, bool unknown_as_occupied) {
  auto blocked = [&](const Vector3i& g) { return grid.isOccupiedCell(g) || (unknown_as_occupied && grid.isUnknownCell(g)); };
  const bool inside = blocked(cell);
  double best = std::numeric_limits<double>::infinity();
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const Vector3i g(x, y, z);
        if (blocked(g) != inside) best = std::min(best, (g - cell).cast<double>().norm() * grid.resolution());
      }
  return inside ? -(best - grid.resolution()) : best;
}

void expectEqualsBruteForce(const OccupancyGrid& grid, bool unknown_as_occupied) {
  EsdfConfig config;
  config.unknown_as_occupied = unknown_as_occupied;
  EsdfMap esdf(config);
  esdf.update(grid);
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const Vector3i g(x, y, z);
        const double expected = bruteForceDistance(grid, g, unknown_as_occupied);
        ASSERT_NEAR(esdf.cellDistance(g), expected, 1e-6) << x << " " << y << " " << z;
        ASSERT_NEAR(esdf.distance(grid.cellCentre(g)), expected, 1e-6) << x << " " << y << " " << z;
      }
}

}  // namespace

TEST(EsdfConfig, RejectsBadFieldsByName) {
  EsdfConfig config;
  config.max_distance = -1.0;
  try {
    config.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_distance"), std::string::npos);
  }
}

TEST(EsdfMap, EqualsBruteForceOnRandomMaps) {
  for (unsigned seed = 1; seed <= 4; ++seed) expectEqualsBruteForce(randomGrid(seed, 0.03, 0.1), false);
  expectEqualsBruteForce(randomGrid(5, 0.4, 0.1), false);   // dense: deep negative regions
  expectEqualsBruteForce(randomGrid(6, 0.002, 0.0), false); // sparse: long distances
  expectEqualsBruteForce(randomGrid(7, 0.03, 0.2), true);
}

TEST(EsdfMap, EqualsBruteForceOnWindowsOfAnyHeight) {
  // Heights that are not whole blocks of transform lanes (padded internally), one below a block.
  expectEqualsBruteForce(randomGrid(11, 0.05, 0.1, Vector3d(1.2, 0.9, 0.5)), false);   // 5 cells
  expectEqualsBruteForce(randomGrid(12, 0.03, 0.1, Vector3d(1.0, 1.3, 1.1)), false);   // 11 cells
  expectEqualsBruteForce(randomGrid(13, 0.3, 0.0, Vector3d(0.7, 0.6, 1.7)), false);    // 17 cells, dense
}

TEST(EsdfMap, EqualsBruteForceOnPillarsStandingOnTheGround) {
  // The benchmark's forest in small: long vertical runs, and sources shared by every lane of a block.
  OccupancyGrid grid(gridConfig(Vector3d(2.4, 2.0, 1.1)));  // 24 x 20 x 11 cells
  grid.moveWindowTo(Vector3d(0.43, -0.27, 0.18));
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector3d lo_corner = grid.windowMinCorner(), span = grid.windowMaxCorner() - lo_corner;
  std::vector<std::pair<Eigen::Vector2d, double>> pillars(5);  // centre, radius
  for (auto& [centre, radius] : pillars) {
    centre = lo_corner.head<2>() + span.head<2>().cwiseProduct(Eigen::Vector2d(unit(rng), unit(rng)));
    radius = 0.1 + 0.2 * unit(rng);
  }
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const Vector3d c = grid.cellCentre(Vector3i(x, y, z));
        bool occupied = c.z() < -0.1;  // the ground
        for (const auto& [centre, radius] : pillars) occupied |= (c.head<2>() - centre).norm() <= radius;
        if (occupied) grid.setOccupied(c);
        else grid.setFree(c);
      }
  expectEqualsBruteForce(grid, false);
}

TEST(EsdfMap, AWindowWithoutFreeCellsIsDeepInside) {
  OccupancyGrid grid(gridConfig(Vector3d(0.3, 0.3, 0.3)));
  const Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) grid.setOccupied(grid.cellCentre(Vector3i(x, y, z)));
  EsdfConfig config;
  config.max_distance = 5.0;
  EsdfMap esdf(config);
  esdf.update(grid);
  EXPECT_EQ(esdf.cellDistance(lo), -5.0);  // no free cell anywhere: clamped
}

TEST(EsdfMap, HandMadeBlock) {
  OccupancyGridConfig config = gridConfig();
  config.window_size = Vector3d(2.0, 2.0, 2.0);
  OccupancyGrid grid(config);  // cells -10 .. 9
  for (int x = -2; x <= 2; ++x)
    for (int y = -2; y <= 2; ++y)
      for (int z = -2; z <= 2; ++z) grid.setOccupied(grid.cellCentre(Vector3i(x, y, z)));
  EsdfMap esdf;
  esdf.update(grid);
  EXPECT_NEAR(esdf.cellDistance(Vector3i(0, 0, 0)), -0.2, 1e-6);  // 3 cells to free space, minus one
  EXPECT_NEAR(esdf.cellDistance(Vector3i(2, 0, 0)), 0.0, 1e-6);   // boundary layer
  EXPECT_NEAR(esdf.cellDistance(Vector3i(5, 0, 0)), 0.3, 1e-6);
  EXPECT_NEAR(esdf.cellDistance(Vector3i(5, 5, 0)), std::sqrt(18.0) * 0.1, 1e-6);
  // Half-way between two centres the field is their mean (trilinear).
  const Vector3d between = 0.5 * (grid.cellCentre(Vector3i(5, 0, 0)) + grid.cellCentre(Vector3i(6, 0, 0)));
  EXPECT_NEAR(esdf.distance(between), 0.35, 1e-6);
}

TEST(EsdfMap, EmptyAndNotYetUpdatedMapsAreAtMaxDistance) {
  EsdfConfig config;
  config.max_distance = 7.0;
  EsdfMap esdf(config);
  Vector3d gradient(1, 1, 1);
  EXPECT_EQ(esdf.distanceWithGradient(Vector3d(0.1, 0.2, 0.3), &gradient), 7.0);
  EXPECT_EQ(gradient, Vector3d::Zero());
  esdf.update(OccupancyGrid(gridConfig()));
  EXPECT_EQ(esdf.distanceWithGradient(Vector3d(0.1, 0.2, 0.3), &gradient), 7.0);
  EXPECT_EQ(gradient, Vector3d::Zero());
}

TEST(EsdfMap, GradientMatchesFiniteDifferences) {
  const OccupancyGrid grid = randomGrid(9, 0.03, 0.0);
  EsdfMap esdf;
  esdf.update(grid);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-6;
  int checked = 0;
  while (checked < 500) {
    // Strictly between cell centres (the interpolant has kinks on the planes through centres).
    const Vector3d lo = grid.windowMinCorner().array() + 0.5 * grid.resolution();
    const Vector3d span = grid.windowMaxCorner() - grid.windowMinCorner() - Vector3d::Constant(grid.resolution());
    const Vector3d p = lo + span.cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    const Vector3d frac = (p / grid.resolution() - Vector3d::Constant(0.5)).array() - (p / grid.resolution() - Vector3d::Constant(0.5)).array().floor();
    if ((frac.array() < 1e-3).any() || (frac.array() > 1 - 1e-3).any()) continue;
    Vector3d gradient;
    esdf.distanceWithGradient(p, &gradient);
    for (int a = 0; a < 3; ++a) {
      Vector3d e = Vector3d::Zero();
      e[a] = h;
      const double numeric = (esdf.distance(p + e) - esdf.distance(p - e)) / (2 * h);
      ASSERT_NEAR(gradient[a], numeric, 1e-4) << "axis " << a << " at " << p.transpose();
    }
    ++checked;
  }
}

TEST(EsdfMap, QueriesOutsideTheWindowUseTheNearestWindowValue) {
  const OccupancyGrid grid = randomGrid(4, 0.03, 0.0);
  EsdfMap esdf;
  esdf.update(grid);
  const Vector3i corner = grid.windowOrigin() + grid.windowCells() - Vector3i::Ones();
  const Vector3d outside = grid.cellCentre(corner) + Vector3d(3.0, 2.0, 1.0);
  Vector3d gradient;
  EXPECT_NEAR(esdf.distanceWithGradient(outside, &gradient), esdf.cellDistance(corner), 1e-9);
  EXPECT_EQ(gradient, Vector3d::Zero());
}

TEST(EsdfMap, ACopyIsIndependentOfLaterUpdates) {
  OccupancyGrid grid(gridConfig());
  grid.setOccupied(Vector3d(0.05, 0.05, 0.05));
  EsdfMap esdf;
  esdf.update(grid);
  const EsdfMap copy = esdf;
  grid.setFree(Vector3d(0.05, 0.05, 0.05));
  grid.setOccupied(Vector3d(0.45, 0.05, 0.05));
  esdf.update(grid);
  EXPECT_NEAR(copy.distance(Vector3d(0.05, 0.05, 0.05)), 0.0, 1e-9);
  EXPECT_NEAR(esdf.distance(Vector3d(0.05, 0.05, 0.05)), 0.4, 1e-6);
}
