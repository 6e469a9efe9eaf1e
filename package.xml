<?xml version="1.0"?>
<package format="3">
  <name>agri_fly</name>
  <version>0.1.0</version>
  <description>
    Headless, deterministic simulator for autonomous UAV flight under the canopy of orchards,
    vineyards, greenhouses and vertical farms: quadcopter dynamics, IMU/GPS estimation, a depth-image
    pyramid planner, a cascaded controller and an OSMesa renderer of procedurally generated plants with
    ground truth for every leaf, fruit and branch.
  </description>
  <maintainer email="agri-fly@example.org">agri_fly developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json</depend>
  <depend>urdfdom</depend>
  <depend>assimp</depend>
  <depend>libosmesa6-dev</depend>
  <depend>opencv</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <agri_fly plugin="${prefix}/planner_plugins.xml"/>
  </export>
</package>
