<library path="lib/libagri_fly_nodelets">
  <class name="agri_fly/QuadcopterSim" type="agri_fly::QuadcopterSimNodelet" base_class_type="nodelet::Nodelet">
    <description>quadcopter_sim as a nodelet (same topics and parameters)</description>
  </class>
  <class name="agri_fly/Controller" type="agri_fly::ControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>controller as a nodelet (same topics and parameters)</description>
  </class>
  <class name="agri_fly/StateEstimator" type="agri_fly::StateEstimatorNodelet" base_class_type="nodelet::Nodelet">
    <description>state_estimator as a nodelet (same topics and parameters)</description>
  </class>
  <class name="agri_fly/Vehicle" type="agri_fly::VehicleNodelet" base_class_type="nodelet::Nodelet">
    <description>quadcopter_sim + state_estimator + controller in one thread (fastest lockstep)</description>
  </class>
</library>
