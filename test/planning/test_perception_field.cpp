#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "active_hpe/planning/perception_field.h"

using active_hpe::planning::PerceptionField;

namespace {

constexpr int kAzimuths = 24;
const std::vector<double> kElevations{0.0, 20.0 * M_PI / 180.0, 40.0 * M_PI / 180.0};

// Every cell poor (0.8) except one good cell (0.1).
std::vector<float> oneGoodCell(int column, int row) {
  std::vector<float> errors(kAzimuths * kElevations.size(), 0.8f);
  errors[row * kAzimuths + column] = 0.1f;
  return errors;
}

}  // namespace

TEST(PerceptionField, AGoodCellAtPlus90DegreesLiesCounterClockwiseFromTheDrone) {
  const Eigen::Vector3d subject(2.0, 3.0, 0.0);
  const double bearing = 30.0 * M_PI / 180.0;  // the drone that took the image sits 30 deg from +x
  PerceptionField field(kAzimuths, kElevations, oneGoodCell(6, 0), subject, bearing);
  const int best = field.cellsByError().front();
  EXPECT_EQ(field.azimuthColumn(best), 6);
  const Eigen::Vector3d view = field.viewpoint(best, 4.0);
  const double expected_yaw = bearing + M_PI / 2.0;
  EXPECT_NEAR((view - subject - 4.0 * Eigen::Vector3d(std::cos(expected_yaw), std::sin(expected_yaw), 0.0)).norm(), 0.0, 1e-9);
  // Scoring world positions: there the error is the good cell's, at the drone it is poor.
  EXPECT_NEAR(field.error(view), 0.1, 1e-6);
  const Eigen::Vector3d drone = subject + 4.0 * Eigen::Vector3d(std::cos(bearing), std::sin(bearing), 0.0);
  EXPECT_NEAR(field.error(drone), 0.8, 1e-6);
  // Clockwise by 90 deg is poor too.
  EXPECT_NEAR(field.error(subject + 4.0 * Eigen::Vector3d(std::cos(bearing - M_PI / 2), std::sin(bearing - M_PI / 2), 0.0)), 0.8, 1e-6);
  EXPECT_EQ(field.nearestColumn(expected_yaw + 2.0 * M_PI), 6);
}

TEST(PerceptionField, InterpolationWrapsAt360Degrees) {
  std::vector<float> errors(kAzimuths * kElevations.size(), 0.5f);
  errors[0] = 0.2f;             // column 0, row 0
  errors[kAzimuths - 1] = 0.6f; // column 23, row 0
  PerceptionField field(kAzimuths, kElevations, errors, Eigen::Vector3d::Zero(), 0.0);
  const double step = field.azimuthStep();
  EXPECT_NEAR(field.errorAt(-0.5 * step, 0.0), 0.4, 1e-6);
  EXPECT_NEAR(field.errorAt(2.0 * M_PI - 0.5 * step, 0.0), 0.4, 1e-6);
  EXPECT_NEAR(field.errorAt(-0.25 * step, 0.0), 0.3, 1e-6);
  EXPECT_NEAR(field.errorAt(4.0 * M_PI, 0.0), 0.2, 1e-6);
}

TEST(PerceptionField, ElevationIsClampedToTheGrid) {
  std::vector<float> errors(kAzimuths * kElevations.size());
  for (int row = 0; row < 3; ++row)
    for (int a = 0; a < kAzimuths; ++a) errors[row * kAzimuths + a] = 0.1f * (row + 1);
  PerceptionField field(kAzimuths, kElevations, errors, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR(field.errorAt(0.3, -0.5), 0.1, 1e-7);
  EXPECT_NEAR(field.errorAt(0.3, 10.0 * M_PI / 180.0), 0.15, 1e-7);
  EXPECT_NEAR(field.errorAt(0.3, 30.0 * M_PI / 180.0), 0.25, 1e-7);
  EXPECT_NEAR(field.errorAt(0.3, 80.0 * M_PI / 180.0), 0.3, 1e-7);
  double d_azimuth, d_elevation;
  field.errorAt(0.3, 80.0 * M_PI / 180.0, &d_azimuth, &d_elevation);
  EXPECT_EQ(d_elevation, 0.0);
}

TEST(PerceptionField, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<float> errors(kAzimuths * kElevations.size());
  for (float& e : errors) e = static_cast<float>(unit(rng));
  const Eigen::Vector3d subject(1.0, -2.0, 0.0);
  PerceptionField field(kAzimuths, kElevations, errors, subject, 0.7);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double yaw = 2.0 * M_PI * unit(rng), elevation = 0.7 * unit(rng), range = 2.0 + 4.0 * unit(rng);
    const Eigen::Vector3d x = subject + range * Eigen::Vector3d(std::cos(elevation) * std::cos(yaw),
                                                                std::cos(elevation) * std::sin(yaw), std::sin(elevation));
    Eigen::Vector3d gradient;
    field.error(x, &gradient);
    const double h = 1e-6;
    Eigen::Vector3d numeric;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d dx = Eigen::Vector3d::Zero();
      dx[a] = h;
      numeric[a] = (field.error(x + dx) - field.error(x - dx)) / (2 * h);
    }
    // Bilinear cells have kinks on their borders: a sample straddling one may differ, rarely.
    if ((numeric - gradient).norm() <= 1e-4 * (1.0 + gradient.norm())) ++checked;
  }
  EXPECT_GE(checked, 198);
}

TEST(PerceptionField, RejectsMalformedFields) {
  EXPECT_THROW(PerceptionField(kAzimuths, kElevations, std::vector<float>(10, 0.5f), Eigen::Vector3d::Zero(), 0.0),
               std::invalid_argument);
  EXPECT_THROW(PerceptionField(kAzimuths, {0.3, 0.1}, std::vector<float>(48, 0.5f), Eigen::Vector3d::Zero(), 0.0),
               std::invalid_argument);
  std::vector<float> with_nan(72, 0.5f);
  with_nan[3] = std::nanf("");
  EXPECT_THROW(PerceptionField(kAzimuths, kElevations, with_nan, Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
}

TEST(PerceptionField, ViewsOutsideTheDistanceBandCostMore) {
  const std::vector<float> errors(kAzimuths * kElevations.size(), 0.2f);
  active_hpe::planning::PerceptionFieldConfig config;
  config.min_distance = 3.0;
  config.max_distance = 5.0;
  PerceptionField field(kAzimuths, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0, config);
  EXPECT_NEAR(field.error(Eigen::Vector3d(4.0, 0.0, 1.0)), 0.2, 1e-6);
  EXPECT_NEAR(field.error(Eigen::Vector3d(2.0, 0.0, 1.0)), 0.2 + 1.0 / 9.0, 1e-6);
  EXPECT_NEAR(field.error(Eigen::Vector3d(0.0, 7.0, 1.0)), 0.2 + 0.16, 1e-6);
  // The gradient points away from the band: descending it comes back.
  Eigen::Vector3d gradient;
  field.error(Eigen::Vector3d(0.0, 7.0, 1.0), &gradient);
  EXPECT_GT(gradient.y(), 0.0);
  field.error(Eigen::Vector3d(2.0, 0.0, 1.0), &gradient);
  EXPECT_LT(gradient.x(), 0.0);
}

TEST(PerceptionField, ErrorAtAnOffsetIsTheErrorAtThatPoint) {
  std::vector<float> errors(24 * 3);
  for (size_t i = 0; i < errors.size(); ++i) errors[i] = static_cast<float>((i * 37 % 100) / 100.0);
  const Eigen::Vector3d centre(1.0, -2.0, 1.0);
  const PerceptionField field(24, kElevations, errors, centre, 0.7);
  for (double azimuth = -3.0; azimuth < 3.2; azimuth += 0.45)
    for (double dz : {-1.0, 0.0, 0.6, 2.5}) {
      const double horizontal = 4.2;
      const Eigen::Vector3d x = centre + Eigen::Vector3d(horizontal * std::cos(azimuth), horizontal * std::sin(azimuth), dz);
      Eigen::Vector3d unused;
      EXPECT_NEAR(field.errorAtOffset(azimuth, horizontal, dz), field.error(x, &unused), 1e-12) << azimuth << " " << dz;
    }
}
