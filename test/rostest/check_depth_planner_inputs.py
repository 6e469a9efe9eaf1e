#!/usr/bin/python3
"""rostest: the depth_planner node on synthetic frames (two poles) with matched odometry and a goal:
exactly one trajectory per frame with the frame's stamp (empty before a goal), stamps matched by
value not arrival order, and a braking fallback with a clear reason for a missing camera_info, a wrong
encoding and an all-NaN image."""
import math
import os
import struct
import sys
import time
import unittest

import rospy
import rostest
from agri_fly.msg import LockstepAck, PlannerDiagnostics, Trajectory
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "scripts"))
import agri_fly_analysis as fa  # noqa: E402


class DepthPlannerInputs(unittest.TestCase):
    def test_frames_goals_and_bad_input(self):
        W, H = 160, 120
        fx = 0.5 * W / math.tan(math.radians(43.5))
        rospy.init_node("depth_planner_inputs")
        trajs, diags, markers = [], [], []
        rospy.Subscriber("trajectory", Trajectory, trajs.append)
        rospy.Subscriber("planner/diagnostics", PlannerDiagnostics, diags.append)
        rospy.Subscriber("planner/markers", MarkerArray, markers.append)
        goal_acks = []
        rospy.Subscriber("lockstep/ack", LockstepAck,
                         lambda m: goal_acks.append(m) if m.source == "row_planner/goal" else None)

        def answered(stamp, timeout=30.0):
            """Waits for the trajectory and diagnostics answering the frame stamped `stamp`."""
            deadline = time.time() + timeout
            while time.time() < deadline:
                if any(t.header.stamp == stamp for t in trajs) and any(d.header.stamp == stamp for d in diags):
                    return
                time.sleep(0.02)
            raise AssertionError("no answer to the frame at %.3f s" % stamp.to_sec())
        img_pub = rospy.Publisher("camera/depth/image", Image, queue_size=10)
        info_pub = rospy.Publisher("camera/depth/camera_info", CameraInfo, queue_size=10, latch=True)
        odom_pub = rospy.Publisher("odometry", Odometry, queue_size=10)
        goal_pub = rospy.Publisher("mission/goal", PoseStamped, queue_size=1, latch=True)
        # The node subscribes after looking up the camera extrinsic: wait until it listens.
        deadline = time.time() + 60
        while time.time() < deadline and min(p.get_num_connections() for p in (img_pub, odom_pub, goal_pub, info_pub)) == 0:
            time.sleep(0.1)
        time.sleep(0.5)

        def image(stamp, encoding="32FC1", nan=False):
            m = Image(); m.header.stamp = stamp; m.header.frame_id = "camera_depth_optical_frame"
            m.width, m.height, m.encoding = W, H, encoding
            vals = []
            for v in range(H):
                for u in range(W):
                    d = float("nan") if nan else (2.0 if 50 <= u <= 56 or 110 <= u <= 114 else 8.0)
                    vals.append(d)
            if encoding == "32FC1":
                m.step = 4 * W; m.data = struct.pack("<%df" % len(vals), *vals)
            elif encoding == "16UC1":
                m.step = 2 * W; m.data = struct.pack("<%dH" % len(vals), *[int(x * 1000) for x in vals])
            else:
                m.step = 3 * W; m.data = bytes(3 * W * H)
            return m

        def odom(stamp, x):
            o = Odometry(); o.header.stamp = stamp; o.header.frame_id = "world"; o.child_frame_id = "base_link"
            o.pose.pose.position.x = x; o.pose.pose.position.z = 1.5; o.pose.pose.orientation.w = 1.0
            return o

        # 1) Frames before a goal: diagnostics only.
        t0 = rospy.Time(100.0)
        img_pub.publish(image(t0)); time.sleep(0.3)
        odom_pub.publish(odom(t0, 0.0)); answered(t0)
        assert len(trajs) == 1 and not trajs[0].segments, "before a goal: one empty trajectory (lockstep answer)"
        assert len(diags) == 1 and not diags[0].has_goal, "expected one empty diagnostics"
        # 2) Missing camera_info -> fallback.
        g = PoseStamped(); g.header.frame_id = "world"; g.pose.position.x = 20.0; g.pose.position.z = 1.5
        goal_pub.publish(g)
        deadline = time.time() + 30
        while not goal_acks and time.time() < deadline:  # the planner acknowledges every goal
            time.sleep(0.02)
        assert goal_acks, "the goal was not acknowledged"
        t1 = rospy.Time(100.1)
        img_pub.publish(image(t1)); odom_pub.publish(odom(t1, 0.0)); answered(t1)
        assert len(trajs) == 2 and trajs[-1].is_fallback and trajs[-1].header.stamp == t1, "missing camera_info should give a fallback"
        assert "camera_info" in diags[-1].fallback_reason, diags[-1].fallback_reason
        # 3) Normal frames, odometry arriving before the image for one of them.
        ci = CameraInfo(); ci.width, ci.height = W, H; ci.K = [fx, 0, W / 2 - 0.5, 0, fx, H / 2 - 0.5, 0, 0, 1]
        info_pub.publish(ci); time.sleep(2.0)  # no acknowledgement for camera_info: give it time
        for i, enc in enumerate(["32FC1", "16UC1", "32FC1"]):
            t = rospy.Time(100.2 + 0.0333 * i)
            if i == 1:
                odom_pub.publish(odom(t, 0.0)); time.sleep(0.1); img_pub.publish(image(t, enc))
            else:
                img_pub.publish(image(t, enc)); time.sleep(0.1); odom_pub.publish(odom(t, 0.0))
            answered(t)
            assert trajs[-1].header.stamp == t, "trajectory stamp must be the frame's"
            assert trajs[-1].source == "row_planner", "the source is the node's name (lockstep acks use it)"
            assert not trajs[-1].is_fallback, "frame %d (%s) fell back: %s" % (i, enc, diags[-1].fallback_reason)
            assert abs((trajs[-1].start_time - t).to_sec() - 0.02) < 1e-6
        # The plan may come in pieces (the yaw turn ends before the position does): its end is the
        # last segment's.
        seg, last = trajs[-1].segments[0], trajs[-1].segments[-1]
        T = sum(s.duration_s for s in trajs[-1].segments)
        end = [float(fa.polynomial(ax, last.duration_s)) for ax in (last.x, last.y, last.z)]
        start = [ax[0] for ax in (seg.x, seg.y, seg.z)]
        print("trajectory world start %s end %s over %.2f s" % (["%.2f" % v for v in start], ["%.2f" % v for v in end], T))
        assert abs(start[0]) < 0.05 and abs(start[2] - 1.5) < 0.05, "starts at the vehicle (reference continuity)"
        assert end[0] > 1.0 and abs(end[2] - 1.5) < 1.5, "flies forward (+x world) toward the goal"
        assert len(seg.yaw) == 6 and abs(seg.yaw[0]) < 1e-9, "yaw quintic toward the goal (bearing 0 here)"
        print("normal: %d candidates, %d pyramids, cost %.3f, %.2f ms" % (diags[-1].candidates, diags[-1].pyramids, diags[-1].chosen_cost, 1e3 * diags[-1].compute_time_s))
        # 4) Wrong encoding and all-NaN -> fallback with a reason.
        for k, (img, word) in enumerate([(image(rospy.Time(101.0), "rgb8"), "encoding"), (image(rospy.Time(101.1), nan=True), "no valid pixel")]):
            img_pub.publish(img); odom_pub.publish(odom(img.header.stamp, 0.0)); answered(img.header.stamp)
            assert trajs[-1].header.stamp == img.header.stamp and trajs[-1].is_fallback, word
            assert word in diags[-1].fallback_reason, diags[-1].fallback_reason
        print("OK: %d trajectories, %d diagnostics, %d marker arrays" % (len(trajs), len(diags), len(markers)))


if __name__ == "__main__":
    rostest.rosrun("agri_fly", "depth_planner_inputs", DepthPlannerInputs)
