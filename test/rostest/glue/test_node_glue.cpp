// The glue of the node classes (ControllerNode, StateEstimatorRos): constructed in this process
// with real node handles on a private callback queue, fed messages as quadcopter_sim publishes
// them, and checked against independent expectations: lockstep stamps, message counts, the hover
// speed from the airframe's mass and thrust coefficients, the GPS origin. Run by rostest
// (node_glue.test), which provides the master and the shipped config files as parameters.
#include <agri_fly/EstimatorStatus.h>
#include <agri_fly/LockstepAck.h>
#include <agri_fly/RotorSpeeds.h>
#include <agri_fly/Trajectory.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agri_fly/dynamics/airframe.h"
#include "controller_node.h"
#include "state_estimator_node.h"

namespace agri_fly {
namespace {

constexpr std::int64_t kTickNs = 2000000;  // the 500 Hz control tick of config/sim.yaml

ros::Time stampOfTick(std::int64_t tick) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(tick * kTickNs));
  return t;
}

std::string privateParam(const std::string& name) {
  std::string value;
  if (!ros::NodeHandle("~").getParam(name, value)) ADD_FAILURE() << "node_glue.test does not set ~" << name;
  return value;
}

/// A namespace of its own (no cross-talk between tests) whose callbacks, the node's and the
/// test's, all run on one queue serviced only by spin(): the test decides when anything happens.
class Graph {
 public:
  explicit Graph(const std::string& ns) : nh_(ns) { nh_.setCallbackQueue(&queue_); }
  ros::NodeHandle& nh() { return nh_; }

  /// Services the queue until done() holds, at most max_rounds rounds. The wall-clock cap only
  /// keeps a broken build from hanging; nothing is asserted about it.
  bool spinUntil(const std::function<bool()>& done, int max_rounds = 500) {
    for (int i = 0; i < max_rounds && !done(); ++i) queue_.callAvailable(ros::WallDuration(0.01));
    return done();
  }
  /// Services whatever is queued (intra-process messages are queued by publish() itself).
  void spin(int rounds = 5) {
    for (int i = 0; i < rounds; ++i) queue_.callAvailable(ros::WallDuration(0.001));
  }
  template <class Pub, class Sub>
  bool connected(const Pub& pub, const Sub& sub) {
    return spinUntil([&] { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; });
  }

 private:
  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;
};

nav_msgs::Odometry odometryAt(std::int64_t tick, double x, double y, double z) {
  nav_msgs::Odometry m;
  m.header.stamp = stampOfTick(tick);
  m.header.frame_id = "world";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.position.z = z;
  m.pose.pose.orientation.w = 1.0;  // level, facing east
  return m;
}

/// At rest, level: the accelerometer reads +g up (FLU), the gyro nothing.
sensor_msgs::Imu imuAtRest(std::int64_t tick, double gravity_mps2) {
  sensor_msgs::Imu m;
  m.header.stamp = stampOfTick(tick);
  m.header.frame_id = "base_link";
  m.orientation_covariance[0] = -1.0;
  m.linear_acceleration.z = gravity_mps2;
  return m;
}

// ---------------------------------------------------------------------------------------------
// ControllerNode

class ControllerGlue : public ::testing::Test {
 protected:
  void SetUp() override {
    config_path_ = privateParam("controller/config");
    urdf_path_ = privateParam("controller/airframe_urdf");
    airframe_ = loadAirframeUrdf(urdf_path_);
    gravity_mps2_ = YAML::LoadFile(config_path_)["gravity_mps2"].as<double>();
  }

  /// The node in namespace `ns`, with its publishers and subscribers of the test connected.
  void start(const std::string& ns) {
    graph_ = std::make_unique<Graph>(ns);
    ros::NodeHandle pnh("~controller");
    node_ = std::make_unique<controller_node::ControllerNode>(graph_->nh(), pnh, controller_node::loadConfig(pnh));
    ros::NodeHandle& nh = graph_->nh();
    odometry_pub_ = nh.advertise<nav_msgs::Odometry>("odometry", 10);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", 10);
    trajectory_pub_ = nh.advertise<agri_fly::Trajectory>("trajectory", 10);
    command_sub_ = nh.subscribe<agri_fly::RotorSpeeds>(
        "command/rotor_speeds", 100, [this](const agri_fly::RotorSpeeds::ConstPtr& m) { commands_.push_back(*m); });
    ack_sub_ = nh.subscribe<agri_fly::LockstepAck>("lockstep/ack", 100,
                                                   [this](const agri_fly::LockstepAck::ConstPtr& m) { acks_.push_back(*m); });
    ASSERT_TRUE(graph_->connected(odometry_pub_, command_sub_));
    ASSERT_TRUE(graph_->connected(imu_pub_, ack_sub_));
    ASSERT_TRUE(graph_->spinUntil([&] { return trajectory_pub_.getNumSubscribers() > 0; }));
  }

  /// Odometry then imu of one tick, as quadcopter_sim publishes them; returns the commands they caused.
  std::vector<agri_fly::RotorSpeeds> tick(std::int64_t tick, double z = 0.0, std::size_t expected = 1) {
    const std::size_t before = commands_.size();
    odometry_pub_.publish(odometryAt(tick, 0.0, 0.0, z));
    imu_pub_.publish(imuAtRest(tick, gravity_mps2_));
    graph_->spinUntil([&] { return commands_.size() >= before + expected; }, expected ? 500 : 5);
    graph_->spin();
    return {commands_.begin() + static_cast<long>(before), commands_.end()};
  }

  std::vector<agri_fly::LockstepAck> acksFrom(const std::string& source) const {
    std::vector<agri_fly::LockstepAck> out;
    for (const auto& a : acks_)
      if (a.source == source) out.push_back(a);
    return out;
  }

  std::string config_path_, urdf_path_;
  AirframeParams airframe_;
  double gravity_mps2_ = 0.0;
  std::unique_ptr<Graph> graph_;
  std::unique_ptr<controller_node::ControllerNode> node_;
  ros::Publisher odometry_pub_, imu_pub_, trajectory_pub_;
  ros::Subscriber command_sub_, ack_sub_;
  std::vector<agri_fly::RotorSpeeds> commands_;
  std::vector<agri_fly::LockstepAck> acks_;
};

TEST_F(ControllerGlue, AnnouncesItselfToTheStartGateUntilItsFirstInput) {
  start("glue_controller_ready");
  // The announcer runs on a 0.5 s wall timer; the simulator's start gate waits for source "controller".
  ASSERT_TRUE(graph_->spinUntil([&] { return !acksFrom("controller").empty(); }));
  EXPECT_EQ(acksFrom("controller").front().header.stamp, ros::Time(0));
}

TEST_F(ControllerGlue, AnswersEachTickOnceWithItsStamp) {
  start("glue_controller_ticks");
  ASSERT_EQ(airframe_.rotors.size(), 4u);

  // Half a tick is not an answerable input.
  odometry_pub_.publish(odometryAt(10, 0.0, 0.0, 0.0));
  graph_->spin();
  EXPECT_TRUE(commands_.empty());
  // The other half: exactly one command, with that stamp and a speed per rotor.
  imu_pub_.publish(imuAtRest(10, gravity_mps2_));
  ASSERT_TRUE(graph_->spinUntil([&] { return !commands_.empty(); }));
  graph_->spin();
  ASSERT_EQ(commands_.size(), 1u);
  const agri_fly::RotorSpeeds first = commands_[0];
  EXPECT_EQ(first.header.stamp, stampOfTick(10));
  EXPECT_EQ(first.header.frame_id, "base_link");
  ASSERT_EQ(first.angular_velocities_radps.size(), airframe_.rotors.size());
  // No trajectory yet: the motors idle at their minimum speeds.
  for (std::size_t i = 0; i < airframe_.rotors.size(); ++i)
    EXPECT_DOUBLE_EQ(first.angular_velocities_radps[i], airframe_.rotors[i].min_speed_radps) << "rotor " << i;

  // The simulator re-publishes a tick it has no command for: each repeated input is answered
  // with the same command again.
  odometry_pub_.publish(odometryAt(10, 0.0, 0.0, 0.0));
  ASSERT_TRUE(graph_->spinUntil([&] { return commands_.size() == 2; }));
  imu_pub_.publish(imuAtRest(10, gravity_mps2_));
  ASSERT_TRUE(graph_->spinUntil([&] { return commands_.size() == 3; }));
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(commands_[i].header.stamp, first.header.stamp);
    EXPECT_EQ(commands_[i].angular_velocities_radps, first.angular_velocities_radps);
  }

  // Older than the answered tick: stale, no answer. The next tick's command is then the only new
  // one (the queue is FIFO, so an answer to the stale tick would have come first).
  const std::vector<agri_fly::RotorSpeeds> stale = tick(9, 0.0, 0);
  EXPECT_TRUE(stale.empty());
  const std::vector<agri_fly::RotorSpeeds> next = tick(11);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].header.stamp, stampOfTick(11));
}

TEST_F(ControllerGlue, AcknowledgesEveryTrajectoryPerProducer) {
  start("glue_controller_acks");
  agri_fly::Trajectory valid;
  valid.header.stamp = stampOfTick(50);
  valid.header.frame_id = "world";
  valid.start_time = stampOfTick(50);
  valid.source = "depth_planner";
  agri_fly::TrajectorySegment hold;
  hold.duration_s = 1.0;
  hold.x = {0.0};
  hold.y = {0.0};
  hold.z = {1.0};
  valid.segments.push_back(hold);
  agri_fly::Trajectory empty;  // "nothing to change", from an unnamed producer
  empty.header.stamp = stampOfTick(75);
  agri_fly::Trajectory broken = valid;  // rejected by the controller, acknowledged all the same
  broken.header.stamp = stampOfTick(100);
  broken.source = "mission_manager";
  broken.segments[0].duration_s = -1.0;

  for (const auto* t : {&valid, &empty, &broken}) trajectory_pub_.publish(*t);
  ASSERT_TRUE(graph_->spinUntil([&] {
    return acksFrom("controller/depth_planner").size() + acksFrom("controller/unnamed").size() +
               acksFrom("controller/mission_manager").size() == 3;
  }));
  graph_->spin();
  ASSERT_EQ(acksFrom("controller/depth_planner").size(), 1u);
  EXPECT_EQ(acksFrom("controller/depth_planner")[0].header.stamp, stampOfTick(50));
  EXPECT_EQ(acksFrom("controller/depth_planner")[0].header.frame_id, "world");
  ASSERT_EQ(acksFrom("controller/unnamed").size(), 1u);
  EXPECT_EQ(acksFrom("controller/unnamed")[0].header.stamp, stampOfTick(75));
  ASSERT_EQ(acksFrom("controller/mission_manager").size(), 1u);
  EXPECT_EQ(acksFrom("controller/mission_manager")[0].header.stamp, stampOfTick(100));
}

TEST_F(ControllerGlue, HoldsTheHoverSpeedAtRestAtTheReference) {
  start("glue_controller_hover");
  // Hold (0, 0, 2 m) for 10 s from t = 0.
  agri_fly::Trajectory hold;
  hold.header.stamp = stampOfTick(0);
  hold.header.frame_id = "world";
  hold.source = "test";
  agri_fly::TrajectorySegment s;
  s.duration_s = 10.0;
  s.x = {0.0};
  s.y = {0.0};
  s.z = {2.0};
  s.yaw = {0.0};
  hold.segments.push_back(s);
  trajectory_pub_.publish(hold);
  ASSERT_TRUE(graph_->spinUntil([&] { return acksFrom("controller/test").size() == 1; }));

  // Equal rotors carrying the weight: n k_f w^2 = m g.
  double thrust_coefficient_sum = 0.0;
  for (const auto& r : airframe_.rotors) thrust_coefficient_sum += r.thrust_coefficient;
  const double hover_radps = std::sqrt(airframe_.mass_kg * gravity_mps2_ / thrust_coefficient_sum);
  ASSERT_GT(hover_radps, airframe_.rotors[0].min_speed_radps);

  const std::vector<agri_fly::RotorSpeeds> at = tick(1, 2.0);
  ASSERT_EQ(at.size(), 1u);
  ASSERT_EQ(at[0].angular_velocities_radps.size(), airframe_.rotors.size());
  for (double w : at[0].angular_velocities_radps) EXPECT_NEAR(w, hover_radps, 1e-3 * hover_radps);
  // The pose reaches the controller: below the reference every rotor speeds up, above it slows.
  const std::vector<agri_fly::RotorSpeeds> below = tick(2, 1.9), above = tick(3, 2.1);
  ASSERT_EQ(below.size(), 1u);
  ASSERT_EQ(above.size(), 1u);
  for (double w : below[0].angular_velocities_radps) EXPECT_GT(w, hover_radps * 1.001);
  for (double w : above[0].angular_velocities_radps) EXPECT_LT(w, hover_radps * 0.999);
}

// ---------------------------------------------------------------------------------------------
// StateEstimatorRos

class EstimatorGlue : public ::testing::Test {
 protected:
  void SetUp() override {
    const YAML::Node config = YAML::LoadFile(privateParam("state_estimator/config"));
    origin_ = {config["origin"]["latitude_deg"].as<double>(), config["origin"]["longitude_deg"].as<double>(),
               config["origin"]["altitude_m"].as<double>()};
    gps_period_ticks_ = static_cast<std::int64_t>(std::llround(1.0 / config["node"]["gps_rate_hz"].as<double>() / 2e-3));
    hold_timeout_wall_s_ = config["node"]["hold_timeout_wall_s"].as<double>();
    world_frame_ = config["node"]["world_frame"].as<std::string>();
    body_frame_ = config["node"]["body_frame"].as<std::string>();
  }

  void start(const std::string& ns) {
    graph_ = std::make_unique<Graph>(ns);
    node_ = std::make_unique<estimator_node::StateEstimatorRos>(graph_->nh(), ros::NodeHandle("~state_estimator"));
    ros::NodeHandle& nh = graph_->nh();
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", 1000);
    fix_pub_ = nh.advertise<sensor_msgs::NavSatFix>("gps/fix", 10);
    velocity_pub_ = nh.advertise<geometry_msgs::TwistWithCovarianceStamped>("gps/velocity", 10);
    odometry_sub_ = nh.subscribe<nav_msgs::Odometry>(
        "odometry", 1000, [this](const nav_msgs::Odometry::ConstPtr& m) { odometry_.push_back(*m); });
    status_sub_ = nh.subscribe<agri_fly::EstimatorStatus>(
        "estimator/status", 1000, [this](const agri_fly::EstimatorStatus::ConstPtr& m) { status_.push_back(*m); });
    ASSERT_TRUE(graph_->connected(imu_pub_, odometry_sub_));
    ASSERT_TRUE(graph_->connected(fix_pub_, status_sub_));
    ASSERT_TRUE(graph_->spinUntil([&] { return velocity_pub_.getNumSubscribers() > 0; }));
  }

  /// A fix at the origin and zero velocity, stamped with the GPS tick, as quadcopter_sim sends them.
  void publishGps(std::int64_t tick) {
    sensor_msgs::NavSatFix fix;
    fix.header.stamp = stampOfTick(tick);
    fix.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
    fix.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
    fix.latitude = origin_[0];
    fix.longitude = origin_[1];
    fix.altitude = origin_[2];
    fix.position_covariance = {0.0625, 0, 0, 0, 0.0625, 0, 0, 0, 0.0625};
    fix.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
    fix_pub_.publish(fix);
    geometry_msgs::TwistWithCovarianceStamped v;
    v.header.stamp = stampOfTick(tick);
    v.twist.covariance[0] = v.twist.covariance[7] = v.twist.covariance[14] = 0.01;
    velocity_pub_.publish(v);
  }

  std::vector<double> origin_;
  std::int64_t gps_period_ticks_ = 0;
  double hold_timeout_wall_s_ = 0.0;
  std::string world_frame_, body_frame_;
  std::unique_ptr<Graph> graph_;
  std::unique_ptr<estimator_node::StateEstimatorRos> node_;
  ros::Publisher imu_pub_, fix_pub_, velocity_pub_;
  ros::Subscriber odometry_sub_, status_sub_;
  std::vector<nav_msgs::Odometry> odometry_;
  std::vector<agri_fly::EstimatorStatus> status_;
};

TEST_F(EstimatorGlue, OneOdometryPerImuSampleAtTheGpsOriginWhenAtRest) {
  start("glue_estimator_rest");
  ASSERT_EQ(gps_period_ticks_, 50);
  constexpr std::int64_t kTicks = 600;  // 1.2 s: past the 0.8 s alignment window of estimator.yaml
  for (std::int64_t t = 0; t <= kTicks; ++t) {
    imu_pub_.publish(imuAtRest(t, 9.80665));
    if (t % gps_period_ticks_ == 0) publishGps(t);
    // Each sample is answered once the fix of the GPS tick before it is in, i.e. at once here.
    ASSERT_TRUE(graph_->spinUntil([&] { return odometry_.size() == static_cast<std::size_t>(t + 1); })) << "tick " << t;
  }
  graph_->spin();
  ASSERT_EQ(odometry_.size(), static_cast<std::size_t>(kTicks + 1));
  for (std::int64_t t = 0; t <= kTicks; ++t) {
    const nav_msgs::Odometry& o = odometry_[static_cast<std::size_t>(t)];
    ASSERT_EQ(o.header.stamp, stampOfTick(t));
    EXPECT_EQ(o.header.frame_id, world_frame_);
    EXPECT_EQ(o.child_frame_id, body_frame_);
    const double distance_m = std::hypot(o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z);
    EXPECT_LT(distance_m, 0.05) << "at tick " << t;
  }
  // Aligned from the still window and the fixes: ok by the end, on IMU stamps, nothing forced.
  ASSERT_FALSE(status_.empty());
  EXPECT_EQ(status_.front().status_name, "initialising");
  EXPECT_EQ(status_.back().status_name, "ok");
  EXPECT_EQ(status_.back().imu_released_without_fix_count, 0u);
  for (const auto& s : status_) EXPECT_EQ(s.header.stamp.toNSec() % kTickNs, 0u);
}

TEST_F(EstimatorGlue, HoldsImuUntilTheFixOfTheGpsTickBeforeIt) {
  start("glue_estimator_hold");
  for (std::int64_t t = 0; t < gps_period_ticks_; ++t) {
    imu_pub_.publish(imuAtRest(t, 9.80665));
    if (t == 0) publishGps(0);
  }
  ASSERT_TRUE(graph_->spinUntil([&] { return odometry_.size() == static_cast<std::size_t>(gps_period_ticks_); }));
  // The sample after the next GPS tick, before that tick's fix: held...
  const auto published = std::chrono::steady_clock::now();
  imu_pub_.publish(imuAtRest(gps_period_ticks_ + 1, 9.80665));
  graph_->spin();
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - published).count();
  // (On a machine stalled past the wall-clock cap the hold gives up by design: nothing to check then.)
  if (waited_s < hold_timeout_wall_s_) {
    EXPECT_EQ(odometry_.size(), static_cast<std::size_t>(gps_period_ticks_)) << "released before its GPS tick's fix";
  }
  // ... until the fix arrives.
  publishGps(gps_period_ticks_);
  ASSERT_TRUE(graph_->spinUntil([&] { return odometry_.size() == static_cast<std::size_t>(gps_period_ticks_ + 1); }));
  EXPECT_EQ(odometry_.back().header.stamp, stampOfTick(gps_period_ticks_ + 1));
}

}  // namespace
}  // namespace agri_fly

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_glue");
  ros::NodeHandle keep_alive;  // the node stays up between the tests' node handles
  return RUN_ALL_TESTS();
}
