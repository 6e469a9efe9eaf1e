// mission_manager: runs a mission file (config/missions/*.json or the original CSV). At every
// mission tick it decides from inputs matched by exact stamp (the estimate of that tick, the
// planner diagnostics of the frames before it), publishes the planner goal and, for take-off and
// landing, the trajectory, and at the end writes report.json / report.md into the run folder and
// exits (a required node: the launch ends with it).
#include <agri_fly/Clearance.h>
#include <agri_fly/Collision.h>
#include <agri_fly/EstimatorStatus.h>
#include <agri_fly/MissionStatus.h>
#include <agri_fly/PlannerDiagnostics.h>
#include <agri_fly/Trajectory.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>

#include <signal.h>

#include <csignal>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "agri_fly/common/atomic_file.h"
#include "agri_fly/common/tick_clock.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/dynamics/airframe.h"
#include "agri_fly/mission/estimator_health_source.h"
#include "agri_fly/mission/flight_log.h"
#include "agri_fly/mission/mission_manager.h"
#include "agri_fly/mission/mission_manager_config.h"
#include "agri_fly/mission/mission_report.h"
#include "agri_fly/mission/mission_scene_check.h"
#include "agri_fly/mission/mission_spec.h"
#include "lockstep_ready.h"
#include "node_watch.h"
#include "scene_param.h"
#include "ros_conversions.h"
#include "startup_failure.h"

namespace agri_fly {
namespace {

class MissionManagerNode {
 public:
  MissionManagerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : ready_(nh, "mission_manager", [this] { return inputsConnected(); }),
        spec_(loadMissionFile(ros_conversions::requiredParam(pnh, "mission"))),
        config_(loadMissionManagerConfig(YamlReader::fromFile(ros_conversions::requiredParam(pnh, "config")),
                           ros_conversions::loadTimingContractParam())),
        manager_(spec_, withAirframe(config_.manager, pnh)),
        run_dir_(ros_conversions::runRootParam(pnh, "run_dir")),
        watch_(pnh.param("watch_nodes", std::vector<std::string>{})) {
    checkAgainstScene(pnh);
    const auto hints = ros::TransportHints().tcpNoDelay();
    goal_pub_ = nh.advertise<geometry_msgs::PoseStamped>("mission/goal", 10);
    trajectory_pub_ = nh.advertise<agri_fly::Trajectory>("trajectory", 10);
    status_pub_ = nh.advertise<agri_fly::MissionStatus>("mission/status", 10, /*latch=*/true);
    path_pub_ = nh.advertise<nav_msgs::Path>("mission/flown_path", 1, /*latch=*/true);
    odometry_sub_ = nh.subscribe("odometry", 0, &MissionManagerNode::onOdometry, this, hints);
    status_sub_ = nh.subscribe("estimator/status", 0, &MissionManagerNode::onEstimatorStatus, this, hints);
    status_timer_ = nh.createWallTimer(ros::WallDuration(0.25), [this](const ros::WallTimerEvent&) { processReadyTicks(); });
    truth_sub_ = nh.subscribe("ground_truth/odometry", 0, &MissionManagerNode::onTruth, this, hints);
    diagnostics_sub_ = nh.subscribe("planner/diagnostics", 0, &MissionManagerNode::onDiagnostics, this, hints);
    collision_sub_ = nh.subscribe("collisions", 100, &MissionManagerNode::onCollision, this, hints);
    clearance_sub_ = nh.subscribe("ground_truth/clearance", 1000, &MissionManagerNode::onClearance, this, hints);
    fruits_sub_ = nh.subscribe("dataset/fruits_imaged", 10, &MissionManagerNode::onFruitsImaged, this);
    ROS_INFO("mission_manager: '%s', %zu waypoints, time limit %.0f s; run folder %s", spec_.name.c_str(),
             spec_.waypoints.size(), spec_.time_limit_s, run_dir_.c_str());
  }

  bool finished() const { return written_; }

  /// Writes the report once the mission is over and the ground truth up to its last tick is in
  /// (it comes on its own connection and may lag the estimate; without the wait the tail of
  /// ground_truth.csv would depend on timing). Call between callbacks.
  void writeReportWhenDue() {
    if (report_due_s_ < 0.0 || written_) return;
    const bool truth_in = !truth_.empty() && truth_.back().stamp_s >= report_due_s_ - 1e-9 &&
                          (clearance_sub_.getNumPublishers() == 0 || last_clearance_s_ >= report_due_s_ - 0.0101);
    if (!truth_in && std::chrono::steady_clock::now() < report_deadline_) return;
    if (!truth_in) ROS_WARN("mission_manager: ground truth up to %.3f s did not arrive; the log ends early", report_due_s_);
    while (!truth_.empty() && truth_.back().stamp_s > report_due_s_ + 1e-9) truth_.pop_back();
    failed_nodes_ = watch_.failed();  // e.g. scene_manager gone in flight: no success without it
    writeReport(report_due_s_);
  }
  int exitCode() const { return report_success_ ? 0 : 2; }

  /// The launch is going down before the mission ended (Ctrl-C, a required node died, a wall-clock
  /// time-out): the report says so, with everything measured up to the last tick.
  /// Before the first tick a report is written only if a watched node failed (it says which).
  void writeInterruptedReport() {
    if (written_) return;
    failed_nodes_ = watch_.failed();
    if (first_stamp_s_ < 0.0 && failed_nodes_.empty()) return;
    std::ostringstream why;
    why << "interrupted at " << last_tick_s_ << " s (" << missionPhaseName(manager_.phase())
        << "): the launch was shut down (Ctrl-C, a required node died, or a time-out) before the mission ended";
    interrupted_ = why.str();
    while (!truth_.empty() && truth_.back().stamp_s > last_tick_s_ + 1e-9) truth_.pop_back();
    writeReport(last_tick_s_);
  }


 private:
  static MissionManagerParams withAirframe(MissionManagerParams p, const ros::NodeHandle& pnh) {
    p.landing_gear_height_m = loadAirframeUrdf(ros_conversions::requiredParam(pnh, "airframe_urdf")).landing_gear_height_m;
    return p;
  }

  // With a `scene` parameter, waypoints off the ground or in the wood stop the mission before it
  // starts (ConfigError naming the mission file and the waypoint).
  void checkAgainstScene(const ros::NodeHandle& pnh) {
    const std::unique_ptr<Scene> scene = loadSceneParam(pnh, "mission_manager");
    if (!scene) return;
    std::string problem = checkMissionInScene(spec_, *scene, config_.scene_check);
    if (problem.empty() && config_.route) {
      // The route round the rows from the layout; a mission with no route is refused up front.
      std::vector<Eigen::Vector3d> inside;
      for (const MissionWaypoint& w : spec_.waypoints) inside.push_back(w.position_m);
      if (spec_.start) inside.push_back(spec_.start->position_m);
      auto route = std::make_shared<RoutePlanner>(sceneLayout(*scene, config_.route_params.clearance_m, inside),
                                                  config_.route_params);
      if (spec_.start) {
        const Eigen::Vector3d top = spec_.start->position_m + Eigen::Vector3d(0, 0, spec_.takeoff_altitude_m);
        problem = route->routeMission(spec_, top).problem;
      }
      manager_.setRoutePlanner(route);
    }
    if (!problem.empty()) {
      const auto colon = problem.find(": ");
      throw ConfigError(ros_conversions::requiredParam(pnh, "mission"), problem.substr(0, colon), problem.substr(colon + 2));
    }
  }

  void onClearance(const agri_fly::Clearance::ConstPtr& msg) {
    last_clearance_s_ = msg->header.stamp.toSec();
    if (report_due_s_ >= 0.0 && last_clearance_s_ > report_due_s_ + 1e-9) return;  // after the mission
    if (!std::isfinite(msg->clearance_m) || msg->clearance_m >= min_clearance_m_) return;
    min_clearance_m_ = msg->clearance_m;
    min_clearance_stamp_s_ = msg->header.stamp.toSec();
    min_clearance_part_ = msg->part_id;
  }

  // Ready for the simulator once the estimate is connected, and the estimator's status too when
  // anyone advertises it: every status from the first step on must arrive, or the health of the
  // first ticks would depend on when the connection came up.
  bool inputsConnected() const {
    if (odometry_sub_.getNumPublishers() == 0) return false;
    if (status_sub_.getNumPublishers() > 0) return true;
    ros::master::V_TopicInfo topics;
    if (!ros::master::getTopics(topics)) return false;
    for (const ros::master::TopicInfo& t : topics)
      if (t.name == status_sub_.getTopic()) return false;  // advertised, not connected yet
    return true;
  }

  void onEstimatorStatus(const agri_fly::EstimatorStatus::ConstPtr& msg) {
    status_track_.add(msg->header.stamp.toNSec(), static_cast<EstimatorHealth>(msg->status));
    processReadyTicks();
  }

  // Whether the estimator's health at the tick is known: its own verdict (estimator/status) needs
  // a status stamped at or after the tick; the fallback rule for an estimator without a status
  // topic needs only the estimate.
  bool estimatorHealthReady(const nav_msgs::Odometry& msg) {
    if (!health_source_chosen_) {
      // Chosen once, at the first tick: the start gate has waited for the status connection.
      use_status_ = status_sub_.getNumPublishers() > 0 || !status_track_.empty();
      health_source_chosen_ = true;
      ROS_INFO("mission_manager: estimator health from %s", use_status_ ? "estimator/status"
               : "the odometry covariance (nothing publishes estimator/status)");
    }
    const std::uint64_t stamp_ns = msg.header.stamp.toNSec();
    if (!use_status_ || status_track_.healthAt(stamp_ns)) return true;
    // The estimator reports at every stamp of its status schedule; a schedule that misses the
    // mission ticks would stall the lockstep, so after a while the newest report is taken.
    const auto now = std::chrono::steady_clock::now();
    if (status_wait_stamp_ns_ != stamp_ns) {
      status_wait_stamp_ns_ = stamp_ns;
      status_wait_since_ = now;
    }
    if (now - status_wait_since_ < std::chrono::seconds(5)) return false;
    ROS_WARN_THROTTLE(10.0, "mission_manager: no estimator/status stamped at or after the tick at %.3f s: using the "
                      "newest before it (the estimator's node.status_rate_hz must be a multiple of the timing "
                      "contract's mission_rate_hz)", msg.header.stamp.toSec());
    return true;
  }

  // The health of a tick that estimatorHealthReady has cleared; call once per tick, in order.
  EstimatorHealth estimatorHealth(const nav_msgs::Odometry& msg) {
    if (!use_status_) {
      const auto& c = msg.pose.covariance;
      return covariance_health_.update(std::sqrt(std::max({c[0], c[7], c[14]})));
    }
    const std::uint64_t stamp_ns = msg.header.stamp.toNSec();
    const EstimatorHealth health = status_track_.healthAt(stamp_ns).value_or(status_track_.latestAt(stamp_ns));
    status_track_.dropBefore(stamp_ns);
    return health;
  }

  void onFruitsImaged(const std_msgs::UInt32::ConstPtr& msg) { fruits_imaged_ = std::max(fruits_imaged_, msg->data); }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    ready_.stop();
    if (first_stamp_s_ < 0.0) {
      first_stamp_s_ = msg->header.stamp.toSec();
      first_wall_ = std::chrono::steady_clock::now();
    }
    const double t = msg->header.stamp.toSec();
    if (!clock_.fires(config_.manager.tick_rate_hz, clock_.toTick(t))) return;
    estimates_[msg->header.stamp.toNSec()] = msg;
    processReadyTicks();
  }

  void onDiagnostics(const agri_fly::PlannerDiagnostics::ConstPtr& msg) {
    diagnostics_[msg->header.stamp.toNSec()] = {msg->has_goal && msg->is_fallback, msg->behaviour};
    processReadyTicks();
  }

  void onCollision(const agri_fly::Collision::ConstPtr& msg) {
    ++collisions_;
    std::ostringstream what;
    what << msg->part_type << " (part " << msg->part_id << ", plant " << msg->plant_id << ")";
    last_collision_ = what.str();
  }

  void onTruth(const nav_msgs::Odometry::ConstPtr& msg) {
    FlightSample s;
    s.stamp_s = msg->header.stamp.toSec();
    s.state = ros_conversions::fromOdometry(*msg);
    truth_.push_back(s);
    // The flown path for rviz, 10 poses a second.
    if (flown_path_.poses.empty() || s.stamp_s - flown_path_.poses.back().header.stamp.toSec() >= 0.1) {
      geometry_msgs::PoseStamped pose;
      pose.header = msg->header;
      pose.pose = msg->pose.pose;
      flown_path_.header.frame_id = msg->header.frame_id;
      flown_path_.header.stamp = msg->header.stamp;
      flown_path_.poses.push_back(pose);
      if (flown_path_.poses.size() % 10 == 0) path_pub_.publish(flown_path_);
    }
  }

  // The planner frames whose diagnostics a tick at t must have seen: those at least the goal
  // latency older (the planner has acknowledged the goal of t - goal latency by then).
  bool diagnosticsReady(double t) {
    if (config_.planner_rate_hz <= 0.0) return true;
    const TickClock frames(config_.frame_tick_s);
    const std::int64_t due = frames.toTick(t - config_.goal_latency_s);
    if (due < 0) return true;
    // The newest frame tick <= due.
    std::int64_t n = static_cast<std::int64_t>(std::floor(frames.toSeconds(due) * config_.planner_rate_hz)) + 1;
    while (n >= 0 && frames.eventTick(config_.planner_rate_hz, n) > due) --n;
    if (n < 0) return true;
    const std::int64_t frame_tick = frames.eventTick(config_.planner_rate_hz, n);
    const std::uint64_t stamp_ns = static_cast<std::uint64_t>(std::llround(frames.toSeconds(frame_tick) * 1e9));
    const auto it = diagnostics_.find(stamp_ns);
    if (it == diagnostics_.end()) return false;
    // Count fallbacks over every frame up to this one, once each, in stamp order.
    for (auto d = diagnostics_.begin(); d != diagnostics_.end() && d->first <= stamp_ns;) {
      consecutive_fallbacks_ = d->second.fallback ? consecutive_fallbacks_ + 1 : 0;
      if (d->second.fallback) ++fallback_frames_;
      if (!d->second.behaviour.empty() && d->second.behaviour != "plan" && d->second.behaviour != "idle")
        ++behaviour_frames_[d->second.behaviour];
      planner_exhausted_ = planner_exhausted_ || d->second.behaviour == "exhausted";
      d = diagnostics_.erase(d);
    }
    return true;
  }

  void processReadyTicks() {
    while (!estimates_.empty() && report_due_s_ < 0.0) {
      const auto& [stamp_ns, msg] = *estimates_.begin();
      const double t = msg->header.stamp.toSec();
      // The estimator's status first: diagnosticsReady consumes what it has counted.
      if (!estimatorHealthReady(*msg)) return;  // its status will come (one at every mission tick)
      if (!diagnosticsReady(t)) return;  // its planner answers will come (lockstep contract)
      MissionInputs in;
      in.stamp_s = t;
      in.estimate = ros_conversions::fromOdometry(*msg);
      in.height_stddev_m = std::sqrt(std::max(0.0, msg->pose.covariance[14]));  // z variance (REP 103 order)
      in.health = estimatorHealth(*msg);
      in.collisions = collisions_;
      in.last_collision = last_collision_;
      in.consecutive_planner_fallbacks = consecutive_fallbacks_;
      in.planner_exhausted = planner_exhausted_;
      const MissionCommand c = manager_.tick(in);
      last_tick_s_ = t;
      publish(c, msg->header.stamp);
      estimates_.erase(estimates_.begin());
      if (manager_.finished()) {
        report_due_s_ = t;
        report_deadline_ = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      }
    }
  }

  void publish(const MissionCommand& c, const ros::Time& stamp) {
    geometry_msgs::PoseStamped goal;
    goal.header.stamp = stamp;
    goal.header.frame_id = "world";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    goal.pose.position = c.goal_m ? ros_conversions::toPoint(*c.goal_m) : ros_conversions::toPoint({nan, nan, nan});
    goal.pose.orientation.w = 1.0;
    if (c.goal_yaw_rad) {
      goal.pose.orientation.w = std::cos(0.5 * *c.goal_yaw_rad);
      goal.pose.orientation.z = std::sin(0.5 * *c.goal_yaw_rad);
    }
    goal_pub_.publish(goal);
    agri_fly::MissionStatus status;
    status.header.stamp = stamp;
    status.phase = missionPhaseName(c.phase);
    status.waypoint_index = c.waypoint_index;
    status.waypoints_reached = manager_.waypointsReached();
    status.waypoints_total = static_cast<int>(spec_.waypoints.size());
    status.capture = c.capture;
    if (c.capture) status.capture_cameras = spec_.record_cameras;
    status.text = c.status;
    if (status.text != last_status_text_) {
      ROS_INFO("mission_manager: %.1f s: %s", stamp.toSec(), status.text.c_str());
      last_status_text_ = status.text;
    }
    status_pub_.publish(status);
    // The trajectory last: once the controller has acknowledged it (the simulator waits for that),
    // the status of this tick has been sent too, so the renderer may wait for it (capture).
    // Every tick answers with a trajectory message (empty: no change), so lockstep can wait for it.
    agri_fly::Trajectory traj = c.trajectory ? ros_conversions::toTrajectoryMsg(*c.trajectory, stamp, "world", "mission_manager")
                                             : agri_fly::Trajectory();
    traj.header.stamp = stamp;
    traj.header.frame_id = "world";
    traj.source = "mission_manager";
    trajectory_pub_.publish(traj);
  }

  void writeReport(double t) {
    MissionRunRecord run;
    run.end_s = t;
    run.first_stamp_s = first_stamp_s_;
    // Simulated over wall time from the first estimate to now: how fast the whole system ran.
    if (first_stamp_s_ >= 0.0)
      run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - first_wall_).count();
    run.interrupted = interrupted_;
    run.failed_nodes = failed_nodes_;
    for (const auto& [name, what] : failed_nodes_) ROS_ERROR("mission_manager: %s %s", name.c_str(), what.c_str());
    run.collisions = collisions_;
    run.planner_fallback_frames = fallback_frames_;
    run.planner_behaviour_frames = behaviour_frames_;
    run.path_length_m = pathLength_m(truth_);
    run.min_clearance_m = min_clearance_m_;
    run.min_clearance_time_s = min_clearance_stamp_s_;
    run.min_clearance_part_id = min_clearance_part_;
    run.fruits_imaged = fruits_imaged_;
    const MissionReport report = composeMissionReport(spec_, missionOutcome(manager_), run);
    writeFlightCsv(run_dir_ + "/ground_truth.csv", truth_);
    writeFileAtomically(run_dir_ + "/report.json", missionReportJson(report));
    writeFileAtomically(run_dir_ + "/report.md", missionReportMarkdown(report));
    ROS_INFO("mission_manager: %s; report %s/report.json", report.success ? "success" : "FAILED", run_dir_.c_str());
    written_ = true;
    report_success_ = report.success;
  }

  LockstepReadyAnnouncer ready_;  // the simulator's start gate waits for "mission_manager"
  MissionSpec spec_;
  MissionManagerConfig config_;
  MissionManager manager_;
  std::string run_dir_;
  NodeWatch watch_;  // the nodes the mission depends on (~watch_nodes)
  std::map<std::string, std::string> failed_nodes_;
  TickClock clock_{0.001};
  ros::Publisher goal_pub_, trajectory_pub_, status_pub_, path_pub_;
  nav_msgs::Path flown_path_;
  ros::Subscriber odometry_sub_, status_sub_, truth_sub_, diagnostics_sub_, collision_sub_, clearance_sub_, fruits_sub_;
  std::map<std::uint64_t, nav_msgs::Odometry::ConstPtr> estimates_;
  struct FrameAnswer {
    bool fallback = false;
    std::string behaviour;
  };
  std::map<std::uint64_t, FrameAnswer> diagnostics_;  // by frame stamp
  int fallback_frames_ = 0;
  std::map<std::string, int> behaviour_frames_;  // frames per recovery behaviour (brake, scan, ...)
  bool planner_exhausted_ = false;
  std::vector<FlightSample> truth_;
  int collisions_ = 0;
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  double min_clearance_stamp_s_ = -1.0;
  std::uint32_t min_clearance_part_ = 0;
  std::uint32_t fruits_imaged_ = 0;
  double first_stamp_s_ = -1.0;
  double last_tick_s_ = 0.0;      // the newest mission tick [s]
  std::string interrupted_;       // why the report was written before the mission ended
  std::chrono::steady_clock::time_point first_wall_;  // distinct fruits annotated in the dataset (renderer)
  std::string last_collision_;
  int consecutive_fallbacks_ = 0;
  CovarianceHealthRule covariance_health_;  // for an estimator without estimator/status
  EstimatorStatusTrack status_track_;
  bool health_source_chosen_ = false, use_status_ = false;
  std::uint64_t status_wait_stamp_ns_ = 0;
  std::chrono::steady_clock::time_point status_wait_since_;
  ros::WallTimer status_timer_;  // a tick waiting for a status that never comes is taken up anyway
  bool written_ = false;
  bool report_success_ = false;
  double report_due_s_ = -1.0;
  double last_clearance_s_ = -1.0;  // the mission's last tick, once it is over [s]
  std::chrono::steady_clock::time_point report_deadline_;
  std::string last_status_text_;
};

}  // namespace
}  // namespace agri_fly

namespace agri_fly {
namespace {

// The end of a mission ends the launch. A renderer writing a dataset says on the latched
// dataset/closed when its files are complete; leaving before that would have roslaunch kill it
// mid-write. Waits at most `timeout_s` (wall).
void waitForDataset(const ros::Subscriber& sub, const bool& closed, double timeout_s) {
  if (sub.getNumPublishers() == 0) return;
  ROS_INFO("mission_manager: waiting for the renderer to complete the dataset");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (ros::ok() && !closed && std::chrono::steady_clock::now() < deadline) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
  }
  if (!closed) ROS_WARN("mission_manager: the renderer did not report its dataset complete within %.0f s", timeout_s);
}

// A required node that exits makes roslaunch print "REQUIRED process has died" even on success.
// Under roslaunch, a mission that succeeded instead asks its parent to shut down as Ctrl-C does
// (every node gets SIGINT, a bag is closed) and exits when its turn comes.
bool askRoslaunchToShutDown() {
  const pid_t parent = ::getppid();
  std::ifstream cmdline("/proc/" + std::to_string(parent) + "/cmdline");
  std::string args((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
  if (args.find("/roslaunch") == std::string::npos) return false;
  if (::kill(parent, SIGINT) != 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (ros::ok() && std::chrono::steady_clock::now() < deadline) ros::WallDuration(0.05).sleep();
  return true;
}

}  // namespace
}  // namespace agri_fly

int main(int argc, char** argv) {
  // Our own SIGINT handler (roscpp's does only the shutdown request): it also marks when the launch
  // began to shut down, so a node that died before is told from those roslaunch stops after.
  ros::init(argc, argv, "mission_manager", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, [](int) {
    agri_fly::NodeWatch::markShutdown();
    ros::requestShutdown();
  });
  ros::NodeHandle nh, pnh("~");
  try {
    agri_fly::MissionManagerNode node(nh, pnh);
    bool dataset_closed = false;
    const ros::Subscriber dataset_sub = nh.subscribe<std_msgs::UInt32>(
        "dataset/closed", 1, [&dataset_closed](const std_msgs::UInt32::ConstPtr&) { dataset_closed = true; });
    while (ros::ok() && !node.finished()) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
      node.writeReportWhenDue();
    }
    if (!node.finished()) {
      node.writeInterruptedReport();
      return 2;
    }
    agri_fly::waitForDataset(dataset_sub, dataset_closed, 120.0);
    if (node.finished() && node.exitCode() == 0) agri_fly::askRoslaunchToShutDown();
    return node.exitCode();
  } catch (const std::exception& e) {
    ROS_FATAL("mission_manager: %s", e.what());
    return agri_fly::startupFailure();
  }
}
