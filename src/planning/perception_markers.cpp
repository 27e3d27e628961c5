#include "perception_markers.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>

#include <algorithm>
#include <cmath>

namespace active_hpe::planning {
namespace {

std_msgs::ColorRGBA goodToPoor(double t) {  // t = 0 good (green) .. 1 poor (red)
  t = std::clamp(t, 0.0, 1.0);
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(std::min(1.0, 2.0 * t));
  c.g = static_cast<float>(std::min(1.0, 2.0 * (1.0 - t)));
  c.b = 0.0f;
  c.a = 0.9f;
  return c;
}

geometry_msgs::Point toPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

// An arrow from a viewpoint towards the subject's look-at point.
visualization_msgs::Marker arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double shaft,
                                 const std_msgs::ColorRGBA& colour, const std::string& ns, int id,
                                 const std::string& frame_id, const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::ARROW;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.points = {toPoint(from), toPoint(to)};
  m.scale.x = shaft;
  m.scale.y = 2.0 * shaft;
  m.scale.z = 3.0 * shaft;
  m.color = colour;
  return m;
}

}  // namespace

visualization_msgs::MarkerArray perceptionFieldMarkers(const PerceptionField& field, const ViewpointDecision* decision,
                                                       double radius, const std::string& frame_id,
                                                       const ros::Time& stamp) {
  visualization_msgs::MarkerArray markers;
  const Eigen::Vector3d& centre = field.centre();
  const auto ranking = field.cellsByError();
  const double best = field.cellError(ranking.front()), worst = field.cellError(ranking.back());
  const double span = std::max(1e-6, worst - best);
  for (int cell = 0; cell < field.numCells(); ++cell) {
    const Eigen::Vector3d tail = centre + radius * field.cellDirection(cell);
    const Eigen::Vector3d head = centre + 0.6 * radius * field.cellDirection(cell);
    markers.markers.push_back(arrow(tail, head, 0.04, goodToPoor((field.cellError(cell) - best) / span), "field", cell,
                                    frame_id, stamp));
  }
  std_msgs::ColorRGBA green, yellow;
  green.g = 1.0f;
  green.a = 1.0f;
  yellow.r = yellow.g = 1.0f;
  yellow.a = 1.0f;
  visualization_msgs::Marker chosen, second;
  if (decision && decision->chosen) {
    chosen = arrow(decision->chosen->position, centre, 0.1, green, "chosen_viewpoint", 0, frame_id, stamp);
  } else {
    chosen.header.frame_id = frame_id;
    chosen.ns = "chosen_viewpoint";
    chosen.action = visualization_msgs::Marker::DELETE;
  }
  if (decision && decision->second_best) {
    second = arrow(decision->second_best->position, centre, 0.07, yellow, "second_viewpoint", 0, frame_id, stamp);
  } else {
    second.header.frame_id = frame_id;
    second.ns = "second_viewpoint";
    second.action = visualization_msgs::Marker::DELETE;
  }
  markers.markers.push_back(chosen);
  markers.markers.push_back(second);
  return markers;
}

sensor_msgs::PointCloud2 pesdfSlice(const PEsdf& pesdf, double height, const std::string& frame_id, const ros::Time& stamp) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  const VoxelBox& box = pesdf.box();
  if (!pesdf.empty()) {
    const int z = std::clamp(static_cast<int>(std::floor(height / box.resolution)) - box.origin.z(), 0, box.cells.z() - 1);
    for (int x = 0; x < box.cells.x(); ++x)
      for (int y = 0; y < box.cells.y(); ++y) {
        const Eigen::Vector3d c = box.cellCentre(x, y, z);
        pcl::PointXYZI p;
        p.x = static_cast<float>(c.x());
        p.y = static_cast<float>(c.y());
        p.z = static_cast<float>(c.z());
        p.intensity = static_cast<float>(pesdf.value(c));
        cloud.push_back(p);
      }
  }
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(cloud, msg);
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  return msg;
}

}  // namespace active_hpe::planning
