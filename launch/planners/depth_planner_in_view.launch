<!-- The depth planner with near_field_sphere_in_fov: beyond the start region the whole planning
     sphere stays inside the camera's view in the near field too (docs/planner.md, "Unseen space").
     config/planner.yaml has it on, so this is depth_planner whatever a planner_config says.
     As every planner launch: gets `planner` (its name) and `seed`. -->
<launch>
  <arg name="planner" default="depth_planner_in_view"/>
  <arg name="seed" default="1"/>
  <arg name="config" default="$(find agri_fly)/config/planner.yaml"/>
  <include file="$(find agri_fly)/launch/planners/depth_planner.launch">
    <arg name="planner" value="$(arg planner)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="near_field_sphere_in_fov" value="true"/>
  </include>
</launch>
