#include "node_watch.h"

#include <ros/master.h>
#include <ros/names.h>
#include <ros/network.h>
#include <ros/this_node.h>
#include <xmlrpcpp/XmlRpc.h>

#include <time.h>

#include <chrono>
#include <fstream>
#include <iterator>

namespace agri_fly {
namespace {

std::atomic<long long> g_shutdown_ns{-1};

long long monotonicNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

// One XML-RPC call with a client of its own (ros::master::execute stops asking once this node
// shuts down), with the caller's name and `argument` (if not empty); the reply's value
// ([code, message, value] with code 1), or false.
bool call(const std::string& host, int port, const char* method, XmlRpc::XmlRpcValue& value,
          const std::string& argument = "") {
  XmlRpc::XmlRpcClient client(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = ros::this_node::getName();
  if (!argument.empty()) args[1] = argument;
  const bool ok = client.execute(method, args, result) && !client.isFault() &&
                  result.getType() == XmlRpc::XmlRpcValue::TypeArray && result.size() == 3 &&
                  result[0].getType() == XmlRpc::XmlRpcValue::TypeInt && static_cast<int>(result[0]) == 1;
  client.close();
  if (ok) value = result[2];
  return ok;
}

bool callUri(const std::string& uri, const char* method, XmlRpc::XmlRpcValue& value) {
  std::string host;
  uint32_t port = 0;
  return ros::network::splitURI(uri, host, port) && call(host, static_cast<int>(port), method, value);
}

// The process runs here and is the node (its command line names it): then its pid is watched.
bool isLocalNode(int pid, const std::string& shown) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline");
  const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return cmdline.find("__name:=" + shown) != std::string::npos;
}

bool processRuns(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';  // a zombie is gone
}

}  // namespace

NodeWatch::NodeWatch(const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    Node node;
    node.name = ros::names::resolve(n);
    node.shown = node.name.substr(node.name.rfind('/') + 1);
    nodes_.push_back(node);
  }
  if (!nodes_.empty()) thread_ = std::thread([this] { run(); });
}

NodeWatch::~NodeWatch() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void NodeWatch::markShutdown() {
  long long none = -1;
  g_shutdown_ns.compare_exchange_strong(none, monotonicNs());
}

void NodeWatch::look(Node& node, long long now_ns) {
  if (node.dead_ns >= 0) return;
  if (node.pid > 0) {
    if (!processRuns(node.pid)) node.dead_ns = now_ns;
    return;
  }
  if (now_ns < node.next_lookup_ns) return;
  node.next_lookup_ns = now_ns + 500000000LL;
  XmlRpc::XmlRpcValue value;
  if (node.pid == -1) {  // on another machine: its address must answer
    if (!callUri(node.uri, "getPid", value)) node.dead_ns = now_ns;
    return;
  }
  XmlRpc::XmlRpcValue uri;
  if (!call(ros::master::getHost(), static_cast<int>(ros::master::getPort()), "lookupNode", uri, node.name)) return;
  node.uri = static_cast<std::string>(uri);
  if (!callUri(node.uri, "getPid", value)) {
    node.dead_ns = now_ns;  // registered, but its address refuses: it has gone
  } else {
    const int pid = static_cast<int>(value);
    node.pid = isLocalNode(pid, node.shown) ? pid : -1;
  }
}

void NodeWatch::run() {
  while (!stop_) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const long long now = monotonicNs();
      if (g_shutdown_ns >= 0 && now > g_shutdown_ns + 1000000000LL) return;  // deaths now are the shutdown's
      for (Node& node : nodes_) look(node, now);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::map<std::string, std::string> NodeWatch::failed() {
  std::lock_guard<std::mutex> lock(mutex_);
  const long long shutdown = g_shutdown_ns;
  const long long cutoff = shutdown >= 0 ? shutdown : monotonicNs();
  std::map<std::string, std::string> failed;
  for (Node& node : nodes_) {
    // Not found by the last look: ask once more now (the master outlives the nodes).
    if (node.pid == 0 && node.dead_ns < 0) {
      node.next_lookup_ns = 0;
      look(node, monotonicNs());
    }
    if (node.dead_ns >= 0 && node.dead_ns <= cutoff) {
      failed[node.shown] = "died";
    } else if (node.pid == 0 && node.dead_ns < 0) {
      failed[node.shown] = "not running";
    }
  }
  return failed;
}

}  // namespace agri_fly
