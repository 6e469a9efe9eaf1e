// The nodes as nodelets: the same classes, topics and parameters as the stand-alone processes,
// loaded into one nodelet manager so that lockstep messages pass as pointers instead of through
// sockets (launch with nodelets:=true). Each nodelet keeps its own single-threaded callback queue.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "startup_failure.h"

#include <memory>
#include <thread>

#include "controller_node.h"
#include "quadcopter_sim.h"
#include "state_estimator_node.h"

namespace agri_fly {

class QuadcopterSimNodelet : public nodelet::Nodelet {
 public:
  ~QuadcopterSimNodelet() override {
    if (node_) node_->requestStop();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    try {
      node_ = std::make_unique<sim_node::QuadcopterSimNode>(getNodeHandle(), getPrivateNodeHandle(),
                                                            sim_node::loadConfig(getPrivateNodeHandle()));
    } catch (const std::exception& e) {
      NODELET_FATAL("quadcopter_sim: %s", e.what());
      agri_fly::startupFailure();  // lingers: roslaunch may still be starting other nodes
      ros::shutdown();
      return;
    }
    // The simulator drives time itself: it runs in its own thread, not in the manager's callbacks.
    thread_ = std::thread([this] {
      if (node_->run() != 0) ros::shutdown();
    });
  }

  std::unique_ptr<sim_node::QuadcopterSimNode> node_;
  std::thread thread_;
};

class ControllerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      // getNodeHandle() callbacks of one nodelet never run concurrently, as in the process.
      node_ = std::make_unique<controller_node::ControllerNode>(getNodeHandle(), getPrivateNodeHandle(),
                                                                controller_node::loadConfig(getPrivateNodeHandle()));
    } catch (const std::exception& e) {
      NODELET_FATAL("controller: %s", e.what());
      ros::shutdown();
    }
  }
  std::unique_ptr<controller_node::ControllerNode> node_;
};

class StateEstimatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<estimator_node::StateEstimatorRos>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("state_estimator: %s", e.what());
      ros::shutdown();
    }
  }
  std::unique_ptr<estimator_node::StateEstimatorRos> node_;
};

// The simulator, the estimator (optional) and the controller in one nodelet and one thread: their
// callbacks share the simulator's queue, so a lockstep tick (IMU -> estimate -> command) passes
// pointers without waking another thread. Parameters: ~quadcopter_sim/*, ~state_estimator/*,
// ~controller/*, and ~estimator (bool, default true). Topics as for the separate nodes.
class VehicleNodelet : public nodelet::Nodelet {
 public:
  ~VehicleNodelet() override {
    if (sim_) sim_->requestStop();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    try {
      ros::NodeHandle nh = getNodeHandle();
      ros::NodeHandle pnh = getPrivateNodeHandle();
      ros::NodeHandle sim_pnh(pnh, "quadcopter_sim");
      sim_ = std::make_unique<sim_node::QuadcopterSimNode>(nh, sim_pnh, sim_node::loadConfig(sim_pnh));
      ros::NodeHandle shared(nh), estimator_pnh(pnh, "state_estimator"), controller_pnh(pnh, "controller");
      for (ros::NodeHandle* h : {&shared, &estimator_pnh, &controller_pnh}) h->setCallbackQueue(sim_->inputQueue());
      bool with_estimator = true;
      pnh.param("estimator", with_estimator, true);
      if (with_estimator) estimator_ = std::make_unique<estimator_node::StateEstimatorRos>(shared, estimator_pnh);
      controller_ = std::make_unique<controller_node::ControllerNode>(shared, controller_pnh,
                                                                      controller_node::loadConfig(controller_pnh));
    } catch (const std::exception& e) {
      NODELET_FATAL("vehicle: %s", e.what());
      agri_fly::startupFailure();  // lingers: roslaunch may still be starting other nodes
      ros::shutdown();
      return;
    }
    thread_ = std::thread([this] {
      if (sim_->run() != 0) ros::shutdown();
    });
  }

  std::unique_ptr<sim_node::QuadcopterSimNode> sim_;
  std::unique_ptr<estimator_node::StateEstimatorRos> estimator_;
  std::unique_ptr<controller_node::ControllerNode> controller_;
  std::thread thread_;
};

}  // namespace agri_fly

PLUGINLIB_EXPORT_CLASS(agri_fly::QuadcopterSimNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(agri_fly::VehicleNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(agri_fly::ControllerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(agri_fly::StateEstimatorNodelet, nodelet::Nodelet)
