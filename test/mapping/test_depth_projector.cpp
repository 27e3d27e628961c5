#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "active_hpe/mapping/depth_projector.h"

using active_hpe::PinholeCamera;
using active_hpe::mapping::DepthProjector;
using active_hpe::mapping::DepthProjectorConfig;
using active_hpe::mapping::ProjectedDepth;
using Eigen::Vector3d;

namespace {

// A camera at (1, 2, 1.5) looking along world +x (optical z), image x = world -y, image y = world -z.
Eigen::Isometry3d cameraLookingAlongX() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Vector3d(0, -1, 0);
  R.col(1) = Vector3d(0, 0, -1);
  R.col(2) = Vector3d(1, 0, 0);
  T.linear() = R;
  T.translation() = Vector3d(1.0, 2.0, 1.5);
  return T;
}

int sampledPixels(const PinholeCamera& camera, int skip) {
  return ((camera.width + skip - 1) / skip) * ((camera.height + skip - 1) / skip);
}

}  // namespace

TEST(DepthProjectorConfig, RejectsBadFieldsByName) {
  DepthProjectorConfig config;
  config.skip_pixel = 0;
  try {
    config.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("skip_pixel"), std::string::npos);
  }
  config = DepthProjectorConfig();
  config.max_range = 0.1;  // below min_range
  EXPECT_THROW(DepthProjector projector(config), std::invalid_argument);
}

TEST(PinholeCamera, RefusesWhatThePythonTwinRefuses) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(PinholeCamera().validate());
  auto refused = [](const PinholeCamera& camera, const std::string& name) {
    try {
      camera.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find("PinholeCamera." + name + " ") != std::string::npos;
    }
    return false;
  };
  PinholeCamera c;
  c.fx = inf;
  EXPECT_TRUE(refused(c, "fx"));
  c = PinholeCamera();
  c.fy = nan;
  EXPECT_TRUE(refused(c, "fy"));
  c = PinholeCamera();
  c.cx = nan;
  EXPECT_TRUE(refused(c, "cx"));
  c = PinholeCamera();
  c.cy = -inf;
  EXPECT_TRUE(refused(c, "cy"));
  c = PinholeCamera();
  c.width = 0;
  EXPECT_TRUE(refused(c, "width"));
}

TEST(DepthProjector, AFrontoParallelWallProjectsOntoItsPlane) {
  const PinholeCamera camera;
  const Eigen::Isometry3d T = cameraLookingAlongX();
  const DepthProjector projector;  // skip 2, max range 5 m: every pixel of a 2 m wall is in range
  for (const cv::Mat& depth : {cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0)),
                               cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(2000))}) {
    ProjectedDepth out;
    projector.project(depth, camera, T, &out);
    ASSERT_EQ(int(out.hits.size()), sampledPixels(camera, 2));
    EXPECT_TRUE(out.free_ray_ends.empty());
    for (const Vector3d& p : out.hits) ASSERT_NEAR(p.x(), 3.0, 1e-9);
    // Pixel (0, 0) is the top-left: to the camera's left (+y in world) and up (+z).
    const Vector3d first = out.hits.front();
    EXPECT_NEAR(first.y(), 2.0 + 2.0 * camera.cx / camera.fx, 1e-9);
    EXPECT_NEAR(first.z(), 1.5 + 2.0 * camera.cy / camera.fy, 1e-9);
    // Every hit projects back onto a sampled pixel.
    const Eigen::Isometry3d T_camera_world = T.inverse();
    for (size_t i = 0; i < out.hits.size(); i += 97) {
      const auto pixel = camera.project(T_camera_world * out.hits[i]);
      ASSERT_TRUE(pixel.has_value());
      EXPECT_NEAR(pixel->x(), std::round(pixel->x()), 1e-6);
      EXPECT_EQ(int(std::round(pixel->x())) % 2, 0);
      EXPECT_EQ(int(std::round(pixel->y())) % 2, 0);
    }
  }
}

namespace {

// A camera one pixel high, with the principal point in the middle of its row.
PinholeCamera rowCamera(int width) {
  PinholeCamera camera;
  camera.width = width;
  camera.height = 1;
  camera.cx = 0.5 * (width - 1);
  camera.cy = 0.0;
  return camera;
}

// One row: a return at 3 m, then 0, NaN, +Inf and a negative depth.
cv::Mat mixedRow() {
  cv::Mat depth(1, 5, CV_32FC1);
  depth.at<float>(0, 0) = 3.0f;
  depth.at<float>(0, 1) = 0.0f;
  depth.at<float>(0, 2) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(0, 3) = std::numeric_limits<float>::infinity();
  depth.at<float>(0, 4) = -1.0f;
  return depth;
}

}  // namespace

TEST(DepthProjector, ZeroAndInfinityAreNoReturnNanAndNegativeAreInvalid) {
  const PinholeCamera camera = rowCamera(5);
  const cv::Mat depth = mixedRow();
  DepthProjectorConfig config;
  config.skip_pixel = 1;
  ProjectedDepth out;
  DepthProjector(config).project(depth, camera, Eigen::Isometry3d::Identity(), &out);
  EXPECT_EQ(out.hits.size(), 1u);
  EXPECT_TRUE(out.free_ray_ends.empty());

  config.clear_no_return = true;
  DepthProjector(config).project(depth, camera, Eigen::Isometry3d::Identity(), &out);
  EXPECT_EQ(out.hits.size(), 1u);
  // The 0 and the +Inf pixel clear (the return is 1 of 3 valid pixels, above min_return_fraction);
  // the NaN and the negative one do not.
  ASSERT_EQ(out.free_ray_ends.size(), 2u);
  for (const Vector3d& p : out.free_ray_ends) EXPECT_NEAR(p.norm(), config.max_range, 1e-9);
  EXPECT_LT(out.free_ray_ends[0].x(), 0.0) << "pixel 1, left of the centre";
  EXPECT_GT(out.free_ray_ends[1].x(), 0.0) << "pixel 3, right of it";
}

TEST(DepthProjector, AFrameWithTooFewReturnsClearsNothing) {
  const PinholeCamera camera = rowCamera(10);
  cv::Mat depth(1, 10, CV_16UC1, cv::Scalar(0));  // a blind sensor: every pixel 0
  DepthProjectorConfig config;
  config.skip_pixel = 1;
  config.clear_no_return = true;
  ProjectedDepth out;
  DepthProjector(config).project(depth, camera, Eigen::Isometry3d::Identity(), &out);
  EXPECT_TRUE(out.free_ray_ends.empty());
  depth.at<std::uint16_t>(0, 0) = 3000;  // one return in ten: exactly the threshold
  DepthProjector(config).project(depth, camera, Eigen::Isometry3d::Identity(), &out);
  EXPECT_EQ(out.hits.size(), 1u);
  EXPECT_EQ(out.free_ray_ends.size(), 9u);
  config.min_return_fraction = 0.2;
  DepthProjector(config).project(depth, camera, Eigen::Isometry3d::Identity(), &out);
  EXPECT_TRUE(out.free_ray_ends.empty());
  config.min_return_fraction = 1.5;
  EXPECT_THROW(DepthProjector{config}, std::invalid_argument);
}

TEST(DepthProjector, RangeLimits) {
  const PinholeCamera camera = rowCamera(3);
  cv::Mat depth(1, 3, CV_32FC1);
  depth.at<float>(0, 0) = 0.1f;  // closer than min_range: dropped
  depth.at<float>(0, 1) = 3.0f;  // a hit (central pixel: range = depth)
  depth.at<float>(0, 2) = 9.0f;  // beyond max_range: free space up to max_range
  DepthProjectorConfig config;
  config.skip_pixel = 1;
  ProjectedDepth out;
  DepthProjector(config).project(depth, camera, Eigen::Isometry3d::Identity(), &out);
  ASSERT_EQ(out.hits.size(), 1u);
  EXPECT_NEAR((out.hits[0] - Vector3d(0, 0, 3)).norm(), 0.0, 1e-9);
  ASSERT_EQ(out.free_ray_ends.size(), 1u);
  EXPECT_NEAR(out.free_ray_ends[0].norm(), 5.0, 1e-9);
  EXPECT_NEAR(out.free_ray_ends[0].x() / out.free_ray_ends[0].z(), 1.0 / camera.fx, 1e-12);
}

TEST(DepthProjector, RejectsWrongEncodingAndSize) {
  const PinholeCamera camera;
  const DepthProjector projector;
  ProjectedDepth out;
  EXPECT_THROW(projector.project(cv::Mat(camera.height, camera.width, CV_8UC1, cv::Scalar(1)), camera,
                                 Eigen::Isometry3d::Identity(), &out),
               std::invalid_argument);
  EXPECT_THROW(projector.project(cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0)), camera, Eigen::Isometry3d::Identity(), &out),
               std::invalid_argument);
}
