<!-- A greenhouse aisle: between the strawberry tables and the tomato rows at 1.5 m (config/missions/greenhouse_aisle.json).
     Takes the common arguments of orchard_mission.launch:
       roslaunch agri_fly greenhouse_mission.launch [rviz:=true] [record:=true] [seed:=N] [run_dir:=DIR] [planner:=NAME] [lidar:=true] [wind_speed_mps:=V wind_direction_deg:=D] [sun_time:=ISO8601] -->
<launch>
  <arg name="seed" default="1"/>
  <arg name="initial_position" default="" doc="overrides the mission's start position"/>
  <arg name="initial_yaw" default="" doc="overrides the mission's start yaw [rad]"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="run_dir" default="runs/greenhouse_aisle" doc="a folder in the run root ($AGRI_FLY_RUN_ROOT, default ~/.ros/agri_fly), or a path inside it"/>
  <arg name="planner" default="depth_planner"/>
  <arg name="collect_data" default="true"/>
  <arg name="cameras" default="[front, left, right, chase]"/>
  <arg name="lidar" default="false" doc="a spinning LiDAR on lidar/points (docs/lidar.md)"/>
  <arg name="wind_speed_mps" default="" doc="mean wind at the canopy top [m/s] (docs/wind.md)"/>
  <arg name="wind_direction_deg" default="" doc="toward which it blows, counter-clockwise from world +x [deg]"/>
  <arg name="depth_preset" default="d455" doc="navigation depth camera effects preset: d455 (the RealSense D455 model, the missions' default) or ground_truth; empty: as config/cameras.yaml says"/>
  <arg name="canopy_gps" default="" doc="true: GPS satellites hidden by the scene (docs/sensors.md)"/>
  <arg name="sun_time" default="" doc="ISO 8601 date and time with its zone: the sun of config/cameras.yaml's place then (docs/renderer.md)"/>
  <include file="$(find agri_fly)/launch/orchard_mission.launch">
    <arg name="scene" value="greenhouse"/>
    <arg name="mission" value="$(find agri_fly)/config/missions/greenhouse_aisle.json"/>
    <arg name="initial_position" value="$(arg initial_position)"/>
    <arg name="initial_yaw" value="$(arg initial_yaw)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="collect_data" value="$(arg collect_data)"/>
    <arg name="cameras" value="$(arg cameras)"/>
    <arg name="lidar" value="$(arg lidar)"/>
    <arg name="wind_speed_mps" value="$(arg wind_speed_mps)"/>
    <arg name="wind_direction_deg" value="$(arg wind_direction_deg)"/>
    <arg name="depth_preset" value="$(arg depth_preset)"/>
    <arg name="canopy_gps" value="$(arg canopy_gps)"/>
    <arg name="sun_time" value="$(arg sun_time)"/>
  </include>
</launch>
