#!/usr/bin/python3
"""rostest: the renderer publishes every camera's images on the TickClock schedule of
config/cameras.yaml (in sim time), with consistent encodings, frames and camera_info, and
acknowledges each frame tick on lockstep/ack."""
import os
import time
import unittest

import rospy
import rostest
import yaml
from agri_fly.msg import LockstepAck, Trajectory
from sensor_msgs.msg import CameraInfo, Image

TICK_NS = 1000000  # the simulator's tick (config/sim.yaml physics_step_s)


def schedule(rate_hz, end_s, tick_s):
    """Frame stamps (ns) of a camera up to end_s: round(n / (rate * tick)) * tick, as TickClock.eventTick
    on the cameras' schedule base tick_s (config/cameras.yaml)."""
    out, n = [], 0
    while True:
        tick = int(round(n / (rate_hz * tick_s)))  # python rounds half to even; no .5 cases at these rates
        if tick * tick_s > end_s + 1e-9:
            return out
        out.append(int(round(tick * tick_s * 1e9)))
        n += 1


class RendererRates(unittest.TestCase):
    def test_rates_and_stamps(self):
        rospy.init_node("check_renderer_rates")
        sim_seconds = rospy.get_param("~sim_seconds", 1.2)
        config_path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config", "cameras.yaml")
        with open(config_path) as f:
            config = yaml.safe_load(f)
            cameras, tick_s = config["cameras"], float(config.get("tick_s", 0.001))
        stamps = {}
        infos = {}
        encodings = {}
        acks = []

        def keep(topic):
            def callback(msg):
                stamps.setdefault(topic, []).append(msg.header.stamp.to_nsec())
                if isinstance(msg, Image):
                    encodings[topic] = (msg.encoding, msg.header.frame_id, msg.width, msg.height, len(msg.data))
                else:
                    infos[topic] = msg
            return callback

        start = time.time()
        subs = []
        for cam in cameras:
            name = cam["name"]
            if cam.get("rgb", True):
                subs.append(rospy.Subscriber(name + "/image", Image, keep(name + "/image"), queue_size=1000))
                subs.append(rospy.Subscriber(name + "/camera_info", CameraInfo, keep(name + "/camera_info"), queue_size=1000))
            if cam.get("depth", True):
                subs.append(rospy.Subscriber(name + "/depth/image", Image, keep(name + "/depth/image"), queue_size=1000))
            if cam.get("instance", True):
                subs.append(rospy.Subscriber(name + "/instance", Image, keep(name + "/instance"), queue_size=1000))
        subs.append(rospy.Subscriber("lockstep/ack", LockstepAck,
                                     lambda m: acks.append(m.header.stamp.to_nsec()) if m.source == "renderer" else None,
                                     queue_size=10000))
        # The controller opens the simulator's start gate once it has answered a trajectory: an
        # empty one (hold) from this test, repeated until the first image shows the sim is running.
        trajectory_pub = rospy.Publisher("trajectory", Trajectory, queue_size=10, latch=True)
        while not stamps and time.time() < start + 200 and not rospy.is_shutdown():
            hold = Trajectory()
            hold.header.frame_id = "world"
            hold.source = "renderer_test"
            trajectory_pub.publish(hold)
            time.sleep(0.5)
        self.assertTrue(stamps, "no image within 200 s: the simulator never started (start gate or lockstep)")
        deadline = time.time() + 280
        end_ns = int(sim_seconds * 1e9)
        while time.time() < deadline and max([0] + [max(v) for v in stamps.values() if v]) < end_ns + 200 * TICK_NS:
            time.sleep(0.1)
        for cam in cameras:
            name = cam["name"]
            expected = schedule(float(cam["rate_hz"]), sim_seconds, tick_s)
            for suffix, encoding in (("/image", "rgb8"), ("/depth/image", "32FC1"), ("/instance", "32SC1")):
                flag = {"/image": "rgb", "/depth/image": "depth", "/instance": "instance"}[suffix]
                if not cam.get(flag, True):
                    continue
                topic = name + suffix
                got = [s for s in stamps.get(topic, []) if s <= end_ns]
                # Frames before the subscription connected may be missed; from the first one on, none.
                self.assertTrue(got, topic + ": nothing received")
                first = expected.index(got[0]) if got[0] in expected else -1
                self.assertGreaterEqual(first, 0, "%s: stamp %d is not a frame tick" % (topic, got[0]))
                self.assertEqual(got, expected[first:first + len(got)], topic + ": stamps off the schedule")
                self.assertEqual(len(got), len(expected) - first, topic + ": frames missing")
                # The sim cannot start before this node's trajectory is answered, so at most the
                # first frame or two can precede the subscriptions.
                self.assertLessEqual(first, 2, topic + ": too many frames missed at start")
                print("%s: %d frames on schedule from %.3f s" % (topic, len(got), got[0] * 1e-9))
                enc, frame_id, w, h, size = encodings[topic]
                self.assertEqual(enc, encoding, topic)
                self.assertEqual(frame_id, name + "_optical", topic)
                self.assertEqual((w, h), (cam["width_px"], cam["height_px"]), topic)
                self.assertEqual(size, w * h * (3 if encoding == "rgb8" else 4), topic)
            if cam.get("rgb", True):
                info = infos[name + "/camera_info"]
                self.assertEqual((info.width, info.height), (cam["width_px"], cam["height_px"]))
                self.assertAlmostEqual(info.K[2], cam["width_px"] / 2.0 - 0.5, places=6)
        front_rate_hz = float(next(c for c in cameras if c["name"] == "front")["rate_hz"])
        front = schedule(front_rate_hz, sim_seconds, tick_s)
        acked = set(acks)
        missing = [s for s in front if s not in acked and s >= min(stamps["front/depth/image"])]
        self.assertEqual(missing, [], "front frame ticks without a lockstep ack")


if __name__ == "__main__":
    rostest.rosrun("agri_fly", "renderer_lockstep_rates", RendererRates)
