#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "active_hpe/sim/forest_world.h"
#include "active_hpe/sim/seeded_uniform.h"

using active_hpe::PinholeCamera;
using active_hpe::sim::Canopy;
using active_hpe::sim::ForestConfig;
using active_hpe::sim::ForestWorld;
using active_hpe::sim::SeededUniform;
using active_hpe::sim::Trunk;

namespace {

ForestConfig smallForestWithCanopies(uint32_t seed) {
  ForestConfig config;
  config.size_x = 16.0;
  config.size_y = 12.0;
  config.trunks_per_square_metre = 0.25;
  config.canopy_probability = 0.5;
  config.seed = seed;
  return config;
}

double bruteForceDistance(const ForestWorld& world, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Trunk& t : world.trunks()) best = std::min(best, active_hpe::sim::signedDistance(t, p));
  for (const Canopy& c : world.canopies()) best = std::min(best, active_hpe::sim::signedDistance(c, p));
  return best;
}

std::optional<double> bruteForceRaycast(const ForestWorld& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                        double max_range) {
  std::optional<double> best;
  auto keep = [&](std::optional<double> t) {
    if (t && *t <= max_range && (!best || *t < *best)) best = t;
  };
  if (d.z() < 0.0) keep(-o.z() / d.z());
  for (const Trunk& t : world.trunks()) keep(active_hpe::sim::intersectRay(t, o, d, max_range));
  for (const Canopy& c : world.canopies()) keep(active_hpe::sim::intersectRay(c, o, d, max_range));
  return best;
}

// Optical frame looking along world +x: optical z = +x, optical x (right) = -y, optical y (down) = -z.
Eigen::Isometry3d cameraLookingAlongX(const Eigen::Vector3d& position) {
  Eigen::Matrix3d rotation;
  rotation.col(0) = -Eigen::Vector3d::UnitY();
  rotation.col(1) = -Eigen::Vector3d::UnitZ();
  rotation.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = position;
  return pose;
}

}  // namespace

TEST(SeededUniform, SameSeedSameSequenceInUnitInterval) {
  SeededUniform a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.uniform01();
    EXPECT_EQ(x, b.uniform01());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    differs |= x != c.uniform01();
  }
  EXPECT_TRUE(differs);
}

TEST(SeededUniform, FirstValueIsFixedByTheStandardEngine) {
  // mt19937 seeded with 5489 (its default) yields 3499211612 then 581869302 (the standard's sequence).
  SeededUniform random(5489);
  const double expected = static_cast<double>(((3499211612ULL >> 5) << 26) | (581869302ULL >> 6)) / 9007199254740992.0;
  EXPECT_EQ(random.uniform01(), expected);
}

TEST(ForestConfig, ValidateNamesTheBadField) {
  ForestConfig config;
  EXPECT_NO_THROW(config.validate());
  config.max_radius = 0.1;  // below min_radius
  try {
    config.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_radius"), std::string::npos) << e.what();
  }
  config = ForestConfig{};
  config.size_y = std::nan("");
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = ForestConfig{};
  config.canopy_probability = 1.5;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(ForestWorld, SameSeedGivesSameForestAndOtherSeedsDiffer) {
  const ForestWorld a = ForestWorld::generate(smallForestWithCanopies(3));
  const ForestWorld b = ForestWorld::generate(smallForestWithCanopies(3));
  const ForestWorld c = ForestWorld::generate(smallForestWithCanopies(4));
  ASSERT_EQ(a.trunks().size(), b.trunks().size());
  ASSERT_EQ(a.canopies().size(), b.canopies().size());
  for (size_t i = 0; i < a.trunks().size(); ++i) {
    EXPECT_EQ(a.trunks()[i].center, b.trunks()[i].center);
    EXPECT_EQ(a.trunks()[i].radius, b.trunks()[i].radius);
    EXPECT_EQ(a.trunks()[i].height, b.trunks()[i].height);
  }
  ASSERT_FALSE(c.trunks().empty());
  EXPECT_NE(a.trunks()[0].center, c.trunks()[0].center);
}

TEST(ForestWorld, GeneratedTrunksRespectBoundsClearingGapAndDensity) {
  ForestConfig config;  // defaults: 30 x 30 m, 1/6 trunk per m^2 -> 150 trunks
  config.seed = 11;
  const ForestWorld world = ForestWorld::generate(config);
  EXPECT_EQ(world.trunks().size(), 150u);
  EXPECT_TRUE(world.canopies().empty());
  for (size_t i = 0; i < world.trunks().size(); ++i) {
    const Trunk& t = world.trunks()[i];
    EXPECT_LE(std::abs(t.center.x()), 15.0);
    EXPECT_LE(std::abs(t.center.y()), 15.0);
    EXPECT_GE(t.radius, config.min_radius);
    EXPECT_LT(t.radius, config.max_radius);
    EXPECT_GE(t.height, config.min_height);
    EXPECT_LT(t.height, config.max_height);
    EXPECT_GE(t.center.norm() - t.radius, config.clearing_radius);
    for (size_t j = 0; j < i; ++j) {
      const Trunk& u = world.trunks()[j];
      EXPECT_GE((t.center - u.center).norm() - t.radius - u.radius, config.min_trunk_gap);
    }
  }
  EXPECT_GE(world.distanceToObstacles(Eigen::Vector3d(0, 0, 1)), config.clearing_radius);
}

TEST(ForestWorld, CanopiesStayOutOfTheClearing) {
  const ForestWorld world = ForestWorld::generate(smallForestWithCanopies(5));
  ASSERT_FALSE(world.canopies().empty());
  for (const Canopy& c : world.canopies()) EXPECT_GE(c.center.head<2>().norm() - c.radius, 2.0 - 1e-12);
}

TEST(ForestWorld, SignedDistanceOfHandMadeCases) {
  const Trunk trunk{Eigen::Vector2d(1.0, 2.0), 0.5, 4.0};
  EXPECT_NEAR(active_hpe::sim::signedDistance(trunk, {2.5, 2.0, 2.0}), 1.0, 1e-12);   // beside the wall
  EXPECT_NEAR(active_hpe::sim::signedDistance(trunk, {1.0, 2.0, 6.0}), 2.0, 1e-12);   // above the cap
  EXPECT_NEAR(active_hpe::sim::signedDistance(trunk, {1.0, 2.0, 3.9}), -0.1, 1e-12);  // inside, near the top
  EXPECT_NEAR(active_hpe::sim::signedDistance(trunk, {1.0, 2.3, 2.0}), -0.2, 1e-12);  // inside, near the wall
  EXPECT_NEAR(active_hpe::sim::signedDistance(trunk, {4.5, 2.0, 8.0}), 5.0, 1e-12);   // off the rim: 3-4-5
  const ForestWorld world({trunk});
  EXPECT_NEAR(world.distanceToObstacles({2.5, 2.0, 2.0}), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(ForestWorld({}).distanceToObstacles({0, 0, 0})));
}

TEST(ForestWorld, DistanceMatchesBruteForceEverywhere) {
  const ForestWorld world = ForestWorld::generate(smallForestWithCanopies(1));
  std::mt19937 engine(42);
  std::uniform_real_distribution<double> xy(-14.0, 14.0), z(-1.0, 10.0);
  for (int i = 0; i < 3000; ++i) {  // inside the forest and well outside it
    const Eigen::Vector3d p(xy(engine), xy(engine), z(engine));
    ASSERT_NEAR(world.distanceToObstacles(p), bruteForceDistance(world, p), 1e-9) << p.transpose();
  }
}

TEST(ForestWorld, RaycastOfHandMadeCases) {
  const ForestWorld world({Trunk{Eigen::Vector2d(5.0, 0.0), 0.5, 3.0}}, {Canopy{Eigen::Vector3d(5.0, 0.0, 3.0), 1.0}});
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  EXPECT_NEAR(*world.raycast(origin, Eigen::Vector3d::UnitX(), 20.0), 4.5, 1e-12);  // the trunk's wall
  EXPECT_FALSE(world.raycast(origin, Eigen::Vector3d::UnitX(), 4.4));              // out of range
  EXPECT_NEAR(*world.raycast({0.0, 0.0, 3.0}, Eigen::Vector3d::UnitX(), 20.0), 4.0, 1e-12);  // the canopy
  EXPECT_NEAR(*world.raycast(origin, -Eigen::Vector3d::UnitZ(), 20.0), 1.0, 1e-12);          // the ground
  EXPECT_FALSE(world.raycast(origin, Eigen::Vector3d::UnitZ(), 20.0));                       // the sky
  EXPECT_NEAR(*world.raycast({5.0, 0.0, 10.0}, -Eigen::Vector3d::UnitZ(), 20.0), 6.0, 1e-12);  // canopy top
  const ForestWorld bare({Trunk{Eigen::Vector2d(5.0, 0.0), 0.5, 3.0}});
  EXPECT_NEAR(*bare.raycast({5.2, 0.0, 10.0}, -Eigen::Vector3d::UnitZ(), 20.0), 7.0, 1e-12);  // trunk top cap
  EXPECT_EQ(*bare.raycast({5.2, 0.0, 1.0}, Eigen::Vector3d::UnitX(), 20.0), 0.0);             // inside
}

TEST(ForestWorld, RaycastMatchesBruteForce) {
  const ForestWorld world = ForestWorld::generate(smallForestWithCanopies(2));
  std::mt19937 engine(7);
  std::uniform_real_distribution<double> xy(-12.0, 12.0), z(0.1, 12.0), n(-1.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d o(xy(engine), xy(engine), z(engine));
    const Eigen::Vector3d d = Eigen::Vector3d(n(engine), n(engine), 0.5 * n(engine)).normalized();
    const auto fast = world.raycast(o, d, 15.0);
    const auto slow = bruteForceRaycast(world, o, d, 15.0);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << o.transpose() << " / " << d.transpose();
    if (fast) {
      ASSERT_NEAR(*fast, *slow, 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 1000);  // the cross-check saw many hits, not only misses
}

TEST(ForestWorld, RenderedDepthOfAKnownCylinderIsAnalytic) {
  const double radius = 0.5, distance = 5.0, camera_height = 1.0;
  const ForestWorld world({Trunk{Eigen::Vector2d(distance, 0.0), radius, 8.0}});
  PinholeCamera camera;
  const cv::Mat depth = world.renderDepth(camera, cameraLookingAlongX({0.0, 0.0, camera_height}), 20.0);
  ASSERT_EQ(depth.type(), CV_32FC1);
  ASSERT_EQ(depth.rows, camera.height);
  ASSERT_EQ(depth.cols, camera.width);
  // Row of the optical centre (horizontal rays): the wall at lateral offset x in the optical frame has
  // depth d = distance - sqrt(r^2 - y_world^2), where y_world = x_optical = d * (u - cx) / fx.
  const int v = 239;  // cy = 239.5: this row looks 0.0013 rad up, so the trunk still fills it
  for (int u = 300; u <= 340; u += 4) {
    const double slope = (u - camera.cx) / camera.fx;
    // Solve (d - distance)^2 + (d * slope)^2 = r^2 for the nearer root d.
    const double a = 1.0 + slope * slope, b = -2.0 * distance, c = distance * distance - radius * radius;
    const double expected = (-b - std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
    EXPECT_NEAR(depth.at<float>(v, u), expected, 1e-4) << "u = " << u;
  }
  // The ground seen at the bottom row: depth = height * fy / (v - cy).
  EXPECT_NEAR(depth.at<float>(479, 10), camera_height * camera.fy / (479 - camera.cy), 1e-4);
  // Sky beside the trunk: no return.
  EXPECT_EQ(depth.at<float>(0, 0), 0.0f);
  // Depth beyond max_range is dropped.
  const cv::Mat short_range = world.renderDepth(camera, cameraLookingAlongX({0.0, 0.0, camera_height}), 4.0);
  EXPECT_EQ(short_range.at<float>(v, 320), 0.0f);
}

TEST(ForestWorld, RenderedDepthMatchesPerPixelRaycasts) {
  const ForestWorld world = ForestWorld::generate(smallForestWithCanopies(6));
  PinholeCamera camera;
  camera.width = 160;
  camera.height = 120;
  camera.fx = camera.fy = 100.0;
  camera.cx = 79.5;
  camera.cy = 59.5;
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> xy(-6.0, 6.0), z(0.3, 9.0), angle(-M_PI, M_PI), tilt(-0.8, 0.8);
  int returns = 0;
  for (int pose = 0; pose < 12; ++pose) {
    Eigen::Isometry3d T = cameraLookingAlongX({xy(engine), xy(engine), z(engine)});
    T.linear() = (Eigen::AngleAxisd(angle(engine), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(tilt(engine), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.3 * tilt(engine), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix() * T.linear();
    const cv::Mat depth = world.renderDepth(camera, T, 12.0);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const Eigen::Vector3d ray = camera.rayThroughPixel(u, v);
        const auto t = world.raycast(T.translation(), T.linear() * ray.normalized(), 12.0 * ray.norm());
        const float expected = t ? static_cast<float>(*t / ray.norm()) : 0.0f;
        ASSERT_NEAR(depth.at<float>(v, u), expected, 1e-5) << "pose " << pose << " pixel " << u << ", " << v;
        returns += expected > 0.0f;
      }
    }
  }
  EXPECT_GT(returns, 12 * 160 * 120 / 4);  // the poses saw obstacles and ground, not only sky
}
