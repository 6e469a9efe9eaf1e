<!-- The simulated vehicle and its flight stack below the planner: quadcopter_sim (owns /clock),
     controller, optional state_estimator, and robot_state_publisher for rviz. Included by every
     demo and mission launch; not meant to be launched alone. -->
<launch>
  <arg name="airframe" default="large_quad" doc="the URDF in models/ (without .urdf)"/>
  <arg name="seed" default="1" doc="seed of every noise source"/>
  <arg name="lockstep" default="true" doc="false: free-run paced to real_time_factor"/>
  <arg name="real_time_factor" default="1.0" doc="free-run pacing; 0 = as fast as possible"/>
  <arg name="sim_config" default="$(find agri_fly)/config/sim.yaml"/>
  <arg name="sensors_config" default="$(find agri_fly)/config/sensors.yaml"/>
  <arg name="controller_config" default="$(find agri_fly)/config/controller.yaml"/>
  <arg name="estimator_config" default="$(find agri_fly)/config/estimator.yaml"/>
  <arg name="estimator" default="true" doc="fly on the state estimate; false: on ground truth"/>
  <arg name="initial_position" default="" doc="[x, y, z] where the vehicle stands at t = 0; empty: the mission's start, else config/sim.yaml"/>
  <arg name="initial_yaw" default="" doc="yaw at t = 0 [rad]; empty: the mission's start, else config/sim.yaml"/>
  <arg name="mission" default="" doc="mission file whose start pose the simulator and the estimator take"/>
  <arg name="sim_required" default="false" doc="end the launch when the simulator, estimator or controller exits"/>
  <arg name="lockstep_requirements" default="[]" doc="YAML list of periodic acknowledgements the simulator waits for"/>
  <arg name="scene" default="" doc="scene for collision checks (empty: ground only)"/>
  <arg name="wind_speed_mps" default="" doc="mean wind at the canopy top [m/s] (docs/wind.md); empty: sim_config's wind (still air)"/>
  <arg name="wind_direction_deg" default="" doc="toward which it blows, counter-clockwise from world +x [deg]; empty: sim_config's"/>
  <arg name="canopy_gps" default="" doc="true: satellites hidden by the scene (gps.canopy); empty: as sensors_config says"/>
  <arg name="start_gate" default="[controller]" doc="sources that must acknowledge something before the first step"/>

  <arg name="nodelets" default="false" doc="sim, estimator and controller in one nodelet and one thread (fastest lockstep)"/>
  <arg name="manager" default="vehicle_manager"/>

  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find agri_fly)/models/$(arg airframe).urdf"/>

  <!-- Separate processes (default) -->
  <group unless="$(arg nodelets)">
    <node pkg="agri_fly" type="quadcopter_sim" name="quadcopter_sim" output="screen" required="$(arg sim_required)">
      <param name="config" value="$(arg sim_config)"/>
      <param name="sensors_config" value="$(arg sensors_config)"/>
      <param name="airframe_urdf" value="$(find agri_fly)/models/$(arg airframe).urdf"/>
      <param name="seed" value="$(arg seed)"/>
      <rosparam if="$(eval arg('initial_position') != '')" param="initial_position_m" subst_value="true">$(arg initial_position)</rosparam>
      <param if="$(eval arg('initial_yaw') != '')" name="initial_yaw_rad" value="$(arg initial_yaw)"/>
      <param name="mission" value="$(arg mission)"/>
      <rosparam param="lockstep_enabled" subst_value="true">$(arg lockstep)</rosparam>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <rosparam param="lockstep_requirements" subst_value="true">$(arg lockstep_requirements)</rosparam>
      <rosparam param="start_gate" subst_value="true">$(arg start_gate)</rosparam>
      <param unless="$(arg estimator)" name="ground_truth_as_frame" value="base_link"/>
      <param name="scene" value="$(arg scene)"/>
      <param if="$(eval arg('wind_speed_mps') != '')" name="wind_speed_mps" value="$(arg wind_speed_mps)" type="double"/>
      <param if="$(eval arg('wind_direction_deg') != '')" name="wind_direction_deg" value="$(arg wind_direction_deg)" type="double"/>
      <param if="$(eval arg('canopy_gps') != '')" name="gps_canopy" type="bool" value="$(arg canopy_gps)"/>
    </node>
    <node pkg="agri_fly" type="controller" name="controller" output="screen" required="$(arg sim_required)">
      <param name="config" value="$(arg controller_config)"/>
      <param name="airframe_urdf" value="$(find agri_fly)/models/$(arg airframe).urdf"/>
      <param unless="$(arg estimator)" name="odometry_topic" value="ground_truth/odometry"/>
    </node>
    <node if="$(arg estimator)" pkg="agri_fly" type="state_estimator" name="state_estimator" output="screen"
          required="$(arg sim_required)">
      <param name="config" value="$(arg estimator_config)"/>
      <param name="sensors_config" value="$(arg sensors_config)"/>
      <rosparam if="$(eval arg('initial_position') != '')" param="initial_position_m" subst_value="true">$(arg initial_position)</rosparam>
      <param if="$(eval arg('initial_yaw') != '')" name="initial_yaw_rad" value="$(arg initial_yaw)"/>
      <param name="mission" value="$(arg mission)"/>
    </node>
  </group>

  <!-- One nodelet, one thread: the same nodes, topics and parameters (under vehicle/<node>/). -->
  <group if="$(arg nodelets)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="$(arg sim_required)"/>
    <node pkg="nodelet" type="nodelet" name="vehicle" args="load agri_fly/Vehicle $(arg manager)" output="screen"
          required="$(arg sim_required)">
      <param name="estimator" value="$(arg estimator)"/>
      <param name="quadcopter_sim/config" value="$(arg sim_config)"/>
      <param name="quadcopter_sim/sensors_config" value="$(arg sensors_config)"/>
      <param name="quadcopter_sim/airframe_urdf" value="$(find agri_fly)/models/$(arg airframe).urdf"/>
      <param name="quadcopter_sim/seed" value="$(arg seed)"/>
      <rosparam if="$(eval arg('initial_position') != '')" param="quadcopter_sim/initial_position_m" subst_value="true">$(arg initial_position)</rosparam>
      <param if="$(eval arg('initial_yaw') != '')" name="quadcopter_sim/initial_yaw_rad" value="$(arg initial_yaw)"/>
      <param name="quadcopter_sim/mission" value="$(arg mission)"/>
      <rosparam if="$(eval arg('initial_position') != '')" param="state_estimator/initial_position_m" subst_value="true">$(arg initial_position)</rosparam>
      <param if="$(eval arg('initial_yaw') != '')" name="state_estimator/initial_yaw_rad" value="$(arg initial_yaw)"/>
      <param name="state_estimator/mission" value="$(arg mission)"/>
      <rosparam param="quadcopter_sim/lockstep_enabled" subst_value="true">$(arg lockstep)</rosparam>
      <param name="quadcopter_sim/real_time_factor" value="$(arg real_time_factor)"/>
      <rosparam param="quadcopter_sim/lockstep_requirements" subst_value="true">$(arg lockstep_requirements)</rosparam>
      <rosparam param="quadcopter_sim/start_gate" subst_value="true">$(arg start_gate)</rosparam>
      <param unless="$(arg estimator)" name="quadcopter_sim/ground_truth_as_frame" value="base_link"/>
      <param name="quadcopter_sim/scene" value="$(arg scene)"/>
      <param if="$(eval arg('wind_speed_mps') != '')" name="quadcopter_sim/wind_speed_mps" value="$(arg wind_speed_mps)" type="double"/>
      <param if="$(eval arg('wind_direction_deg') != '')" name="quadcopter_sim/wind_direction_deg" value="$(arg wind_direction_deg)" type="double"/>
      <param if="$(eval arg('canopy_gps') != '')" name="quadcopter_sim/gps_canopy" type="bool" value="$(arg canopy_gps)"/>
      <param name="controller/config" value="$(arg controller_config)"/>
      <param name="controller/airframe_urdf" value="$(find agri_fly)/models/$(arg airframe).urdf"/>
      <param unless="$(arg estimator)" name="controller/odometry_topic" value="ground_truth/odometry"/>
      <param name="state_estimator/config" value="$(arg estimator_config)"/>
      <param name="state_estimator/sensors_config" value="$(arg sensors_config)"/>
    </node>
  </group>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <!-- no warning about base_link's inertia at every start (the file says why) -->
    <env name="ROSCONSOLE_CONFIG_FILE" value="$(find agri_fly)/config/robot_state_publisher.rosconsole"/>
  </node>
</launch>
