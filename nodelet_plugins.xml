<library path="lib/libagri_fly_nodelets">
  <class name="agri_fly/QuadcopterSim" type="agri_fly::QuadcopterSimNodelet" base_class_type="nodelet::Nodelet">
    <description>quadcopter_sim as a nodelet (same topics and parameters)</description>
  </class>
</library>
