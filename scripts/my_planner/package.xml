<?xml version="1.0"?>
<!-- A minimal Python planner for agri_fly as its own ROS package (docs/planner_interface.md,
     "Python planner"): copy this folder into your catkin workspace's src/ (or put its parent on
     ROS_PACKAGE_PATH) and start it with
       roslaunch agri_fly orchard_mission.launch planner:=my_planner \
         planner_launch:=$(rospack find my_planner)/launch/my_planner.launch -->
<package format="2">
  <name>my_planner</name>
  <version>0.1.0</version>
  <description>Minimal agri_fly planner in Python: straight at the goal, holds when the depth camera sees something near.</description>
  <maintainer email="agri_fly@example.org">agri_fly</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>agri_fly</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
</package>
