#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/pesdf.h"

using active_hpe::mapping::EsdfMap;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;
using active_hpe::planning::mergePerceptionAndDistance;
using active_hpe::planning::PEsdf;
using active_hpe::planning::PEsdfConfig;
using active_hpe::planning::PerceptionField;
using active_hpe::planning::PoseCost;

namespace {

const std::vector<double> kElevations{0.0, 20.0 * M_PI / 180.0, 40.0 * M_PI / 180.0};

// A 10 x 10 x 4 m window at 0.2 m around the origin with one trunk-like column at (2, 0).
struct Scene {
  OccupancyGrid grid;
  EsdfMap esdf;
  Scene() : grid(config()) {
    grid.moveWindowTo(Eigen::Vector3d(0.0, 0.0, 1.5));
    for (double z = 0.1; z < 3.5; z += 0.2) grid.setOccupied(Eigen::Vector3d(2.1, 0.1, z));
    esdf.update(grid);
  }
  static OccupancyGridConfig config() {
    OccupancyGridConfig c;
    c.resolution = 0.2;
    c.window_size = Eigen::Vector3d(10.0, 10.0, 4.0);
    return c;
  }
};

PerceptionField randomField(std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<float> errors(24 * 3);
  for (float& e : errors) e = static_cast<float>(unit(*rng));
  return PerceptionField(24, kElevations, errors, Eigen::Vector3d(-1.0, 0.5, 0.0), 0.4);
}

Eigen::Vector3d numericGradient(const std::function<double(const Eigen::Vector3d&)>& f, const Eigen::Vector3d& x, double h) {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d dx = Eigen::Vector3d::Zero();
    dx[a] = h;
    g[a] = (f(x + dx) - f(x - dx)) / (2 * h);
  }
  return g;
}

}  // namespace

TEST(PEsdf, MergeIsRhoOnlyForAPerfectViewWithClearance) {
  PEsdfConfig config;
  config.lambda = 0.5;
  config.rho = 1.0;
  double d_error, d_distance;
  EXPECT_DOUBLE_EQ(mergePerceptionAndDistance(0.0, 3.0, config, &d_error, &d_distance), 1.0);
  EXPECT_DOUBLE_EQ(d_distance, 0.0);  // saturated: far obstacles do not matter
  EXPECT_DOUBLE_EQ(d_error, -0.5);
  EXPECT_DOUBLE_EQ(mergePerceptionAndDistance(1.0, 3.0, config, nullptr, nullptr), 0.5);
  EXPECT_DOUBLE_EQ(mergePerceptionAndDistance(0.0, 0.0, config, nullptr, nullptr), 0.5 + 0.25);
  EXPECT_LT(mergePerceptionAndDistance(0.0, -0.4, config, nullptr, nullptr),
            mergePerceptionAndDistance(0.0, 0.0, config, nullptr, nullptr));
}

TEST(PEsdf, MergeDerivativesMatchFiniteDifferences) {
  PEsdfConfig config;
  config.lambda = 0.3;
  config.rho = 0.8;
  for (double d : {-0.5, 0.1, 0.4, 0.79, 1.5}) {
    for (double e : {0.0, 0.3, 0.9}) {
      double d_error, d_distance;
      mergePerceptionAndDistance(e, d, config, &d_error, &d_distance);
      const double h = 1e-6;
      EXPECT_NEAR(d_distance, (mergePerceptionAndDistance(e, d + h, config, nullptr, nullptr) -
                               mergePerceptionAndDistance(e, d - h, config, nullptr, nullptr)) / (2 * h), 1e-6);
      EXPECT_NEAR(d_error, (mergePerceptionAndDistance(e + h, d, config, nullptr, nullptr) -
                            mergePerceptionAndDistance(e - h, d, config, nullptr, nullptr)) / (2 * h), 1e-6);
    }
  }
}

TEST(PEsdf, CellCentresHoldTheMergedValue) {
  Scene scene;
  std::mt19937 rng(3);
  const PerceptionField field = randomField(&rng);
  PEsdf pesdf;
  pesdf.rebuild(scene.esdf, field);
  const auto& box = pesdf.box();
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3i c(rng() % box.cells.x(), rng() % box.cells.y(), rng() % box.cells.z());
    const Eigen::Vector3d centre = box.cellCentre(c.x(), c.y(), c.z());
    const double expected = mergePerceptionAndDistance(field.error(centre), scene.esdf.cellDistance(box.origin + c),
                                                       pesdf.config(), nullptr, nullptr);
    EXPECT_NEAR(pesdf.value(centre), expected, 1e-5);
  }
}

TEST(PEsdf, GradientsOfPAndJposeMatchFiniteDifferences) {
  Scene scene;
  std::mt19937 rng(11);
  const PerceptionField field = randomField(&rng);
  PEsdf pesdf;
  pesdf.rebuild(scene.esdf, field);
  const PoseCost cost(pesdf);
  std::uniform_real_distribution<double> coord(-4.0, 4.0), height(0.5, 3.0);
  int agree_p = 0, agree_cost = 0, active = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector3d x(coord(rng), coord(rng), height(rng));
    Eigen::Vector3d gradient;
    pesdf.valueWithGradient(x, &gradient);
    const Eigen::Vector3d numeric = numericGradient([&](const Eigen::Vector3d& p) { return pesdf.value(p); }, x, 1e-6);
    agree_p += (numeric - gradient).norm() <= 1e-4 * (1.0 + gradient.norm());

    Eigen::Vector3d cost_gradient;
    active += cost.valueAndGradient(x, &cost_gradient) > 0.0;
    const Eigen::Vector3d cost_numeric =
        numericGradient([&](const Eigen::Vector3d& p) { return cost.valueAndGradient(p, nullptr); }, x, 1e-6);
    agree_cost += (cost_numeric - cost_gradient).norm() <= 1e-4 * (1.0 + cost_gradient.norm());
  }
  // Trilinear cells have kinks on their faces: a sample straddling one may differ, rarely.
  EXPECT_GE(agree_p, trials - 2);
  EXPECT_GE(agree_cost, trials - 2);
  EXPECT_GT(active, trials / 2);  // J_pose is active almost everywhere, not only near obstacles
}

TEST(PEsdf, JposeIsLowerAtTheGoodViewThanAtThePoorOne) {
  Scene scene;
  std::vector<float> errors(24 * 3, 0.9f);
  for (int row = 0; row < 3; ++row) errors[row * 24 + 12] = 0.05f;  // good from behind the camera
  const PerceptionField field(24, kElevations, errors, Eigen::Vector3d::Zero(), 0.0);
  PEsdf pesdf;
  pesdf.rebuild(scene.esdf, field);
  const PoseCost cost(pesdf);
  const Eigen::Vector3d good(-3.5, 0.1, 1.5), poor(0.1, 3.5, 1.5);
  EXPECT_LT(cost.valueAndGradient(good, nullptr), 0.2 * cost.valueAndGradient(poor, nullptr));
  // Descending J_pose next to the good view (azimuth 170 deg, between the poor 165 deg and the good
  // 180 deg columns) turns counter-clockwise around the subject, towards the good view.
  const double azimuth = 170.0 * M_PI / 180.0;
  const Eigen::Vector3d near_good(3.5 * std::cos(azimuth), 3.5 * std::sin(azimuth), 1.5);
  Eigen::Vector3d gradient;
  cost.valueAndGradient(near_good, &gradient);
  const Eigen::Vector3d counter_clockwise(-std::sin(azimuth), std::cos(azimuth), 0.0);
  EXPECT_GT(-gradient.dot(counter_clockwise), 0.5 * gradient.norm());
}

TEST(PEsdfConfig, RejectsNonsense) {
  PEsdfConfig config;
  config.lambda = 1.5;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = {};
  config.rho = 0.0;
  EXPECT_THROW(PEsdf{config}, std::invalid_argument);
}

TEST(PEsdf, IsComputedOnlyWithinTheFieldsReachOfALargeWindow) {
  OccupancyGridConfig config = Scene::config();
  config.window_size = Eigen::Vector3d(24.0, 24.0, 4.0);
  OccupancyGrid grid(config);
  grid.moveWindowTo(Eigen::Vector3d(0.0, 0.0, 1.5));
  EsdfMap esdf;
  esdf.update(grid);
  std::mt19937 rng(5);
  const PerceptionField field = randomField(&rng);  // centred at (-1, 0.5)
  PEsdf pesdf;
  pesdf.rebuild(esdf, field);
  const double reach = field.config().max_distance + pesdf.config().rho;
  const auto& box = pesdf.box();
  for (int a = 0; a < 2; ++a) {
    const double lo = box.origin[a] * box.resolution, hi = (box.origin[a] + box.cells[a]) * box.resolution;
    EXPECT_NEAR(lo, field.centre()[a] - reach, box.resolution) << "axis " << a;
    EXPECT_NEAR(hi, field.centre()[a] + reach, box.resolution) << "axis " << a;
  }
  EXPECT_EQ(box.cells.z(), esdf.windowCells().z());
  // Beyond the reach, the nearest computed value.
  const Eigen::Vector3d edge(field.centre().x() + reach - 0.5 * box.resolution, 0.5, 1.5);
  EXPECT_NEAR(pesdf.value(edge + Eigen::Vector3d(3.0, 0.0, 0.0)), pesdf.value(edge), 1e-9);
}

TEST(PEsdf, ComputesOnlyTheCellsItIsAskedForAndForgetsThemOnRebuild) {
  Scene scene;
  std::mt19937 rng(7);
  const PerceptionField field = randomField(&rng);
  PEsdf pesdf;
  pesdf.rebuild(scene.esdf, field);
  EXPECT_EQ(pesdf.computedCells(), 0);
  const Eigen::Vector3d p(1.23, -0.77, 1.41);
  const double first = pesdf.value(p);
  EXPECT_EQ(pesdf.computedCells(), 8);  // the trilinear corners
  EXPECT_EQ(pesdf.value(p), first);
  EXPECT_EQ(pesdf.computedCells(), 8);  // kept
  // A new field: the old values must not survive.
  std::vector<float> errors(24 * 3, 0.95f);
  const PerceptionField poor(24, kElevations, errors, field.centre(), 0.0);
  pesdf.rebuild(scene.esdf, poor);
  EXPECT_EQ(pesdf.computedCells(), 0);
  const double expected = mergePerceptionAndDistance(poor.error(pesdf.box().cellCentre(0, 0, 0)),
                                                     scene.esdf.cellDistance(pesdf.box().origin), pesdf.config(),
                                                     nullptr, nullptr);
  EXPECT_NEAR(pesdf.value(pesdf.box().cellCentre(0, 0, 0)), expected, 1e-5);
  EXPECT_LT(pesdf.value(p), first + 1e-9);  // a worse view everywhere: Xi is lower
}
