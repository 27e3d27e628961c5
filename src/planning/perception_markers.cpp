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

std_msgs::ColorRGBA colour(float red, float green) {
  std_msgs::ColorRGBA c;
  c.r = red;
  c.g = green;
  c.a = 1.0f;
  return c;
}

// The arrow from a viewpoint to the subject, or a DELETE of the namespace's arrow when there is none.
visualization_msgs::Marker viewpointArrow(const ViewpointCandidate* viewpoint, const Eigen::Vector3d& centre, double shaft,
                                          const std_msgs::ColorRGBA& colour, const std::string& ns,
                                          const std::string& frame_id, const ros::Time& stamp) {
  if (viewpoint) return arrow(viewpoint->position, centre, shaft, colour, ns, 0, frame_id, stamp);
  visualization_msgs::Marker none;
  none.header.frame_id = frame_id;
  none.header.stamp = stamp;
  none.ns = ns;
  none.action = visualization_msgs::Marker::DELETE;
  return none;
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
  const ViewpointCandidate* chosen = decision && decision->chosen ? &*decision->chosen : nullptr;
  const ViewpointCandidate* second = decision && decision->second_best ? &*decision->second_best : nullptr;
  markers.markers.push_back(viewpointArrow(chosen, centre, 0.1, colour(0.0f, 1.0f), "chosen_viewpoint", frame_id, stamp));
  markers.markers.push_back(viewpointArrow(second, centre, 0.07, colour(1.0f, 1.0f), "second_viewpoint", frame_id, stamp));
  return markers;
}

sensor_msgs::PointCloud2 pesdfSlice(const PEsdf& pesdf, const Eigen::Vector3d& centre, double hole_radius,
                                    const std::string& frame_id, const ros::Time& stamp) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  const VoxelBox& box = pesdf.box();
  if (!pesdf.empty()) {
    const int z =
        std::clamp(static_cast<int>(std::floor(centre.z() / box.resolution)) - box.origin.z(), 0, box.cells.z() - 1);
    for (int x = 0; x < box.cells.x(); ++x)
      for (int y = 0; y < box.cells.y(); ++y) {
        const Eigen::Vector3d c = box.cellCentre(x, y, z);
        if ((c - centre).head<2>().norm() < hole_radius) continue;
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
