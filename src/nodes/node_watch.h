#pragma once
// Which of the nodes a mission depends on went away, and whether before the launch began to shut
// down: roslaunch stops every node at once when a required one dies, so only what was seen before
// that moment names the culprit (instead of whoever waited for it).
#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace agri_fly {

class NodeWatch {
 public:
  /// `names`: node names, resolved in this node's namespace (e.g. "scene_manager"). Starts a thread
  /// that finds each node through the master (every 0.5 s until found: its XML-RPC address and
  /// process id) and then checks every 10 ms that its process still runs (a node on another
  /// machine: that its address answers, every 0.5 s).
  explicit NodeWatch(const std::vector<std::string>& names);
  ~NodeWatch();
  NodeWatch(const NodeWatch&) = delete;
  NodeWatch& operator=(const NodeWatch&) = delete;

  /// The moment the launch began to shut down. Async-signal-safe: call it from the SIGINT handler.
  static void markShutdown();

  /// The watched nodes that failed before the shutdown mark (or before now, without one): name
  /// (without namespace) -> "died" (seen running, then gone) or "not running" (the master never
  /// knew it: it never started, or exited before it was first looked for).
  std::map<std::string, std::string> failed();

 private:
  struct Node {
    std::string name, shown, uri;
    int pid = 0;              // 0: not found yet; -1: on another machine
    long long dead_ns = -1;   // CLOCK_MONOTONIC when first seen gone
    long long next_lookup_ns = 0;
  };
  void run();
  void look(Node& node, long long now_ns);

  std::mutex mutex_;
  std::vector<Node> nodes_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace agri_fly
