<!-- The default planner: depth-image pyramid planner (docs/planner.md) on the front depth camera.
     A planner launch file gets: namespace-relative topics, the arg `planner` (its name, used as
     the `source` of its trajectories and in lockstep acknowledgements) and `seed`. -->
<launch>
  <arg name="planner" default="depth_planner"/>
  <arg name="seed" default="1"/>
  <arg name="config" default="$(find agri_fly)/config/planner.yaml"/>
  <arg name="vehicle_radius" default="0.375" doc="planning sphere [m]: the airframe's collision radius with a margin"/>
  <arg name="near_field_sphere_in_fov" default="" doc="true/false: overrides the config's near_field_sphere_in_fov (empty: the config's)"/>
  <node pkg="agri_fly" type="depth_planner" name="$(arg planner)" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="camera_frame" value="front_optical"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="vehicle_radius_m" value="$(arg vehicle_radius)"/>
    <param if="$(eval arg('near_field_sphere_in_fov') != '')" name="near_field_sphere_in_fov" type="bool"
           value="$(arg near_field_sphere_in_fov)"/>
    <remap from="camera/depth/image" to="front/depth/image"/>
    <remap from="camera/depth/camera_info" to="front/depth/camera_info"/>
  </node>
</launch>
