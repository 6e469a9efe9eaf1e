#!/usr/bin/python3
"""rostest: the renderer and the scene manager, each building the canopy from the same scene and
air, agree on where every fruit is at a stamp. A camera hovers in front of a crown; at several
instants of a gust the fruit centres the scene manager gives (scene/get_parts at the image's
stamp) are projected into the renderer's instance image of that stamp: where a fruit shows, it is
the fruit projected there. The fruit also really moved: their rest-pose centres find them far less
often. scene/moving_markers draws the moving parts where scene/moving_parts has them."""
import array
import math
import time
import unittest

import rospy
import rostest
from agri_fly.msg import PlantParts
from agri_fly.srv import GetSceneParts, GetScenePartsRequest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from visualization_msgs.msg import MarkerArray

FRUIT = 4  # agri_fly PartType::kFruit
INSTANTS_S = [0.1, 0.9, 1.5, 2.2]  # before and in the gust (gusty_air.yaml: from 0.4 s for 2 s)


def quat_yaw(yaw):
    return (math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0))  # w, x, y, z


def first_message(topic, kind, timeout_s=30.0):
    """The first message on topic after subscribing, or None after timeout_s (wall clock)."""
    got = []
    sub = rospy.Subscriber(topic, kind, got.append, queue_size=5)
    end = time.time() + timeout_s
    while not got and time.time() < end:
        time.sleep(0.1)
    sub.unregister()
    return got[0] if got else None


def parts_of(msg):
    out = {}
    for i, pid in enumerate(msg.ids):
        out[pid] = (msg.types[i], tuple(msg.positions[3 * i:3 * i + 3]))
    return out


class CanopyInWind(unittest.TestCase):
    def test_fruit_where_the_images_show_them(self):
        rospy.init_node("check_canopy_in_wind")
        rospy.wait_for_service("scene/get_parts", timeout=240)
        get_parts = rospy.ServiceProxy("scene/get_parts", GetSceneParts)
        rest = get_parts(GetScenePartsRequest(type="fruit"))
        self.assertTrue(rest.success, rest.message)
        fruit = parts_of(rest.parts)
        self.assertGreater(len(fruit), 50)
        # The crown at (4, 3.35) from its aisle side: level with its outermost fruit, 1.2 m out.
        tree = [p for t, p in fruit.values() if abs(p[0] - 4.0) < 2.5 and p[1] > 0.5]
        outer = min(tree, key=lambda p: p[1])
        eye = (outer[0], outer[1] - 1.2, outer[2])
        yaw = math.pi / 2.0  # base x (forward) along world +y
        # front camera: 0.1 m ahead of the base, optical z forward, x right, y down (config/cameras.yaml).
        cam = (eye[0], eye[1] + 0.1, eye[2])

        images = {}
        image_sub = rospy.Subscriber("front/instance", Image, lambda m: images.__setitem__(m.header.stamp.to_nsec(), m),
                                     queue_size=100)
        odom_pub = rospy.Publisher("ground_truth/odometry", Odometry, queue_size=100)
        w, x, y, z = quat_yaw(yaw)

        def odom(t):
            o = Odometry()
            o.header.stamp = rospy.Time.from_sec(t)
            o.header.frame_id = "world"
            o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z = eye
            o.pose.pose.orientation.w, o.pose.pose.orientation.x = w, x
            o.pose.pose.orientation.y, o.pose.pose.orientation.z = y, z
            return o

        deadline = time.time() + 200
        while (odom_pub.get_num_connections() == 0 or image_sub.get_num_connections() == 0) and time.time() < deadline:
            time.sleep(0.1)
        for t in [0.0] + [s + 0.05 for s in INSTANTS_S]:
            odom_pub.publish(odom(t))
            time.sleep(0.2)
        # Every frame up to the last pose's stamp (a lockstep-free renderer renders them all).
        while max(images, default=0) < INSTANTS_S[-1] * 1e9 and time.time() < deadline:
            time.sleep(0.2)
        stamps = sorted(images)
        self.assertTrue(stamps, "no instance image")
        width, height = images[stamps[0]].width, images[stamps[0]].height
        # The front camera's intrinsics (config/cameras.yaml: 87 deg across; cx, cy at the centre).
        fx = (width / 2.0) / math.tan(math.radians(87.0) / 2.0)
        cx, cy = width / 2.0 - 0.5, height / 2.0 - 0.5

        def pixel(p):
            # world -> optical for a camera facing world +y: right = +x, down = -z, forward = +y.
            dx, dy, dz = p[0] - cam[0], p[1] - cam[1], p[2] - cam[2]
            if dy < 0.3:
                return None
            u, v = cx + fx * dx / dy, cy + fx * (-dz) / dy
            if 0 <= u < width - 0.5 and 0 <= v < height - 0.5:
                return int(round(u)), int(round(v))
            return None

        total_match = total_rest_match = 0
        for instant in INSTANTS_S:
            stamp = min(stamps, key=lambda s: abs(s - instant * 1e9))
            self.assertLess(abs(stamp - instant * 1e9), 40e6, "no frame near %.2f s" % instant)
            ids = array.array("i", images[stamp].data)
            moved = parts_of(get_parts(GetScenePartsRequest(type="fruit", stamp=rospy.Time(0, stamp))).parts)
            shown = match = rest_match = 0
            for pid, (_, p) in moved.items():
                rpx = pixel(fruit[pid][1])
                rest_match += rpx is not None and ids[rpx[1] * width + rpx[0]] == pid
                px = pixel(p)
                if px is None:
                    continue
                seen = ids[px[1] * width + px[0]]
                if seen not in fruit:
                    continue  # a leaf or a branch in front of it
                shown += 1
                match += seen == pid
            print("t = %.3f s: %d fruit centres show a fruit, %d the one projected there; %d rest-pose centres show theirs"
                  % (stamp * 1e-9, shown, match, rest_match))
            self.assertGreaterEqual(shown, 10, "too few fruit in view at %.2f s" % instant)
            self.assertGreaterEqual(match, 0.9 * shown, "the renderer's fruit are not where the scene manager says")
            total_match += match
            total_rest_match += rest_match
        # The fruit moved by more than their size, and the images show them moved: the centres at
        # rest find their fruit far less often (a static renderer or a static scene manager fails).
        self.assertGreater(total_match, 1.3 * total_rest_match, "the images do not show the canopy where it is now")

        # scene/moving_parts carries the same poses (its stamp's) when the clock runs.
        m = first_message("scene/moving_parts", PlantParts)
        self.assertIsNotNone(m, "no scene/moving_parts")
        again = parts_of(get_parts(GetScenePartsRequest(type="fruit", stamp=m.header.stamp)).parts)
        streamed = parts_of(m)
        self.assertEqual(set(streamed), set(fruit))
        for pid, (_, p) in streamed.items():
            self.assertEqual(p, again[pid][1])

        # scene/moving_markers: each fruit an octahedron (8 triangles) round the centre
        # scene/get_parts gives at the markers' stamp, in the parts' order.
        marker_array = first_message("scene/moving_markers", MarkerArray)
        self.assertIsNotNone(marker_array, "no scene/moving_markers")
        faces = [mk for mk in marker_array.markers if mk.ns == "moving_parts" and mk.id == 0]
        self.assertEqual(len(faces), 1)
        faces = faces[0]
        at = parts_of(get_parts(GetScenePartsRequest(type="fruit", stamp=faces.header.stamp)).parts)
        ordered = sorted(at)  # the moving parts go in id order
        self.assertEqual(len(faces.points), 24 * len(ordered))
        for k, pid in enumerate(ordered):
            pts = faces.points[24 * k:24 * (k + 1)]
            centre = [sum(getattr(q, a) for q in pts) / 24.0 for a in "xyz"]
            for a in range(3):
                self.assertAlmostEqual(centre[a], at[pid][1][a], delta=1e-4)


if __name__ == "__main__":
    rostest.rosrun("agri_fly", "canopy_in_wind", CanopyInWind)
