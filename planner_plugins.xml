<library path="lib/libagri_fly_planner_plugins">
  <class name="agri_fly/Replanner" type="agri_fly::Replanner" base_class_type="agri_fly::Planner">
    <description>The built-in planner: the depth-pyramid planner with yaw policy and recovery (the default).</description>
  </class>
  <class name="agri_fly/LinePlanner" type="agri_fly::LinePlanner" base_class_type="agri_fly::Planner">
    <description>Example: straight at the goal when the depth image proves the line free, else brake.</description>
  </class>
</library>
