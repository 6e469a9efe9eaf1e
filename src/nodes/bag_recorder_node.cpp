// bag_recorder: rosbag record that the lockstep simulator can wait for (docs/mission.md, "Recording").
//
//   bag_recorder -O PATH [--ack SOURCE] [--ack-rate HZ] TOPIC...
//
// Why not rosbag record: it subscribes with a queue of 100 messages, and a simulator running many
// times faster than real time overruns it (a recorded figure-8 lost 2.4 s of IMU on a busy 2-core
// machine). This recorder queues without bound and, with --ack, acknowledges on lockstep/ack every
// 1/HZ s of simulated time it has written, so a lockstep requirement {source: SOURCE, rate_hz: HZ,
// latency_s: L} keeps the simulator at most L s ahead of it: nothing is ever dropped. Until its first
// topic has a publisher it announces itself as SOURCE for the simulator's start gate.
//
// A message whose type begins with a Header is filed at its header stamp (others at the simulated
// time it arrived), so a bag replays in simulated-time order whatever the recorder's lag.
// The bag is written as PATH.active and renamed to PATH when closed (SIGINT/SIGTERM from roslaunch,
// or ros shutdown), so a bag under its final name is always complete and indexed. The folder of PATH
// is created if missing.
#include <agri_fly/LockstepAck.h>
#include <ros/ros.h>
#include <ros/master.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <topic_tools/shape_shifter.h>

#include <csignal>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "agri_fly/common/run_root.h"
#include "lockstep_ready.h"

namespace {

struct RecorderArgs {
  std::string output_path;
  std::string ack_source;     ///< "" = no acknowledgements
  double ack_rate_hz = 10.0;  ///< acknowledged frames per simulated second
  std::vector<std::string> topics;
};

/// Parses the command line (after ros::init removed the remappings). Throws std::invalid_argument.
RecorderArgs parseArgs(int argc, char** argv) {
  RecorderArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "-O" || arg == "--output") a.output_path = value();
    else if (arg == "--ack") a.ack_source = value();
    else if (arg == "--ack-rate") {
      const std::string v = value();
      std::size_t used = 0;
      try {
        a.ack_rate_hz = std::stod(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || !(a.ack_rate_hz > 0.0) || a.ack_rate_hz > 1000.0)
        throw std::invalid_argument("--ack-rate " + v + ": must be a rate in (0, 1000] Hz");
    } else if (!arg.empty() && arg[0] == '-') throw std::invalid_argument("unknown option " + arg);
    else a.topics.push_back(arg);
  }
  if (a.output_path.empty()) throw std::invalid_argument("-O PATH is required");
  if (a.topics.empty()) throw std::invalid_argument("no topic to record");
  return a;
}

class BagRecorder {
 public:
  /// Opens PATH.active for writing and subscribes to every topic. Throws rosbag::BagException.
  BagRecorder(ros::NodeHandle nh, RecorderArgs args) : args_(std::move(args)) {
    args_.output_path = agri_fly::pathInRunRoot(args_.output_path, agri_fly::runRoot(), "bag_recorder", "-O");
    const std::filesystem::path out(args_.output_path);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    active_path_ = args_.output_path + ".active";
    bag_.open(active_path_, rosbag::bagmode::Write);
    for (const std::string& topic : args_.topics) {
      // The lockstep bounds how far behind this recorder may fall; the queue must never be what drops.
      subscribers_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
          topic, 1000000,
          boost::function<void(const ros::MessageEvent<topic_tools::ShapeShifter const>&)>(
              [this, topic](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) { write(topic, e); }),
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    }
    if (!args_.ack_source.empty()) {
      ack_pub_ = nh.advertise<agri_fly::LockstepAck>("lockstep/ack", 1000);
      ready_ = std::make_unique<agri_fly::LockstepReadyAnnouncer>(nh, args_.ack_source,
                                                                  [this] { return everyAdvertisedTopicConnected(); });
    }
    ROS_INFO("bag_recorder: recording %zu topics into %s%s", args_.topics.size(), args_.output_path.c_str(),
             args_.ack_source.empty() ? "" : (" (lockstep source " + args_.ack_source + ")").c_str());
  }

  ~BagRecorder() { close(); }

  /// Whether every recorded topic that some node already advertises is connected to this recorder
  /// (and at least one is): then the simulator may start without a first message being lost.
  bool everyAdvertisedTopicConnected() const {
    ros::master::V_TopicInfo advertised;
    if (!ros::master::getTopics(advertised)) return false;
    std::set<std::string> names;
    for (const ros::master::TopicInfo& t : advertised) names.insert(t.name);
    bool any = false;
    for (const ros::Subscriber& s : subscribers_) {
      if (!names.count(s.getTopic())) continue;
      if (s.getNumPublishers() == 0) return false;
      any = true;
    }
    return any;
  }

  bool failed() const { return failed_; }

  /// Closes the bag and gives it its final name. Safe to call twice.
  void close() {
    if (closed_) return;
    closed_ = true;
    subscribers_.clear();
    bag_.close();
    std::error_code ec;
    std::filesystem::rename(active_path_, args_.output_path, ec);
    if (ec)
      ROS_ERROR("bag_recorder: cannot rename %s to %s: %s", active_path_.c_str(), args_.output_path.c_str(),
                ec.message().c_str());
    else
      ROS_INFO("bag_recorder: %llu messages written to %s", static_cast<unsigned long long>(written_),
               args_.output_path.c_str());
  }

 private:
  void write(const std::string& topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& event) {
    if (closed_) return;
    // Before the simulator's first /clock, sim time is 0, which a bag cannot hold: latched messages
    // (tf_static, the scene) that come first are filed at the earliest time a bag can.
    const ros::Time now = std::max(ros::Time::now(), ros::TIME_MIN);
    const topic_tools::ShapeShifter& msg = *event.getMessage();
    // A stamped message is filed at its stamp, not at when it happened to arrive: rosbag play then
    // replays the flight in simulated-time order (an IMU sample after the GPS fix before it), and
    // the same flight gives the same bag on any machine.
    const ros::Time bag_time = std::max(headerStamp(topic, msg).value_or(now), ros::TIME_MIN);
    try {
      // The connection header keeps latching (tf_static, the scene) for rosbag play.
      bag_.write(topic, bag_time, event.getMessage(), event.getConnectionHeaderPtr());
    } catch (const rosbag::BagException& e) {
      // Keep the .active name: the bag is incomplete. Stop the launch (the recorder is required).
      ROS_FATAL("bag_recorder: cannot write %s to %s: %s", topic.c_str(), active_path_.c_str(), e.what());
      closed_ = true;
      failed_ = true;
      subscribers_.clear();
      bag_.close();
      ros::requestShutdown();
      return;
    }
    ++written_;
    if (ready_) {
      // Latched messages come before the simulator starts: only a running clock ends the announcing.
      if (now > ros::TIME_MIN) ready_->stop();
      acknowledgeUpTo(now);
    }
  }

  /// The header stamp of a message whose type begins with a std_msgs/Header, else nullopt.
  std::optional<ros::Time> headerStamp(const std::string& topic, const topic_tools::ShapeShifter& msg) {
    auto known = starts_with_header_.find(topic);
    if (known == starts_with_header_.end())
      known = starts_with_header_.emplace(topic, definitionStartsWithHeader(msg.getMessageDefinition())).first;
    // Serialized, a Header begins with seq (uint32), then stamp.sec and stamp.nsec (uint32, little endian).
    if (!known->second || msg.size() < 12) return std::nullopt;
    // ShapeShifter exposes its bytes only by writing them out: into one reused buffer, so a camera
    // stream does not allocate a frame's worth per message.
    std::vector<std::uint8_t>& bytes = scratch_;
    bytes.resize(msg.size());
    ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    msg.write(stream);
    const auto u32 = [&](std::size_t at) {
      return static_cast<std::uint32_t>(bytes[at]) | static_cast<std::uint32_t>(bytes[at + 1]) << 8 |
             static_cast<std::uint32_t>(bytes[at + 2]) << 16 | static_cast<std::uint32_t>(bytes[at + 3]) << 24;
    };
    return ros::Time(u32(4), u32(8));
  }

  /// Whether the first field of a message definition (gendeps --cat text) is `Header header`.
  static bool definitionStartsWithHeader(const std::string& definition) {
    std::istringstream lines(definition);
    std::string line;
    while (std::getline(lines, line)) {
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      std::istringstream words(line.substr(first));
      std::string type, name;
      words >> type >> name;
      return (type == "Header" || type == "std_msgs/Header") && name == "header";
    }
    return false;
  }

  /// Acknowledges every 1/ack_rate frame stamp <= now: the single callback queue handles /clock and
  /// the recorded topics in arrival order, so by the time the clock reads `now` all that was sent
  /// before it has been written.
  void acknowledgeUpTo(const ros::Time& now) {
    const std::int64_t now_ns = static_cast<std::int64_t>(now.toNSec());
    for (;;) {
      const auto frame_ns = static_cast<std::int64_t>(std::llround(next_frame_ * 1e9 / args_.ack_rate_hz));
      if (frame_ns > now_ns) return;
      agri_fly::LockstepAck ack;
      ack.header.stamp.fromNSec(static_cast<std::uint64_t>(frame_ns));
      ack.source = args_.ack_source;
      ack_pub_.publish(ack);
      ++next_frame_;
    }
  }

  RecorderArgs args_;
  std::string active_path_;
  rosbag::Bag bag_;
  std::vector<ros::Subscriber> subscribers_;
  std::vector<std::uint8_t> scratch_;  ///< a message's serialized bytes (headerStamp)
  std::map<std::string, bool> starts_with_header_;  ///< per topic: its type begins with a Header
  ros::Publisher ack_pub_;
  std::unique_ptr<agri_fly::LockstepReadyAnnouncer> ready_;
  std::int64_t next_frame_ = 0;  ///< the index of the next frame to acknowledge
  std::uint64_t written_ = 0;
  bool closed_ = false;
  bool failed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "bag_recorder");
  RecorderArgs args;
  try {
    args = parseArgs(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "bag_recorder: " << e.what() << "\n  usage: bag_recorder -O PATH [--ack SOURCE] [--ack-rate HZ] TOPIC...\n";
    return 2;
  }
  // roslaunch escalates to SIGTERM: the bag is closed on that too.
  std::signal(SIGTERM, [](int) { ros::requestShutdown(); });
  ros::NodeHandle nh;
  std::unique_ptr<BagRecorder> recorder;
  try {
    recorder = std::make_unique<BagRecorder>(nh, args);
  } catch (const std::exception& e) {
    ROS_FATAL("bag_recorder: %s: %s", args.output_path.c_str(), e.what());
    return 1;
  }
  ros::spin();  // one thread: writes and acknowledgements stay in arrival order
  recorder->close();
  return recorder->failed() ? 1 : 0;
}
