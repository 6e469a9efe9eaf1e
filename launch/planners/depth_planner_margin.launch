<!-- The depth planner with RAPPIDS' near-field rule (near_field_sphere_in_fov off): in the near
     field only the sphere's centre must stay in the view widened by near_field_margin_m, so the
     sphere may reach into space the camera does not see (docs/planner.md, "Unseen space"). For
     comparisons; the missions fly the in-view rule. As every planner launch: gets `planner` (its
     name) and `seed`. -->
<launch>
  <arg name="planner" default="depth_planner_margin"/>
  <arg name="seed" default="1"/>
  <arg name="config" default="$(find agri_fly)/config/planner.yaml"/>
  <include file="$(find agri_fly)/launch/planners/depth_planner.launch">
    <arg name="planner" value="$(arg planner)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="near_field_sphere_in_fov" value="false"/>
  </include>
</launch>
