// The nodes as nodelets: the same classes, topics and parameters as the stand-alone processes,
// loaded into one nodelet manager so that lockstep messages pass as pointers instead of through
// sockets (launch with nodelets:=true). Each nodelet keeps its own single-threaded callback queue.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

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

}  // namespace agri_fly

PLUGINLIB_EXPORT_CLASS(agri_fly::QuadcopterSimNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(agri_fly::ControllerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(agri_fly::StateEstimatorNodelet, nodelet::Nodelet)
