<!-- Example alternative planner (scripts/straight_line_planner): straight at the goal, no
     obstacle avoidance. Shows the planner contract; start with planner:=straight_line. -->
<launch>
  <arg name="planner" default="straight_line"/>
  <arg name="seed" default="1"/>
  <node pkg="agri_fly" type="straight_line_planner" name="$(arg planner)" output="screen" required="true">
    <param name="name" value="$(arg planner)"/>
    <remap from="camera/depth/camera_info" to="front/depth/camera_info"/>
  </node>
</launch>
