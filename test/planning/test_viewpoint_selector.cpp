#include <gtest/gtest.h>

#include <cmath>

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/viewpoint_selector.h"

using active_hpe::mapping::EsdfMap;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;
using active_hpe::planning::PerceptionField;
using active_hpe::planning::ViewpointSelector;
using active_hpe::planning::ViewpointSelectorConfig;
using active_hpe::planning::ViewpointStatus;

namespace {

const std::vector<double> kElevations{0.0, 20.0 * M_PI / 180.0, 40.0 * M_PI / 180.0};
constexpr int kBestColumn = 6, kSecondColumn = 18;  // +90 deg and -90 deg from the camera

// The subject at the origin, seen by a camera on +x (bearing 0): best view at +90 deg (+y), second
// best at -90 deg (-y), everything else poor.
PerceptionField field(float best = 0.1f, float second = 0.15f) {
  std::vector<float> errors(24 * 3, 0.7f);
  errors[kBestColumn] = best;
  errors[kSecondColumn] = second;
  return PerceptionField(24, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);  // the pelvis of a subject at the origin
}

struct World {
  OccupancyGrid grid;
  EsdfMap esdf;
  World() : grid(config()) { grid.moveWindowTo(Eigen::Vector3d(0.0, 0.0, 1.5)); }
  static OccupancyGridConfig config() {
    OccupancyGridConfig c;
    c.resolution = 0.1;
    c.window_size = Eigen::Vector3d(12.0, 12.0, 4.0);
    return c;
  }
  // A wall across the line of sight of the +y view, 2 m from the subject.
  void addWall() {
    for (double x = -1.0; x <= 1.0; x += 0.05)
      for (double z = 0.05; z < 3.0; z += 0.05) grid.setOccupied(Eigen::Vector3d(x, 2.0, z));
    esdf.update(grid);
  }
  void removeWall() {
    for (double x = -1.0; x <= 1.0; x += 0.05)
      for (double z = 0.05; z < 3.0; z += 0.05) grid.setFree(Eigen::Vector3d(x, 2.0, z));
    esdf.update(grid);
  }
};

}  // namespace

TEST(ViewpointSelector, TakesTheBestViewAtThePreferredDistance) {
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  const auto decision = selector.select(field(), world.grid, world.esdf);
  ASSERT_TRUE(decision.chosen);
  EXPECT_EQ(decision.chosen->cell, kBestColumn);
  EXPECT_EQ(decision.rank, 0);
  EXPECT_NEAR(decision.chosen->position.x(), 0.0, 1e-9);
  EXPECT_NEAR(decision.chosen->position.y(), ViewpointSelectorConfig{}.preferred_distance, 1e-9);
  ASSERT_TRUE(decision.second_best);
  EXPECT_EQ(decision.second_best->cell, kSecondColumn);
}

TEST(ViewpointSelector, MovesToTheSecondBestWhenAWallOccludesTheBestAndBack) {
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  ASSERT_EQ(selector.select(field(), world.grid, world.esdf).chosen->cell, kBestColumn);

  world.addWall();
  auto decision = selector.select(field(), world.grid, world.esdf);
  ASSERT_TRUE(decision.chosen);
  EXPECT_EQ(decision.chosen->cell, kSecondColumn);
  EXPECT_EQ(decision.candidates.front().status, ViewpointStatus::kOccluded);
  EXPECT_NE(decision.reason.find("occluded"), std::string::npos) << decision.reason;

  world.removeWall();
  decision = selector.select(field(), world.grid, world.esdf);
  ASSERT_TRUE(decision.chosen);
  // The gain (0.05) is not above the hysteresis (0.05), but a fallback returns to the best view.
  EXPECT_EQ(decision.chosen->cell, kBestColumn) << decision.reason;
}

TEST(ViewpointSelector, HysteresisKeepsTheViewUnlessAnotherIsClearlyBetter) {
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  ASSERT_EQ(selector.select(field(0.10f, 0.15f), world.grid, world.esdf).chosen->cell, kBestColumn);
  // The other view becomes slightly better: keep.
  auto decision = selector.select(field(0.10f, 0.08f), world.grid, world.esdf);
  EXPECT_EQ(decision.chosen->cell, kBestColumn) << decision.reason;
  EXPECT_NE(decision.reason.find("hysteresis"), std::string::npos);
  // Clearly better, even half round the subject: switch.
  decision = selector.select(field(0.20f, 0.02f), world.grid, world.esdf);
  EXPECT_EQ(decision.chosen->cell, kSecondColumn) << decision.reason;
}

TEST(ViewpointSelector, AViewFarRoundTheSubjectMustBeBetterByMore) {
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;  // switch_gain 0.05, switch_gain_per_radian 0.02
  auto withView = [](int column, float error) {
    std::vector<float> errors(24 * 3, 0.7f);
    errors[kBestColumn] = 0.10f;
    errors[column] = error;
    return PerceptionField(24, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  };
  ASSERT_EQ(selector.select(withView(kSecondColumn, 0.3f), world.grid, world.esdf).chosen->cell, kBestColumn);
  // 0.08 better at the mirror view (pi round: 0.05 + 0.063 needed): kept.
  auto decision = selector.select(withView(kSecondColumn, 0.02f), world.grid, world.esdf);
  EXPECT_EQ(decision.chosen->cell, kBestColumn) << decision.reason;
  EXPECT_NE(decision.reason.find("hysteresis"), std::string::npos);
  // As much better 30 deg round (0.05 + 0.010 needed): taken.
  decision = selector.select(withView(kBestColumn + 2, 0.02f), world.grid, world.esdf);
  EXPECT_EQ(decision.chosen->cell, kBestColumn + 2) << decision.reason;
  EXPECT_NE(decision.reason.find("clearly better"), std::string::npos);
}

TEST(ViewpointSelector, AForcedSwitchTakesAValidViewAsideRatherThanTheMirrorView) {
  // The kept view (+y) becomes occluded. The mirror view (-y) is a little better than the views
  // beside the kept one, 60 deg round (which the wall across +y does not block): the drone moves aside.
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  std::vector<float> errors(24 * 3, 0.7f);
  errors[kBestColumn] = 0.10f;
  errors[kSecondColumn] = 0.12f;
  errors[kBestColumn - 4] = errors[kBestColumn + 4] = 0.13f;
  const PerceptionField f(24, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  ASSERT_EQ(selector.select(f, world.grid, world.esdf).chosen->cell, kBestColumn);
  world.addWall();
  const auto decision = selector.select(f, world.grid, world.esdf);
  ASSERT_TRUE(decision.chosen);
  EXPECT_TRUE(decision.chosen->cell == kBestColumn - 4 || decision.chosen->cell == kBestColumn + 4)
      << decision.chosen->cell << ": " << decision.reason;
  EXPECT_NE(decision.reason.find("occluded"), std::string::npos) << decision.reason;
}

TEST(ViewpointSelector, AViewOutOfReachAboveDoesNotUndoTheHysteresis) {
  // The best cells of the field are at 40 deg, above max_height: out of reach for good. The view
  // taken instead (20 deg, +y) is kept while another becomes only slightly better.
  World world;
  world.esdf.update(world.grid);
  ViewpointSelectorConfig config;
  config.max_height = 3.0;  // the 40 deg row is at 1 + 4 sin(40 deg) = 3.6 m
  ViewpointSelector selector(config);
  auto withHighBest = [](float plus_y, float minus_y) {
    std::vector<float> errors(24 * 3, 0.7f);
    for (int a = 0; a < 24; ++a) errors[2 * 24 + a] = 0.01f;  // every 40 deg cell: best, out of reach
    errors[24 + kBestColumn] = plus_y;
    errors[24 + kSecondColumn] = minus_y;
    return PerceptionField(24, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  };
  auto decision = selector.select(withHighBest(0.10f, 0.12f), world.grid, world.esdf);
  ASSERT_TRUE(decision.chosen);
  EXPECT_EQ(decision.candidates.front().status, ViewpointStatus::kUnreachable);
  EXPECT_EQ(decision.chosen->cell, 24 + kBestColumn);
  decision = selector.select(withHighBest(0.10f, 0.08f), world.grid, world.esdf);
  EXPECT_EQ(decision.chosen->cell, 24 + kBestColumn) << decision.reason;
  EXPECT_NE(decision.reason.find("hysteresis"), std::string::npos);
}

TEST(ViewpointSelector, TheChoiceIsKeptInWorldTermsWhenTheCameraMoves) {
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  const auto first = selector.select(field(0.10f, 0.12f), world.grid, world.esdf);
  ASSERT_EQ(first.chosen->cell, kBestColumn);  // world +y
  // The camera moved a quarter turn counter-clockwise (bearing 90 deg): world +y is now column 0.
  std::vector<float> errors(24 * 3, 0.7f);
  errors[0] = 0.10f;   // world +y
  errors[12] = 0.09f;  // world -y, slightly better
  const PerceptionField turned(24, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), M_PI / 2);
  const auto second = selector.select(turned, world.grid, world.esdf);
  EXPECT_EQ(second.chosen->cell, 0) << second.reason;
  EXPECT_NEAR(second.chosen->position.y(), first.chosen->position.y(), 1e-9);
}

TEST(ViewpointSelector, AKeptViewDoesNotMoveWithTheCamera) {
  // Every field says "best at +90 deg from me" in a broad valley: as the camera's bearing turns in
  // steps of 5 deg (a third of a column), the kept view must stay at world +90 deg (+y) instead of
  // being re-placed on the nearest cell of each field and carried along.
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  Eigen::Vector3d first_position = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 10; ++k) {
    const double bearing = k * 5.0 * M_PI / 180.0;
    std::vector<float> errors(24 * 3, 0.7f);
    for (int a = 0; a < 24; ++a) errors[a] = 0.1f + 0.002f * std::abs(a - kBestColumn);
    const auto decision =
        selector.select(PerceptionField(24, kElevations, errors, Eigen::Vector3d(0.0, 0.0, 1.0), bearing), world.grid,
                        world.esdf);
    ASSERT_TRUE(decision.chosen);
    if (k == 0) first_position = decision.chosen->position;
    EXPECT_LT((decision.chosen->position - first_position).norm(), 1e-9) << "step " << k << ": " << decision.reason;
  }
  EXPECT_NEAR(first_position.y(), 4.0, 1e-9);
}

TEST(ViewpointSelector, RejectsViewpointsInCollisionOrOutOfReach) {
  World world;
  for (double x = -0.3; x <= 0.3; x += 0.05)
    for (double z = 0.05; z < 3.0; z += 0.05)
      world.grid.setOccupied(Eigen::Vector3d(x, 4.0, z));  // a trunk exactly at the best viewpoint
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  const auto decision = selector.select(field(), world.grid, world.esdf);
  EXPECT_EQ(decision.candidates.front().status, ViewpointStatus::kInCollision);
  EXPECT_EQ(decision.chosen->cell, kSecondColumn);

  ViewpointSelectorConfig far;
  far.preferred_distance = 20.0;  // outside the map window
  ViewpointSelector far_selector(far);
  const auto none = far_selector.select(field(), world.grid, world.esdf);
  EXPECT_FALSE(none.chosen);
  EXPECT_EQ(none.candidates.front().status, ViewpointStatus::kUnreachable);
  EXPECT_NE(none.reason.find("no valid viewpoint"), std::string::npos);
}

TEST(ViewpointSelector, TheKeptViewTurnsWithTheSubject) {
  // Chosen at +y while the subject faces +x (90 deg to their left); they turn round to face -x: the
  // kept view is still on their left, now at -y, although the field says -y only slightly better.
  World world;
  world.esdf.update(world.grid);
  ViewpointSelector selector;
  const auto first = selector.select(field(0.10f, 0.12f), world.grid, world.esdf, 0.0);
  ASSERT_EQ(first.chosen->cell, kBestColumn);
  const auto turned = selector.select(field(0.10f, 0.09f), world.grid, world.esdf, M_PI);
  ASSERT_TRUE(turned.chosen);
  EXPECT_EQ(turned.chosen->cell, kSecondColumn) << turned.reason;
  EXPECT_NEAR(turned.chosen->position.y(), -first.chosen->position.y(), 1e-9);
  EXPECT_NE(turned.reason.find("keeping"), std::string::npos) << turned.reason;
}
