#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>

#include "active_hpe/planning/observed_space.h"

using namespace active_hpe::planning;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;

namespace {

// A 10 x 10 x 4 m window at 0.2 m around (0, 0, 1.5), all unknown except a box of observed free
// space x in [x_from, x_to], |y| <= half_width, |z - 1.5| <= half_width, but for the cell of `hole`.
OccupancyGrid gridWithObservedBox(double x_from, double x_to, double half_width,
                                  std::optional<Eigen::Vector3d> hole = std::nullopt) {
  OccupancyGridConfig config;
  config.resolution = 0.2;
  config.window_size = Eigen::Vector3d(10.0, 10.0, 4.0);
  OccupancyGrid grid(config);
  grid.moveWindowTo(Eigen::Vector3d(0.0, 0.0, 1.5));
  for (double x = x_from + 0.1; x < x_to; x += 0.2)
    for (double y = -half_width + 0.1; y < half_width; y += 0.2)
      for (double z = 1.5 - half_width + 0.1; z < 1.5 + half_width; z += 0.2) {
        const Eigen::Vector3d p(x, y, z);
        if (!hole || grid.globalIndex(p) != grid.globalIndex(*hole)) grid.setFree(p);
      }
  return grid;
}

// A straight path from (0, 0, 1.5) along +x.
UniformBspline lineAlongX(double length) {
  Eigen::MatrixXd points(3, 7);
  for (int k = 0; k < 7; ++k) points.col(k) = Eigen::Vector3d(length * (k - 1) / 4.0, 0.0, 1.5);
  return UniformBspline(points, 3, 0.5);  // from x = 0 to x = length
}

ObservedSpaceConfig enabled() {
  ObservedSpaceConfig config;
  config.enabled = true;
  return config;
}

}  // namespace

TEST(ObservedSpace, APathIsObservedUntilItsTubeLeavesTheObservedBox) {
  const OccupancyGrid grid = gridWithObservedBox(-0.2, 3.0, 0.6);
  const SampledPath path = samplePath(lineAlongX(6.0), 0.05);
  const auto first = firstUnobservedArcLength(path, grid, enabled());
  ASSERT_TRUE(first);
  // The disc at x leaves the box once x passes 3.0 (cells end there).
  EXPECT_GT(*first, 2.95);
  EXPECT_LT(*first, 3.1);
  EXPECT_FALSE(firstUnobservedArcLength(samplePath(lineAlongX(2.8), 0.05), grid, enabled()));
}

TEST(ObservedSpace, ATunnelNarrowerThanTheBodyIsNotEnough) {
  // Observed only 0.2 m to each side, the body needs 0.3 m.
  const OccupancyGrid grid = gridWithObservedBox(-0.2, 3.0, 0.2);
  const auto first = firstUnobservedArcLength(samplePath(lineAlongX(6.0), 0.05), grid, enabled());
  ASSERT_TRUE(first);
  EXPECT_LT(*first, 0.15);  // only the start's own neighbourhood is exempt
}

TEST(ObservedSpace, SpaceBehindAndBesideTheStartIsExempt) {
  // Nothing observed behind the start (x < 0): the camera never looks there.
  const OccupancyGrid grid = gridWithObservedBox(0.0, 3.0, 0.6);
  EXPECT_TRUE(isObserved(grid, {0.0, 0.0, 1.5}, Eigen::Vector3d::UnitX(), {0.0, 0.0, 1.5}, enabled()));
  EXPECT_FALSE(isObserved(grid, {-0.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), {0.0, 0.0, 1.5}, enabled()));
  const auto first = firstUnobservedArcLength(samplePath(lineAlongX(6.0), 0.05), grid, enabled());
  ASSERT_TRUE(first);
  EXPECT_GT(*first, 2.95);
}

TEST(ObservedSpace, OccupiedCellsCountAsObservedUnknownOnesInTheTubeDoNot) {
  const Eigen::Vector3d start(0.0, 0.0, 1.5), beside(1.5, 0.25, 1.5);
  OccupancyGrid grid = gridWithObservedBox(-0.2, 3.0, 0.6);
  grid.setOccupied(beside);  // known: keeping away from it is the ESDF's job
  EXPECT_TRUE(isObserved(grid, {1.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled()));
  // The same cell never observed, 0.25 m beside the path: inside the body's tube.
  const OccupancyGrid holed = gridWithObservedBox(-0.2, 3.0, 0.6, beside);
  EXPECT_FALSE(isObserved(holed, {1.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled()));
  EXPECT_TRUE(isObserved(holed, {1.0, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled()));
  // One return there, not yet enough for the map to call it occupied: not free either.
  OccupancyGrid glimpsed = gridWithObservedBox(-0.2, 3.0, 0.6, beside);
  glimpsed.integrate(Eigen::Vector3d(1.5, 0.25, 2.5), {beside});
  ASSERT_FALSE(glimpsed.isUnknown(beside));
  ASSERT_FALSE(glimpsed.isOccupied(beside));
  EXPECT_FALSE(isObserved(glimpsed, {1.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled()));
}

TEST(ObservedSpace, TheCoarseTestChecksOnlyTheCentreLineAndTheEdges) {
  const Eigen::Vector3d start(0.0, 0.0, 1.5);
  const OccupancyGrid holed = gridWithObservedBox(-0.2, 3.0, 0.6, Eigen::Vector3d(1.5, -0.1, 1.5));
  EXPECT_FALSE(isObserved(holed, {1.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled()));
  EXPECT_TRUE(isObserved(holed, {1.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled(), /*coarse=*/true));
  const OccupancyGrid edge = gridWithObservedBox(-0.2, 3.0, 0.6, Eigen::Vector3d(1.5, 0.3, 1.5));
  EXPECT_FALSE(isObserved(edge, {1.5, 0.0, 1.5}, Eigen::Vector3d::UnitX(), start, enabled(), /*coarse=*/true));
}

TEST(ObservedSpace, ATrajectoryBeingFlownIsCheckedFromWhereItIsNow) {
  const OccupancyGrid grid = gridWithObservedBox(-0.2, 3.0, 0.6);
  const UniformBspline short_line = lineAlongX(2.8), long_line = lineAlongX(6.0);
  EXPECT_TRUE(remainsObserved(short_line, 0.0, grid, enabled(), 0.05));
  EXPECT_FALSE(remainsObserved(long_line, 0.0, grid, enabled(), 0.05));
  // Beyond the box the rest of the line is not observed, from wherever it is checked.
  EXPECT_FALSE(remainsObserved(long_line, 0.5 * long_line.duration(), grid, enabled(), 0.05));
}

TEST(ObservedSpace, ValidatesItsConfig) {
  ObservedSpaceConfig bad;
  bad.body_radius = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = ObservedSpaceConfig();
  bad.stop_margin = -0.1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}
