<!-- Included by agri_fly's mission launches as planner_launch. It receives exactly these two
     arguments (declare both, or roslaunch stops with "unused args"):
       planner  the name given as planner:=; the node MUST be named after it, because the
                simulator's lockstep waits for acknowledgements from "<planner>",
                "<planner>/goal" and "controller/<planner>"
       seed     the run's seed (unused here: this planner draws nothing at random)
     The mission's file is on the parameter server as <planner>/mission (~mission in the node). -->
<launch>
  <arg name="planner" default="my_planner"/>
  <arg name="seed" default="1"/>
  <node pkg="my_planner" type="my_planner" name="$(arg planner)" output="screen" required="true">
    <param name="stop_distance_m" value="1.0"/>
    <remap from="camera/depth/image" to="front/depth/image"/>
  </node>
</launch>
