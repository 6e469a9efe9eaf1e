#!/usr/bin/python3
"""rostest: records ground truth while the figure-8 is flown and checks it against the reference
trajectory published on `trajectory`, evaluated here independently of the C++ code."""
import json
import math
import os
import sys
import time
import unittest

import rospy
import rostest
from agri_fly.msg import LockstepAck, Trajectory
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "scripts"))
import agri_fly_analysis as fa  # noqa: E402


def evaluate(msg, t):
    """Position of an agri_fly/Trajectory at absolute time t (held before start and after end)."""
    return list(fa.evaluate_trajectory(fa.trajectory_from_msg(msg), t)[0])


class Figure8Tracking(unittest.TestCase):
    def test_tracks_and_lands(self):
        rospy.init_node("check_figure8")
        max_rmse = rospy.get_param("~max_rmse_m")
        landing_tolerance = rospy.get_param("~landing_tolerance_m", 0.1)
        report_path = rospy.get_param("~report")
        if os.path.exists(report_path):  # a previous run's; figure8_mission writes only when it lands
            os.remove(report_path)
        samples, trajectory = [], []
        rospy.Subscriber("trajectory", Trajectory, trajectory.append)
        odometry = rospy.Subscriber("ground_truth/odometry", Odometry,
                                    lambda m: samples.append((m.header.stamp.to_sec(), m.pose.pose.position)),
                                    queue_size=None)
        # The simulator's start gate includes this node: tell it once the ground truth is connected,
        # so no sample is missed however slowly this node started.
        ack = rospy.Publisher("lockstep/ack", LockstepAck, queue_size=1, latch=True)
        while odometry.get_num_connections() == 0 and not rospy.is_shutdown():
            time.sleep(0.05)
        ack.publish(LockstepAck(source="check_figure8"))
        deadline = time.time() + 150
        while not os.path.exists(report_path) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        self.assertTrue(os.path.exists(report_path), "figure8_mission wrote no report")
        time.sleep(0.5)
        with open(report_path) as f:
            report = json.load(f)
        self.assertTrue(report["success"], report)
        self.assertTrue(trajectory, "no trajectory received")
        ref = trajectory[0]
        # The figure-8 proper: after take-off and hover, before the closing hover and landing.
        start = ref.start_time.to_sec() + ref.segments[0].duration_s + ref.segments[1].duration_s
        end = ref.start_time.to_sec() + sum(s.duration_s for s in ref.segments[:-2])
        errors = [math.dist(evaluate(ref, t), (p.x, p.y, p.z)) for t, p in samples if start <= t <= end]
        self.assertGreaterEqual(len(errors), int((end - start) * 500) - 1, "ground truth missing samples")
        rmse = math.sqrt(sum(e * e for e in errors) / len(errors))
        print(f"figure-8 tracking RMSE {rmse:.4f} m over {len(errors)} samples", file=sys.stderr)
        self.assertLess(rmse, max_rmse)
        # Landed where it took off.
        last = samples[-1][1]
        self.assertLess(math.hypot(last.x, last.y), landing_tolerance)
        self.assertLess(last.z, 0.1)


if __name__ == "__main__":
    rostest.rosrun("agri_fly", "figure8_tracking", Figure8Tracking)
