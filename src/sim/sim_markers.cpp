#include "sim_markers.h"

#include <geometry_msgs/Point.h>

#include <array>

namespace active_hpe::sim {
namespace {

visualization_msgs::Marker marker(const std::string& frame, const std::string& ns, int id, int type,
                                  const ros::Time& stamp, std::array<float, 4> rgba) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = rgba[0];
  m.color.g = rgba[1];
  m.color.b = rgba[2];
  m.color.a = rgba[3];
  return m;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

}  // namespace

visualization_msgs::MarkerArray worldMarkers(const WorldDescription& world, const std::string& frame) {
  visualization_msgs::MarkerArray markers;
  const ros::Time stamp;  // zero: rviz shows the latest tf, the world does not move
  auto ground = marker(frame, "ground", 0, visualization_msgs::Marker::CUBE, stamp, {0.55f, 0.65f, 0.5f, 1.0f});
  ground.pose.position.z = -0.01;
  ground.scale.x = world.ground_size_x;
  ground.scale.y = world.ground_size_y;
  ground.scale.z = 0.02;
  markers.markers.push_back(ground);
  for (size_t i = 0; i < world.trunks.size(); ++i) {
    const Trunk& t = world.trunks[i];
    auto m = marker(frame, "trunks", static_cast<int>(i), visualization_msgs::Marker::CYLINDER, stamp,
                    {0.45f, 0.3f, 0.15f, 1.0f});
    m.pose.position = point(t.center.x(), t.center.y(), 0.5 * t.height);
    m.scale.x = m.scale.y = 2.0 * t.radius;
    m.scale.z = t.height;
    markers.markers.push_back(m);
  }
  for (size_t i = 0; i < world.canopies.size(); ++i) {
    const Canopy& c = world.canopies[i];
    auto m = marker(frame, "canopies", static_cast<int>(i), visualization_msgs::Marker::SPHERE, stamp,
                    {0.2f, 0.5f, 0.2f, 0.6f});
    m.pose.position = point(c.center.x(), c.center.y(), c.center.z());
    m.scale.x = m.scale.y = m.scale.z = 2.0 * c.radius;
    markers.markers.push_back(m);
  }
  auto person = marker(frame, "person_start", 0, visualization_msgs::Marker::ARROW, stamp, {0.9f, 0.2f, 0.2f, 1.0f});
  person.pose.position = point(world.person_start.x(), world.person_start.y(), 0.05);
  person.pose.orientation.z = std::sin(0.5 * world.person_start.z());
  person.pose.orientation.w = std::cos(0.5 * world.person_start.z());
  person.scale.x = 1.0;
  person.scale.y = person.scale.z = 0.1;
  markers.markers.push_back(person);
  return markers;
}

visualization_msgs::MarkerArray droneMarkers(const std::string& body_frame, double arm_length, const ros::Time& stamp) {
  visualization_msgs::MarkerArray markers;
  auto arms = marker(body_frame, "drone", 0, visualization_msgs::Marker::LINE_LIST, stamp, {0.2f, 0.2f, 0.2f, 1.0f});
  arms.scale.x = 0.03;
  arms.points = {point(arm_length, 0, 0), point(-arm_length, 0, 0), point(0, arm_length, 0), point(0, -arm_length, 0)};
  markers.markers.push_back(arms);
  auto body = marker(body_frame, "drone", 1, visualization_msgs::Marker::CUBE, stamp, {0.1f, 0.3f, 0.8f, 1.0f});
  body.scale.x = 0.15;
  body.scale.y = 0.1;
  body.scale.z = 0.05;
  markers.markers.push_back(body);
  for (int i = 0; i < 4; ++i) {
    // The front rotor red, so the heading is visible.
    auto rotor = marker(body_frame, "drone", 2 + i, visualization_msgs::Marker::CYLINDER, stamp,
                        i == 0 ? std::array<float, 4>{0.9f, 0.2f, 0.2f, 0.7f} : std::array<float, 4>{0.3f, 0.3f, 0.3f, 0.7f});
    const double angle = i * M_PI_2;
    rotor.pose.position = point(arm_length * std::cos(angle), arm_length * std::sin(angle), 0.02);
    rotor.scale.x = rotor.scale.y = 0.2;
    rotor.scale.z = 0.01;
    markers.markers.push_back(rotor);
  }
  return markers;
}

visualization_msgs::Marker frustumMarker(const PinholeCamera& camera, double depth, const std::string& camera_frame,
                                         const ros::Time& stamp) {
  auto m = marker(camera_frame, "camera_frustum", 0, visualization_msgs::Marker::LINE_LIST, stamp, {1.0f, 0.8f, 0.1f, 1.0f});
  m.scale.x = 0.02;
  const double u_max = camera.width - 0.5, v_max = camera.height - 0.5;
  std::array<geometry_msgs::Point, 4> corners;
  const std::array<std::array<double, 2>, 4> pixels = {{{-0.5, -0.5}, {u_max, -0.5}, {u_max, v_max}, {-0.5, v_max}}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d ray = depth * camera.rayThroughPixel(pixels[i][0], pixels[i][1]);
    corners[i] = point(ray.x(), ray.y(), ray.z());
  }
  for (int i = 0; i < 4; ++i) {
    m.points.push_back(point(0, 0, 0));
    m.points.push_back(corners[i]);
    m.points.push_back(corners[i]);
    m.points.push_back(corners[(i + 1) % 4]);
  }
  return m;
}

}  // namespace active_hpe::sim
