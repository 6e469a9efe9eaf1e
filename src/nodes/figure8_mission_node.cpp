// figure8_mission: the figure-8 demo. Publishes the whole flight as one trajectory, records the
// ground truth, and when the vehicle has landed writes the run's report and ground-truth CSV and
// exits (a required node, so the launch ends with it).
#include <agri_fly/LockstepAck.h>
#include <agri_fly/Trajectory.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "agri_fly/common/tick_clock.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/dynamics/airframe.h"
#include "agri_fly/mission/figure8.h"
#include "agri_fly/mission/flight_log.h"
#include "lockstep_ready.h"
#include "ros_conversions.h"
#include "startup_failure.h"

namespace agri_fly {
namespace {

class Figure8Mission {
 public:
  Figure8Mission(ros::NodeHandle nh, ros::NodeHandle pnh) {
    const Figure8Config config = loadFigure8Config(YamlReader::fromFile(ros_conversions::requiredParam(pnh, "config")));
    params_ = config.flight;
    time_limit_s_ = config.time_limit_s;
    const AirframeParams airframe = loadAirframeUrdf(ros_conversions::requiredParam(pnh, "airframe_urdf"));
    std::vector<double> start{0, 0, 0};
    pnh.getParam("initial_position_m", start);
    params_.start_m = Eigen::Vector3d(start.at(0), start.at(1), airframe.landing_gear_height_m);
    run_dir_ = ros_conversions::runRootParam(pnh, "run_dir");
    trajectory_ = makeFigure8Trajectory(params_);
    trajectory_pub_ = nh.advertise<agri_fly::Trajectory>("trajectory", 1, /*latch=*/true);
    trajectory_pub_.publish(ros_conversions::toTrajectoryMsg(trajectory_, ros::Time(0), "world", "figure8"));
    // The reference as a path for rviz.
    path_pub_ = nh.advertise<nav_msgs::Path>("trajectory/path", 1, /*latch=*/true);
    nav_msgs::Path path;
    path.header.frame_id = "world";
    for (double t = trajectory_.startTime(); t <= trajectory_.endTime(); t += 0.05) {
      geometry_msgs::PoseStamped pose;
      pose.header.frame_id = "world";
      pose.header.stamp = ros::Time(t);
      pose.pose.position = ros_conversions::toPoint(trajectory_.evaluate(t).position_m);
      pose.pose.orientation.w = 1.0;
      path.poses.push_back(pose);
    }
    path_pub_.publish(path);
    odom_sub_ = nh.subscribe("ground_truth/odometry", 0,  // unbounded: a lagging recorder must not drop samples
                             &Figure8Mission::onOdometry, this,
                             ros::TransportHints().tcpNoDelay());
    // Part of the simulator's start gate: ready once the ground truth is connected, so no sample is lost.
    ack_pub_ = nh.advertise<agri_fly::LockstepAck>("lockstep/ack", 100);
    ready_ = std::make_unique<LockstepReadyAnnouncer>(nh, "figure8_mission",
                                                      [this] { return odom_sub_.getNumPublishers() > 0; });
    ROS_INFO("figure8_mission: %zu segments, %.1f s; run folder %s", trajectory_.segments().size(),
             trajectory_.duration(), run_dir_.c_str());
  }

  bool done() const { return done_; }
  int exitCode() const { return exit_code_; }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    if (done_) return;
    if (samples_.empty()) {
      first_wall_ = ros::WallTime::now();
      ready_->stop();
    }
    FlightSample s;
    s.stamp_s = msg->header.stamp.toSec();
    s.state = ros_conversions::fromOdometry(*msg);
    samples_.push_back(s);
    // Tell the simulator how far the recording has got (10 Hz), so a lockstep requirement can keep
    // it from running more than a bounded time ahead of this recorder: no sample is ever dropped.
    if (recorder_clock_.fires(10.0, recorder_clock_.toTick(s.stamp_s))) {
      agri_fly::LockstepAck ack;
      ack.header.stamp = msg->header.stamp;
      ack.source = "figure8_mission/recorded";
      ack_pub_.publish(ack);
    }
    const bool after_end = s.stamp_s > trajectory_.endTime() + 0.5;
    const bool resting = s.state.position_m.z() < params_.start_m.z() + 0.02 && s.state.velocity_mps.norm() < 0.05;
    if (after_end && resting) finish(true, "landed");
    else if (s.stamp_s > time_limit_s_) finish(false, "time limit reached before landing");
  }

  void finish(bool success, const std::string& reason) {
    done_ = true;
    const double fig_start = params_.start_time_s + params_.takeoff_duration_s + params_.hover_duration_s;
    const TrackingStats figure8 = trackingStats(samples_, trajectory_, fig_start, fig_start + figure8Duration_s(params_));
    const TrackingStats whole = trackingStats(samples_, trajectory_, params_.start_time_s, trajectory_.endTime());
    nlohmann::json report = {
        {"success", success},
        {"reason", reason},
        {"duration_s", samples_.empty() ? 0.0 : samples_.back().stamp_s},
        {"path_length_m", pathLength_m(samples_)},
        {"figure8_rmse_m", figure8.rmse_m},
        {"figure8_max_error_m", figure8.max_error_m},
        {"flight_rmse_m", whole.rmse_m},
        {"samples", samples_.size()},
        {"peak_speed_mps", params_.peak_speed_mps},
        // Simulated over wall time between the first and the last sample this node received.
        {"real_time_factor", (samples_.back().stamp_s - samples_.front().stamp_s) /
                                 std::max(1e-9, (ros::WallTime::now() - first_wall_).toSec())},
    };
    writeFlightCsv(run_dir_ + "/ground_truth.csv", samples_);
    writeFileAtomically(run_dir_ + "/report.json", report.dump(2) + "\n");
    ROS_INFO("figure8_mission: %s (%s); figure-8 RMSE %.3f m, max %.3f m; report %s/report.json",
             success ? "success" : "FAILED", reason.c_str(), figure8.rmse_m, figure8.max_error_m, run_dir_.c_str());
    exit_code_ = success ? 0 : 1;
  }

  Figure8Params params_;
  double time_limit_s_ = 60.0;
  std::string run_dir_;
  PolynomialTrajectory trajectory_;
  ros::Publisher trajectory_pub_, path_pub_;
  ros::Subscriber odom_sub_;
  std::vector<FlightSample> samples_;
  ros::WallTime first_wall_;
  std::unique_ptr<LockstepReadyAnnouncer> ready_;
  ros::Publisher ack_pub_;
  TickClock recorder_clock_{0.002};
  bool done_ = false;
  int exit_code_ = 0;
};

}  // namespace
}  // namespace agri_fly

int main(int argc, char** argv) {
  ros::init(argc, argv, "figure8_mission");
  ros::NodeHandle nh, pnh("~");
  try {
    agri_fly::Figure8Mission mission(nh, pnh);
    while (ros::ok() && !mission.done()) ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
    return mission.exitCode();
  } catch (const std::exception& e) {
    ROS_FATAL("figure8_mission: %s", e.what());
    return agri_fly::startupFailure();
  }
}
