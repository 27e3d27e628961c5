// MappingNodelet: depth images + camera pose (tf2) -> OccupancyGrid + EsdfMap, shared with the
// planner in the same manager through MapRegistry (see map_snapshot.h), plus rviz clouds and a
// service that saves the map. Only wiring: the algorithms are in the active_hpe_mapping library.
//
// Subscribes  depth (sensor_msgs/Image, 16UC1 mm or 32FC1 m), camera_info (sensor_msgs/CameraInfo)
// Publishes   ~occupied_voxels, ~inflated_voxels (PointCloud2 xyz, world), ~esdf_slice
//             (PointCloud2 xyz + intensity = distance in m) at ~visualization_rate
// Service     ~save_map (std_srvs/Trigger): writes everything seen in the flight (the cells the
//             window forgot and the current window) to ~save_map_path (.bt)

#include <cv_bridge/cv_bridge.h>
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Trigger.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <optional>

#include "active_hpe/common/pinhole_camera.h"
#include "active_hpe/mapping/map_snapshot.h"
#include "active_hpe/mapping/octomap_io.h"
#include "active_hpe/ros/frame_acknowledger.h"
#include "ros_params.h"

namespace active_hpe::mapping {

class MappingNodelet : public nodelet::Nodelet {
 public:
  ~MappingNodelet() override {
    if (!config_.map_name.empty()) MapRegistry::remove(config_.map_name);
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      ParamReader params(pnh);
      config_ = readMappingParameters(params);
      params.refuseUnknown();
      if (!config_.prior_map.empty()) prior_ = readOctomap(config_.prior_map);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    grid_.emplace(config_.grid);
    accumulator_.emplace(config_.grid.resolution);
    projector_.emplace(config_.projector);
    esdf_.emplace(config_.esdf);

    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    camera_info_sub_ = nh.subscribe("camera_info", 1, &MappingNodelet::cameraInfoCallback, this);
    depth_sub_.subscribe(nh, "depth", 3);
    // Waits (up to its queue) for the camera pose at each image's stamp, then calls back.
    depth_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::Image>>(depth_sub_, *tf_buffer_,
                                                                                  config_.world_frame, 5, nh);
    depth_filter_->registerCallback(&MappingNodelet::depthCallback, this);
    depth_filter_->registerFailureCallback(
        [this](const sensor_msgs::ImageConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason) {
          NODELET_WARN_THROTTLE(5.0, "mapping: no transform %s -> %s at %.3f: depth image dropped",
                                config_.world_frame.c_str(), msg->header.frame_id.c_str(), msg->header.stamp.toSec());
          if (acknowledger_) acknowledger_->acknowledge(msg->header.stamp);
        });
    if (config_.frame_ack)
      acknowledger_.emplace(nh, getName(), [this] { return depth_sub_.getSubscriber().getNumPublishers() > 0; });

    occupied_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("occupied_voxels", 1);
    inflated_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("inflated_voxels", 1);
    esdf_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("esdf_slice", 1);
    save_service_ = pnh.advertiseService("save_map", &MappingNodelet::saveMap, this);
    if (config_.visualization_rate > 0.0)
      visualization_timer_ =
          nh.createTimer(ros::Duration(1.0 / config_.visualization_rate), &MappingNodelet::publishVisualization, this);
    const std::string prior = prior_ ? ", prior " + config_.prior_map : std::string();
    NODELET_INFO("mapping: %.2f m cells, window %.1f x %.1f x %.1f m, map '%s'%s", config_.grid.resolution,
                 config_.grid.window_size.x(), config_.grid.window_size.y(), config_.grid.window_size.z(),
                 config_.map_name.c_str(), prior.c_str());
  }

  void cameraInfoCallback(const sensor_msgs::CameraInfoConstPtr& msg) {
    // Sim time jumped back (a restarted simulator): the queued images wait for transforms of the old
    // clock that will never come (tf2's listener clears its own buffer).
    const ros::Time now = ros::Time::now();
    if (now < last_camera_info_time_) {
      NODELET_WARN("mapping: sim time jumped back to %.2f s: dropping the queued depth images", now.toSec());
      depth_filter_->clear();
    }
    last_camera_info_time_ = now;
    PinholeCamera camera;
    camera.width = static_cast<int>(msg->width);
    camera.height = static_cast<int>(msg->height);
    camera.fx = msg->K[0];
    camera.fy = msg->K[4];
    camera.cx = msg->K[2];
    camera.cy = msg->K[5];
    try {
      camera.validate();
    } catch (const std::invalid_argument& e) {
      NODELET_WARN_THROTTLE(5.0, "mapping: camera_info dropped: %s", e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(camera_mutex_);
    camera_ = camera;
  }

  void depthCallback(const sensor_msgs::ImageConstPtr& msg) {
    integrateDepth(msg);
    // Also for a dropped image: in lockstep the simulator holds sim time until this arrives, and the
    // planner (in this manager) plans a frame once the map has it.
    if (acknowledger_) acknowledger_->acknowledge(msg->header.stamp);
  }

  void integrateDepth(const sensor_msgs::ImageConstPtr& msg) {
    std::optional<PinholeCamera> camera;
    {
      std::lock_guard<std::mutex> lock(camera_mutex_);
      camera = camera_;
    }
    if (!camera) {
      NODELET_WARN_THROTTLE(5.0, "mapping: no camera_info yet: depth image dropped");
      return;
    }
    Eigen::Isometry3d T_world_camera;
    try {
      T_world_camera = tf2::transformToEigen(
          tf_buffer_->lookupTransform(config_.world_frame, msg->header.frame_id, msg->header.stamp));
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "mapping: depth image dropped: %s", e.what());
      return;
    }
    if (!T_world_camera.matrix().allFinite()) {
      NODELET_WARN_THROTTLE(5.0, "mapping: camera pose is not finite: depth image dropped");
      return;
    }
    try {
      const cv_bridge::CvImageConstPtr depth = cv_bridge::toCvShare(msg);
      projector_->project(depth->image, *camera, T_world_camera, &points_);
    } catch (const std::exception& e) {  // cv_bridge::Exception, or a bad encoding / size
      NODELET_WARN_THROTTLE(5.0, "mapping: depth image (%s, %ux%u) dropped: %s", msg->encoding.c_str(), msg->width,
                            msg->height, e.what());
      return;
    }
    const Eigen::Vector3d sensor = T_world_camera.translation();
    const Eigen::Vector3i old_origin = grid_->windowOrigin();
    {
      std::lock_guard<std::mutex> lock(accumulator_mutex_);
      accumulator_->rememberCellsLeaving(*grid_, sensor);
    }
    grid_->moveWindowTo(sensor);
    if (prior_ && grid_->windowOrigin() != old_origin) insertOctree(*prior_, &*grid_, false);
    grid_->integrate(sensor, points_.hits, points_.free_ray_ends);
    esdf_->update(*grid_);
    auto snapshot = std::make_shared<const MapSnapshot>(MapSnapshot{*grid_, *esdf_, msg->header.stamp.toSec(), ++sequence_});
    MapRegistry::publish(config_.map_name, snapshot);
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    latest_ = std::move(snapshot);
  }

  std::shared_ptr<const MapSnapshot> latest() {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    return latest_;
  }

  void publishVisualization(const ros::TimerEvent&) {
    const auto snapshot = latest();
    if (!snapshot) return;
    const bool occupied = occupied_pub_.getNumSubscribers() > 0, inflated = inflated_pub_.getNumSubscribers() > 0;
    const bool slice = esdf_pub_.getNumSubscribers() > 0;
    if (!occupied && !inflated && !slice) return;
    const OccupancyGrid& grid = snapshot->grid;
    std::vector<Eigen::Vector3d> occupied_cells, inflated_cells;
    const Eigen::Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
    for (int x = lo.x(); x < hi.x(); ++x)
      for (int y = lo.y(); y < hi.y(); ++y)
        for (int z = lo.z(); z < hi.z(); ++z) {
          const Eigen::Vector3i g(x, y, z);
          if (occupied && grid.isOccupiedCell(g)) occupied_cells.push_back(grid.cellCentre(g));
          if (inflated && grid.isInflatedOccupiedCell(g)) inflated_cells.push_back(grid.cellCentre(g));
        }
    std_msgs::Header header;
    header.frame_id = config_.world_frame;
    header.stamp = ros::Time(snapshot->stamp);
    if (occupied) occupied_pub_.publish(toCloud(header, occupied_cells, nullptr));
    if (inflated) inflated_pub_.publish(toCloud(header, inflated_cells, nullptr));
    if (slice) {
      std::vector<Eigen::Vector3d> points;
      std::vector<float> distances;
      const int z = grid.globalIndex(Eigen::Vector3d(0, 0, config_.esdf_slice_height)).z();
      for (int x = lo.x(); x < hi.x(); ++x)
        for (int y = lo.y(); y < hi.y(); ++y) {
          const Eigen::Vector3i g(x, y, z);
          points.push_back(grid.cellCentre(g));
          distances.push_back(static_cast<float>(snapshot->esdf.cellDistance(g)));
        }
      esdf_pub_.publish(toCloud(header, points, &distances));
    }
  }

  static sensor_msgs::PointCloud2 toCloud(const std_msgs::Header& header, const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<float>* intensities) {
    sensor_msgs::PointCloud2 cloud;
    cloud.header = header;
    sensor_msgs::PointCloud2Modifier modifier(cloud);
    if (intensities)
      modifier.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                    "z", 1, sensor_msgs::PointField::FLOAT32, "intensity", 1,
                                    sensor_msgs::PointField::FLOAT32);
    else
      modifier.setPointCloud2FieldsByString(1, "xyz");
    modifier.resize(points.size());
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    for (size_t i = 0; i < points.size(); ++i, ++x, ++y, ++z) {
      *x = static_cast<float>(points[i].x());
      *y = static_cast<float>(points[i].y());
      *z = static_cast<float>(points[i].z());
    }
    if (intensities) {
      sensor_msgs::PointCloud2Iterator<float> intensity(cloud, "intensity");
      for (size_t i = 0; i < points.size(); ++i, ++intensity) *intensity = (*intensities)[i];
    }
    return cloud;
  }

  bool saveMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    const auto snapshot = latest();
    if (!snapshot) {
      response.success = false;
      response.message = "nothing mapped yet";
      return true;
    }
    try {
      std::lock_guard<std::mutex> lock(accumulator_mutex_);
      accumulator_->save(snapshot->grid, config_.save_map_path);
      response.success = true;
      response.message = "saved " + config_.save_map_path;
    } catch (const std::exception& e) {
      response.success = false;
      response.message = e.what();
    }
    NODELET_INFO("mapping: save_map: %s", response.message.c_str());
    return true;
  }

  MappingNodeConfig config_;
  std::unique_ptr<octomap::OcTree> prior_;
  std::optional<OccupancyGrid> grid_;
  std::optional<DepthProjector> projector_;
  std::optional<EsdfMap> esdf_;
  std::mutex accumulator_mutex_;
  std::optional<OctomapAccumulator> accumulator_;  // what the window forgot, for ~save_map
  ProjectedDepth points_;
  std::uint64_t sequence_ = 0;

  std::mutex camera_mutex_;
  std::optional<PinholeCamera> camera_;
  ros::Time last_camera_info_time_;
  std::mutex snapshot_mutex_;
  std::shared_ptr<const MapSnapshot> latest_;

  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber camera_info_sub_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::Image>> depth_filter_;
  ros::Publisher occupied_pub_, inflated_pub_, esdf_pub_;
  ros::ServiceServer save_service_;
  ros::Timer visualization_timer_;
  std::optional<FrameAcknowledger> acknowledger_;
};

}  // namespace active_hpe::mapping

PLUGINLIB_EXPORT_CLASS(active_hpe::mapping::MappingNodelet, nodelet::Nodelet)
