<!-- A mission under the canopy: the vehicle (sim, estimator, controller), the renderer of the scene,
     a planner and the mission manager, in lockstep; ends by itself when the mission has written
     its report into run_dir.
       roslaunch agri_fly orchard_mission.launch [rviz:=true] [record:=true] [scene:=NAME|PATH]
         [mission:=FILE] [seed:=N] [run_dir:=DIR] [planner:=depth_planner|straight_line]
         [planner_class:=PKG/CLASS] [initial_position:=[x,y,z]] [initial_yaw:=RAD] -->
<launch>
  <!-- Loopback unless the user chose an address (docs/configuration.md "Network"). -->
  <env name="ROS_IP" value="$(optenv ROS_IP 127.0.0.1)"/>
  <!-- roscpp binds its XML-RPC server to every interface: this keeps it on ROS_IP's address. -->
  <env name="LD_PRELOAD" value="libagri_fly_bind_advertised.so $(optenv LD_PRELOAD)"/>
  <!-- Progress lines reach a piped terminal (scripts/run) as they happen. -->
  <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  <arg name="scene" default="almond_orchard" doc="a scene in scenes/ or a path to a scene file"/>
  <arg name="mission" default="$(find agri_fly)/config/missions/almond_orchard.json"/>
  <arg name="initial_position" default="" doc="[x, y, z] where the vehicle starts (world); empty: the mission's start"/>
  <arg name="initial_yaw" default="" doc="yaw at the start [rad]; empty: the mission's start"/>
  <arg name="seed" default="1"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false" doc="rosbag of the flight in run_dir (cameras: record_cameras)"/>
  <arg name="record_cameras" default="false" doc="also record the camera streams"/>
  <arg name="run_dir" default="runs/mission" doc="a folder in the run root ($AGRI_FLY_RUN_ROOT, default ~/.ros/agri_fly), or a path inside it"/>
  <arg name="planner" default="depth_planner" doc="runs launch/planners/NAME.launch"/>
  <arg name="planner_launch" default="$(find agri_fly)/launch/planners/$(arg planner).launch"/>
  <arg name="planner_class" default="" doc="depth_planner only: a C++ planner plugin (base agri_fly::Planner) instead of the built-in one"/>
  <arg name="nodelets" default="true" doc="sim, estimator and controller in one nodelet thread (false: separate processes, the same flight, slower)"/>
  <arg name="airframe" default="large_quad"/>
  <arg name="cameras_config" default="$(find agri_fly)/config/cameras.yaml"/>
  <arg name="canopy_gps" default="" doc="true: GPS satellites hidden by the scene (sensors_config gps.canopy; docs/sensors.md); empty: as sensors_config says"/>
  <arg name="depth_preset" default="d455" doc="sensor effects of the navigation depth camera from cameras_config's effects_presets: d455 (the RealSense D455 model, the missions' default) or ground_truth; empty: as cameras_config says"/>
  <arg name="sim_config" default="$(find agri_fly)/config/sim.yaml"/>
  <arg name="sensors_config" default="$(find agri_fly)/config/sensors.yaml"/>
  <arg name="collect_data" default="true" doc="the side cameras write an annotated dataset into run_dir/dataset"/>
  <arg name="sun_time" default="" doc="ISO 8601 date and time with its zone (e.g. 2026-06-21T16:00-07:00): the sun of cameras_config's renderer.sun place then (docs/renderer.md); empty: as cameras_config says"/>
  <arg name="cameras" default="[front, left, right, chase]" doc="cameras of cameras_config the renderer serves ([front]: navigation only, fastest)"/>
  <arg name="scene_manager_config" default="$(find agri_fly)/config/scene_manager.yaml"/>
  <arg name="planner_config" default="" doc="depth_planner only: its planner.yaml (empty: config/planner.yaml)"/>
  <arg name="timing_config" default="$(find agri_fly)/config/timing.yaml" doc="the lockstep timing contract every node checks its config against"/>
  <arg name="wind_speed_mps" default="" doc="mean wind at the canopy top [m/s] (docs/wind.md); empty: sim_config's (still air)"/>
  <arg name="wind_direction_deg" default="" doc="toward which it blows, counter-clockwise from world +x (the rows) [deg]"/>
  <arg name="lidar" default="false" doc="a spinning LiDAR on lidar/points (labelled PointCloud2, docs/lidar.md), in lockstep and in the bag"/>
  <arg name="lidar_config" default="$(find agri_fly)/config/lidar.yaml" doc="its preset (vlp16, os1_128) and mount"/>
  <arg name="lidar_rate_hz" default="10.0" doc="revolutions per second (the simulator waits for each; overrides the config's)"/>

  <!-- One timing contract for every node below (namespace-relative: planners included from their
       own launch files read it too). -->
  <param name="timing_config" value="$(arg timing_config)"/>

  <!-- Lockstep: the simulator waits for every rendered frame, every planner answer (received by the
       controller), every mission tick (goal received by the planner, trajectory by the controller);
       rates and latencies are the timing contract's roles (docs/configuration.md). -->
  <!-- The recorder (src/nodes/bag_recorder_node.cpp) is a lockstep participant: the simulator stays
       at most 1 s of simulated time ahead of it, so a fast run drops nothing from the bag. -->
  <arg name="record_start_gate" value=", record" if="$(arg record)"/>
  <arg name="record_start_gate" value="" unless="$(arg record)"/>
  <arg name="record_requirement" value=", {source: record, rate_hz: 10.0, latency_s: 1.0}" if="$(arg record)"/>
  <arg name="record_requirement" value="" unless="$(arg record)"/>
  <!-- The LiDAR is a lockstep participant too: each revolution is cast before the simulator steps
       past its last firing. -->
  <arg name="lidar_start_gate" value=", lidar" if="$(arg lidar)"/>
  <arg name="lidar_start_gate" value="" unless="$(arg lidar)"/>
  <arg name="lidar_requirement" value=", {source: lidar, rate_hz: $(arg lidar_rate_hz), latency_s: 0.002}" if="$(arg lidar)"/>
  <arg name="lidar_requirement" value="" unless="$(arg lidar)"/>
  <include file="$(find agri_fly)/launch/vehicle.launch">
    <arg name="airframe" value="$(arg airframe)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="nodelets" value="$(arg nodelets)"/>
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="sensors_config" value="$(arg sensors_config)"/>
    <arg name="canopy_gps" value="$(arg canopy_gps)"/>
    <arg name="initial_position" value="$(arg initial_position)"/>
    <arg name="initial_yaw" value="$(arg initial_yaw)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="wind_speed_mps" value="$(arg wind_speed_mps)"/>
    <arg name="wind_direction_deg" value="$(arg wind_direction_deg)"/>
    <arg name="sim_required" value="true"/>
    <arg name="start_gate" value="[controller, renderer, mission_manager, '$(arg planner)' $(arg record_start_gate) $(arg lidar_start_gate)]"/>
    <arg name="lockstep_requirements" value="[
      {source: renderer, timing: depth_frames},
      {source: 'controller/$(arg planner)', timing: plans},
      {source: controller/mission_manager, timing: mission_ticks},
      {source: '$(arg planner)/goal', timing: goals} $(arg record_requirement) $(arg lidar_requirement)]"/>
  </include>

  <node pkg="agri_fly" type="renderer" name="renderer" output="screen" required="true">
    <param name="config" value="$(arg cameras_config)"/>
    <param name="depth_preset" value="$(arg depth_preset)"/>
    <param name="sun_time" value="$(arg sun_time)"/>
    <param name="scene" value="$(arg scene)"/>
    <param name="dataset_dir" value="$(arg run_dir)/dataset" if="$(arg collect_data)"/>
    <rosparam param="cameras" subst_value="true">$(arg cameras)</rosparam>
    <param name="capture_from_mission" value="true"/>  <!-- dataset frames while the mission captures -->
    <!-- The run's air, as the simulator has it: the plants sway in the images where they do in the collisions. -->
    <param name="sim_config" value="$(arg sim_config)"/>
    <param name="run_seed" value="$(arg seed)"/>
    <param if="$(eval arg('wind_speed_mps') != '')" name="wind_speed_mps" value="$(arg wind_speed_mps)" type="double"/>
    <param if="$(eval arg('wind_direction_deg') != '')" name="wind_direction_deg" value="$(arg wind_direction_deg)" type="double"/>
  </node>

  <!-- Required: a mission without its ground truth (clearance, collisions, parts) is no mission. -->
  <node pkg="agri_fly" type="scene_manager" name="scene_manager" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="config" value="$(arg scene_manager_config)"/>
    <param name="sim_config" value="$(arg sim_config)"/>
    <param name="run_seed" value="$(arg seed)"/>
    <param if="$(eval arg('wind_speed_mps') != '')" name="wind_speed_mps" value="$(arg wind_speed_mps)" type="double"/>
    <param if="$(eval arg('wind_direction_deg') != '')" name="wind_direction_deg" value="$(arg wind_direction_deg)" type="double"/>
  </node>

  <node if="$(arg lidar)" pkg="agri_fly" type="lidar" name="lidar" output="screen" required="true">
    <param name="config" value="$(arg lidar_config)"/>
    <param name="scene" value="$(arg scene)"/>
    <param name="rate_hz" value="$(arg lidar_rate_hz)"/>
  </node>

  <!-- The planner flies at the mission's speeds (max_speed_mps, a waypoint's speed). -->
  <param name="$(arg planner)/mission" value="$(arg mission)"/>
  <param name="$(arg planner)/planner_class" value="$(arg planner_class)"/>
  <include file="$(arg planner_launch)">
    <arg name="planner" value="$(arg planner)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg if="$(eval arg('planner_config') != '')" name="config" value="$(arg planner_config)"/>
  </include>

  <arg name="vehicle_nodes" if="$(arg nodelets)" value="vehicle_manager"/>
  <arg name="vehicle_nodes" unless="$(arg nodelets)" value="quadcopter_sim, controller, state_estimator"/>
  <arg name="lidar_node" value=", lidar" if="$(arg lidar)"/>
  <arg name="lidar_node" value="" unless="$(arg lidar)"/>
  <node pkg="agri_fly" type="mission_manager" name="mission_manager" output="screen" required="true">
    <param name="mission" value="$(arg mission)"/>
    <param name="config" value="$(find agri_fly)/config/mission_manager.yaml"/>
    <param name="airframe_urdf" value="$(find agri_fly)/models/$(arg airframe).urdf"/>
    <param name="run_dir" value="$(arg run_dir)"/>
    <param name="scene" value="$(arg scene)"/>
    <!-- Named in the report when one of them dies or never starts (docs/mission.md). -->
    <rosparam param="watch_nodes" subst_value="true">[$(arg vehicle_nodes), renderer, scene_manager, '$(arg planner)' $(arg lidar_node)]</rosparam>
  </node>

  <arg name="camera_topics" if="$(arg record_cameras)"
       value="front/image front/camera_info front/depth/image front/depth/camera_info left/image right/image chase/image"/>
  <arg name="camera_topics" unless="$(arg record_cameras)" value=""/>
  <arg name="lidar_topics" value="lidar/points" if="$(arg lidar)"/>
  <arg name="lidar_topics" value="" unless="$(arg lidar)"/>
  <node if="$(arg record)" pkg="agri_fly" type="bag_recorder" name="record" output="log" required="true"
        args="-O $(arg run_dir)/mission.bag --ack record ground_truth/odometry odometry imu gps/fix command/rotor_speeds trajectory
              mission/goal mission/status planner/diagnostics planner/markers estimator/status collisions
              ground_truth/clearance dataset/fruits_imaged scene/plants scene/parts tf tf_static $(arg camera_topics) $(arg lidar_topics)"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find agri_fly)/rviz/mission.rviz"/>
</launch>
