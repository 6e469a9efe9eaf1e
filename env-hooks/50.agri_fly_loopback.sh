# agri_fly: ROS on loopback unless the user chose an address. Without ROS_IP or ROS_HOSTNAME,
# roscpp and rospy bind to every interface and the master is reachable from the LAN; with a
# loopback address they bind to 127.0.0.1 only. To reach other machines set ROS_IP (or
# ROS_HOSTNAME) to this machine's LAN address before sourcing setup.bash (docs/configuration.md,
# "Network").
if [ -z "${ROS_IP:-}" ] && [ -z "${ROS_HOSTNAME:-}" ]; then
  export ROS_IP=127.0.0.1
fi
