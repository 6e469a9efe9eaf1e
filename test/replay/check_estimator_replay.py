#!/usr/bin/python3
"""rostest (test/replay/estimator_replay.test): the estimate of state_estimator, fed only with a
bag's IMU and GPS, against the bag's recorded ground truth: an estimate for every IMU sample once
aligned, stamped with it, and a position RMSE over the flight below ~max_rmse_m."""
import math
import os
import sys
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostest
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "scripts"))
import agri_fly_analysis as fa  # noqa: E402


def read_bag(path):
    """Ground-truth stamps [s] and positions (N, 3), and the IMU stamps [ns], from the bag."""
    truth_t, truth_p, imu_ns = [], [], []
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=["ground_truth/odometry", "imu", "/ground_truth/odometry", "/imu"]):
            if topic.lstrip("/") == "imu":
                imu_ns.append(msg.header.stamp.to_nsec())
            else:
                p = msg.pose.pose.position
                truth_t.append(msg.header.stamp.to_sec())
                truth_p.append((p.x, p.y, p.z))
    return np.array(truth_t), np.array(truth_p), imu_ns


class EstimatorReplay(unittest.TestCase):
    def test_estimate_tracks_the_recorded_truth(self):
        rospy.init_node("check_estimator_replay")
        bag_path = rospy.get_param("~bag")
        max_rmse = rospy.get_param("~max_rmse_m", 0.20)
        estimates = {}

        def on_odometry(msg):
            p = msg.pose.pose.position
            estimates[msg.header.stamp.to_nsec()] = (p.x, p.y, p.z)

        # Subscribed before the bag is read (that takes seconds): the replay starts meanwhile.
        rospy.Subscriber("odometry", Odometry, on_odometry, queue_size=100000)
        truth_t, truth_p, imu_ns = read_bag(bag_path)
        self.assertGreater(len(imu_ns), 1000, "the bag has too few IMU samples to replay")
        self.assertGreater(len(truth_t), 1000, "the bag has no ground truth to compare with")
        deadline = time.time() + 240
        last = imu_ns[-1]
        # The estimator answers each IMU sample once the GPS tick before it is in; the last ones may
        # wait for a fix the bag no longer has.
        while time.time() < deadline and not rospy.is_shutdown() and (not estimates or max(estimates) < last - 200_000_000):
            time.sleep(0.2)
        self.assertTrue(estimates, "no odometry from state_estimator")
        stamps = sorted(estimates)
        unknown = [s for s in stamps if s not in set(imu_ns)]
        self.assertEqual(unknown, [], "odometry stamped with no IMU sample's stamp")
        replayed = [s for s in imu_ns if stamps[0] <= s <= stamps[-1]]
        missing = len(replayed) - len(stamps)
        self.assertLessEqual(missing, 0.001 * len(replayed), "%d IMU samples got no estimate" % missing)
        # After alignment (the first estimates sit at the start) the estimate follows the truth.
        t = np.array(stamps) * 1e-9
        est = np.array([estimates[s] for s in stamps])
        truth = fa.interpolate(truth_t, truth_p, t, max_gap_s=0.05)
        flying = np.isfinite(truth).all(axis=1) & (t > t[0] + 2.0)
        self.assertGreater(flying.sum(), 0.5 * len(t), "too few estimates with ground truth beside them")
        errors = est[flying] - truth[flying]
        rmse = fa.rmse(errors)
        worst = float(np.linalg.norm(errors, axis=1).max())
        print("estimator replay: %d estimates, position RMSE %.3f m, max %.3f m" % (len(stamps), rmse, worst))
        self.assertLess(rmse, max_rmse, "position RMSE %.3f m" % rmse)
        self.assertLess(worst, 3.0 * max_rmse, "largest position error %.3f m" % worst)
        path = fa.path_length(truth[flying])
        self.assertGreater(path, 10.0, "the recorded flight hardly moved (%.1f m): not a test of tracking" % path)
        self.assertTrue(math.isfinite(rmse))


if __name__ == "__main__":
    rostest.rosrun("agri_fly", "estimator_replay", EstimatorReplay)
