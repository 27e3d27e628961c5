// libFuzzer target: the mapping nodelet's path for one depth image, from bytes: a camera (size and
// intrinsics that pass PinholeCamera::validate(), as the nodelet requires of camera_info), an image
// of any OpenCV type and any size (the encodings cv_bridge can hand over, and ones it should not), a
// camera pose (a rotation and any finite translation, as the nodelet accepts), then depth projection,
// the window move, raycasting and the ESDF, and queries of the map around the camera.
// Refusals are std::invalid_argument; anything else (a crash, an ASan/UBSan report, another
// exception, a NaN distance) is a finding.

#include <fuzzer/FuzzedDataProvider.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "active_hpe/common/pinhole_camera.h"
#include "active_hpe/mapping/depth_projector.h"
#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"

using namespace active_hpe;
using namespace active_hpe::mapping;

namespace {

double anyDouble(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0: return std::nan("");
    case 1: return in.ConsumeBool() ? HUGE_VAL : -HUGE_VAL;
    case 2: return in.ConsumeFloatingPoint<double>();  // any finite value, 1e308 included
    default: return in.ConsumeFloatingPointInRange(-1e3, 1e3);
  }
}

const int kTypes[] = {CV_32FC1, CV_16UC1, CV_8UC1, CV_32FC3, CV_64FC1, CV_16SC1};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  PinholeCamera camera;
  camera.width = in.ConsumeIntegralInRange(-2, 48);
  camera.height = in.ConsumeIntegralInRange(-2, 48);
  camera.fx = anyDouble(in);
  camera.fy = anyDouble(in);
  camera.cx = anyDouble(in);
  camera.cy = anyDouble(in);
  try {
    camera.validate();
  } catch (const std::invalid_argument&) {
    return 0;  // the nodelet drops such a camera_info
  }

  DepthProjectorConfig projector_config;
  projector_config.skip_pixel = in.ConsumeIntegralInRange(1, 4);
  projector_config.max_range = in.ConsumeFloatingPointInRange(0.5, 8.0);
  projector_config.clear_no_return = in.ConsumeBool();
  const DepthProjector projector(projector_config);

  // An image of the camera's size most of the time, else one pixel off.
  const int cols = std::max(1, camera.width + (in.ConsumeIntegralInRange(0, 7) == 0 ? 1 : 0));
  const int rows = std::max(1, camera.height + (in.ConsumeIntegralInRange(0, 7) == 0 ? -1 : 0));
  const int type = in.PickValueInArray(kTypes);

  Eigen::Quaterniond rotation(in.ConsumeFloatingPointInRange(-1.0, 1.0), in.ConsumeFloatingPointInRange(-1.0, 1.0),
                              in.ConsumeFloatingPointInRange(-1.0, 1.0), in.ConsumeFloatingPointInRange(-1.0, 1.0));
  if (rotation.norm() < 1e-6) rotation = Eigen::Quaterniond::Identity();
  rotation.normalize();
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  T_world_camera.linear() = rotation.toRotationMatrix();
  // Near the origin mostly; any finite position sometimes (the nodelet only drops non-finite poses).
  for (int a = 0; a < 3; ++a)
    T_world_camera.translation()[a] =
        in.ConsumeIntegralInRange(0, 3) == 0 ? in.ConsumeFloatingPoint<double>() : in.ConsumeFloatingPointInRange(-50.0, 50.0);

  cv::Mat depth(rows, cols, type, cv::Scalar::all(0));
  const std::vector<uint8_t> bytes = in.ConsumeRemainingBytes<uint8_t>();
  const size_t image_bytes = depth.total() * depth.elemSize();
  for (size_t i = 0; i < image_bytes && !bytes.empty(); ++i) depth.data[i] = bytes[i % bytes.size()];

  ProjectedDepth points;
  try {
    projector.project(depth, camera, T_world_camera, &points);
  } catch (const std::invalid_argument&) {
    return 0;  // a wrong size or encoding: the nodelet warns and drops the image
  }

  OccupancyGridConfig grid_config;
  grid_config.resolution = 0.2;
  grid_config.window_size = Eigen::Vector3d(4.0, 4.0, 2.0);
  OccupancyGrid grid(grid_config);
  EsdfMap esdf;
  const Eigen::Vector3d sensor = T_world_camera.translation();
  grid.moveWindowTo(sensor);
  grid.integrate(sensor, points.hits, points.free_ray_ends);
  esdf.update(grid);
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(1.3, -0.7, 0.4),
                                        Eigen::Vector3d(5.0, 5.0, 5.0)}) {
    Eigen::Vector3d gradient;
    const double distance = esdf.distanceWithGradient(sensor + offset, &gradient);
    if (std::isnan(distance) || !gradient.allFinite()) std::abort();
    (void)grid.isInflatedOccupied(sensor + offset);
  }
  return 0;
}
