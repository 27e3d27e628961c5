<?xml version="1.0"?>
<package format="2">
  <name>active_hpe</name>
  <version>0.1.0</version>
  <description>
    Active human pose estimation from a drone: depth mapping and ESDF, kinodynamic A* and B-spline
    optimisation with a perception-guidance term (P-ESDF, J_pose), 2D HPE with PoseErrNet, and a CPU
    simulator (SO(3) quadrotor, RGB-D camera, simulated person), as ROS 1 nodelets and rospy nodes.
  </description>
  <maintainer email="maintainers@active-hpe.org">active_hpe maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>message_filters</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>pcl_conversions</depend>
  <depend>eigen</depend>
  <depend>octomap</depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
