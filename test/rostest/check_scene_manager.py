#!/usr/bin/python3
"""rostest: scene/plants + scene/parts cover the scene's parts exactly once, each inside its plant's
bounds; scene/get_parts by plant and by type and scene/export agree with the stream."""
import csv
import os
import shutil
import tempfile
import time
import unittest

import rospy
import rostest
from agri_fly.msg import PlantArray, PlantParts
from agri_fly.srv import ExportScene, GetSceneParts, GetScenePartsRequest


class SceneManagerGroundTruth(unittest.TestCase):
    def test_stream_services_export(self):
        rospy.init_node("check_scene_manager")
        plants, parts = [], {}
        rospy.Subscriber("scene/plants", PlantArray, plants.append)
        rospy.Subscriber("scene/parts", PlantParts, lambda m: parts.setdefault(m.plant_id, []).append(m),
                         queue_size=None)
        deadline = time.time() + 200
        while time.time() < deadline and not rospy.is_shutdown():
            if plants and sum(len(v) for v in parts.values()) >= len(plants[0].plants) + len(plants[0].fixtures):
                break
            time.sleep(0.2)
        self.assertTrue(plants, "no scene/plants")
        scene = plants[0]
        self.assertEqual(scene.scene, "vineyard")
        self.assertTrue(50 < len(scene.plants) <= 60, len(scene.plants))  # 5 rows x 12 vines, 3 % missing
        ids = [i for messages in parts.values() for m in messages for i in m.ids]
        self.assertEqual(len(ids), scene.part_count, "every part streamed once")
        self.assertEqual(sorted(ids), list(range(1, scene.part_count + 1)))
        trunks = 0
        for info in scene.plants:
            (message,) = parts[info.plant_id]
            self.assertEqual(list(message.ids), list(range(info.first_part_id, info.first_part_id + info.part_count)))
            trunks += sum(1 for t in message.types if t == 1)
            lo, hi = info.bounds_min, info.bounds_max
            for k in range(len(message.ids)):
                x, y, z = message.positions[3 * k:3 * k + 3]
                self.assertTrue(lo.x - 0.05 <= x <= hi.x + 0.05 and lo.y - 0.05 <= y <= hi.y + 0.05 and
                                lo.z - 0.05 <= z <= hi.z + 0.05, f"part {message.ids[k]} outside plant {info.plant_id}")

        rospy.wait_for_service("scene/get_parts", 30)
        get_parts = rospy.ServiceProxy("scene/get_parts", GetSceneParts)
        some = scene.plants[7]
        reply = get_parts(GetScenePartsRequest(plant_id=some.plant_id))
        self.assertTrue(reply.success, reply.message)
        self.assertEqual(len(reply.parts.ids), some.part_count)
        reply = get_parts(GetScenePartsRequest(type="trunk"))
        self.assertTrue(reply.success, reply.message)
        self.assertEqual(len(reply.parts.ids), trunks)
        self.assertTrue(all(t == 1 for t in reply.parts.types))
        bad = get_parts(GetScenePartsRequest(type="twig"))
        self.assertFalse(bad.success)

        rospy.wait_for_service("scene/export", 30)
        export = rospy.ServiceProxy("scene/export", ExportScene)
        # A relative directory is a folder in the scene manager's run root; paths that leave the
        # run root are refused and nothing is written.
        out = f"scene_export_test_{os.getpid()}"
        reply = export(directory=out, ground_truth=True, mesh_formats=["ply"], lod=1)
        self.assertTrue(reply.success, reply.message)
        try:
            csv_files = [f for f in reply.files if f.endswith(".csv")]
            self.assertTrue(csv_files and all(os.path.exists(f) for f in reply.files))
            self.assertTrue(all(os.path.basename(os.path.dirname(f)) == out for f in reply.files), reply.files)
            with open(csv_files[0]) as f:
                rows = list(csv.reader(f))
            self.assertEqual(len(rows) - 1, scene.part_count)
        finally:
            shutil.rmtree(os.path.dirname(reply.files[0]), ignore_errors=True)
        outside = tempfile.mkdtemp(prefix="agri_fly_scene_export_")
        try:
            for directory, why in ((f"{out}/../../x", "must not contain '..'"), (outside, "is outside the run root")):
                refused = export(directory=directory, ground_truth=True, mesh_formats=["ply"], lod=1)
                self.assertFalse(refused.success, directory)
                self.assertIn(f"scene/export: directory: '{directory}' {why}", refused.message)
            self.assertEqual(os.listdir(outside), [])
        finally:
            shutil.rmtree(outside, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("agri_fly", "scene_manager_ground_truth", SceneManagerGroundTruth)
