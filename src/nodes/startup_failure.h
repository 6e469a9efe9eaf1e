#pragma once
// The exit of a node that cannot start (bad configuration, missing file): the caller has logged
// the error with ROS_FATAL naming the file and key.
#include <chrono>
#include <thread>

namespace agri_fly {

/// Waits 3 s of wall time, then returns the exit code 1. Why wait: roslaunch hangs on exit when a
/// required node dies while it is still starting the launch's other nodes ("cannot add process
/// ... after process monitor has been shut down"); by then it has started them all and shuts the
/// launch down cleanly.
inline int startupFailure() {
  std::this_thread::sleep_for(std::chrono::seconds(3));
  return 1;
}

}  // namespace agri_fly
