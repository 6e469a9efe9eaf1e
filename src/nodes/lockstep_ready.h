#pragma once
// Start-up handshake for lockstep: until a node has received its first input it announces
// itself on `lockstep/ack` (source = its name, stamp 0) every half second, so the simulator's start
// gate can wait until every participant is up and subscribed before the first step.
#include <agri_fly/LockstepAck.h>
#include <ros/ros.h>

#include <functional>
#include <string>

namespace agri_fly {

class LockstepReadyAnnouncer {
 public:
  /// `connected`, if given, must hold before announcing (e.g. "my subscriber has found its publisher"),
  /// so the simulator cannot start before this node receives its first message.
  LockstepReadyAnnouncer(ros::NodeHandle nh, std::string source, std::function<bool()> connected = {})
      : source_(std::move(source)), connected_(std::move(connected)) {
    pub_ = nh.advertise<agri_fly::LockstepAck>("lockstep/ack", 10);
    timer_ = nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { announce(); });
  }
  /// Call when the first input has arrived: the simulator is running, no more announcements.
  void stop() {
    if (timer_.hasStarted()) timer_.stop();
  }

 private:
  void announce() {
    if (connected_ && !connected_()) return;
    agri_fly::LockstepAck ack;
    ack.source = source_;  // stamp 0: "ready", never a frame acknowledgement of another source
    pub_.publish(ack);
  }
  std::string source_;
  std::function<bool()> connected_;
  ros::Publisher pub_;
  ros::WallTimer timer_;
};

}  // namespace agri_fly
