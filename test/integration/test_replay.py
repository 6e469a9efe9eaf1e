"""replay.launch (docs/mission.md, "Replay"): a recorded mission bag replays headless with what rviz
needs: robot_description, the scene rebuilt from the recorded file and seed (a changed file is an error),
the flown path rebuilt from ground_truth/odometry, the planner markers; all at the bag's times."""
import json
import signal
import subprocess
import sys

import rosbag

from conftest import roslaunch


CHECKER = r'''
import json, sys, time
import rospy
from nav_msgs.msg import Odometry, Path
from rosgraph_msgs.msg import Clock
from visualization_msgs.msg import MarkerArray
end_s, limit_s = float(sys.argv[1]), float(sys.argv[2])
seen = {"clock": [], "odometry": [], "path": None, "scene_markers": 0, "planner_markers": 0}
rospy.init_node("replay_checker", anonymous=True)
rospy.Subscriber("/clock", Clock, lambda m: seen["clock"].append(m.clock.to_sec()), queue_size=10000)
rospy.Subscriber("ground_truth/odometry", Odometry, lambda m: seen["odometry"].append(m.header.stamp.to_nsec()),
                 queue_size=100000)
rospy.Subscriber("mission/flown_path", Path, lambda m: seen.__setitem__("path", [p.header.stamp.to_nsec() for p in m.poses]))
rospy.Subscriber("scene/markers", MarkerArray, lambda m: seen.__setitem__("scene_markers", len(m.markers)))
rospy.Subscriber("planner/markers", MarkerArray,
                 lambda m: seen.__setitem__("planner_markers", seen["planner_markers"] + 1))
deadline = time.time() + limit_s
while time.time() < deadline and not (seen["scene_markers"] and seen["clock"] and seen["clock"][-1] >= end_s - 0.1):
    time.sleep(0.1)
time.sleep(1.0)
seen["robot_description"] = rospy.get_param("/robot_description", "")[:200]
print(json.dumps(seen))
'''


def bag_contents(path):
    stamps, planner, info = [], 0, None
    with rosbag.Bag(str(path)) as bag:
        start, end = bag.get_start_time(), bag.get_end_time()
        wanted = ["ground_truth/odometry", "planner/markers", "scene/plants"]
        for topic, msg, _ in bag.read_messages(topics=wanted + ["/" + t for t in wanted]):  # recorded relative
            topic = topic.lstrip("/")
            if topic == "ground_truth/odometry":
                stamps.append(msg.header.stamp.to_nsec())
            elif topic == "planner/markers":
                planner += 1
            else:
                info = msg
    return start, end, stamps, planner, info


def test_a_recorded_mission_replays_at_the_bags_times(ros_env, tmp_path):
    run = tmp_path / "run"
    # The whole almond mission: scene_manager (not in the start gate) publishes scene/plants some
    # 40 s into a run, after a short mission would be over.
    result = roslaunch(ros_env, "orchard_mission.launch", f"run_dir:={run}", "cameras:=[front]",
                       "collect_data:=false", "record:=true", timeout=900)
    bag = run / "mission.bag"
    assert bag.exists(), result.stdout[-3000:]
    start, end, stamps, planner_markers, info = bag_contents(bag)
    assert info is not None, "no scene/plants in the bag"
    assert info.scene == "almond_orchard" and info.scene_file_digest.startswith("fnv1a64:")
    assert planner_markers > 0

    log = open(tmp_path / "replay.log", "w")
    replay = subprocess.Popen(["roslaunch", "-p", ros_env["AGRI_FLY_TEST_PORT"], "agri_fly", "replay.launch",
                               f"bag:={bag}", "rate:=4"], env=ros_env, stdout=log, stderr=subprocess.STDOUT,
                              stdin=subprocess.DEVNULL)
    try:
        checker = subprocess.run([sys.executable, "-c", CHECKER, str(end), "400"], env=ros_env, capture_output=True,
                                 text=True, timeout=600)
    finally:
        replay.send_signal(signal.SIGINT)
        replay.wait(timeout=60)
        log.close()
    assert checker.returncode == 0, checker.stderr + (tmp_path / "replay.log").read_text()[-3000:]
    seen = json.loads(checker.stdout.strip().splitlines()[-1])
    assert "large_quad" in seen["robot_description"]
    assert seen["scene_markers"] > 0, (tmp_path / "replay.log").read_text()[-3000:]
    assert seen["planner_markers"] > 0
    # The bag's clock and stamps: simulated time runs over the bag's span, the messages are the recorded ones.
    assert seen["clock"] and start - 1e-6 <= min(seen["clock"]) and max(seen["clock"]) <= end + 1e-6
    assert max(seen["clock"]) >= end - 0.1  # rosbag play publishes the clock every 0.01 s x rate
    assert seen["odometry"] and set(seen["odometry"]) <= set(stamps)
    assert len(seen["odometry"]) > 0.5 * len(stamps) and max(seen["odometry"]) == stamps[-1]
    # The flown path: poses at recorded ground-truth stamps, 0.1 s apart, up to the end of the flight.
    path = seen["path"]
    assert path and set(path) <= set(stamps)
    assert all(b - a >= 99_000_000 for a, b in zip(path, path[1:]))
    assert path[-1] >= stamps[-1] - 1_100_000_000

    # A scene file that changed since the recording: a clear error, the launch ends.
    scene_copy = tmp_path / "scene.yaml"
    scene_copy.write_text(pathlib_text(info.scene_file) + "\n# edited\n")
    changed = tmp_path / "changed.bag"
    with rosbag.Bag(str(bag)) as src, rosbag.Bag(str(changed), "w") as dst:
        for topic, msg, t in src.read_messages(topics=["scene/plants", "/scene/plants"]):
            msg.scene_file = str(scene_copy)
            dst.write(topic, msg, t)
    result = roslaunch(ros_env, "replay.launch", f"bag:={changed}", f"scene_file:={scene_copy}", timeout=120)
    output = result.stdout + result.stderr
    assert f"{scene_copy} has fnv1a64:" in output and "the scene file changed" in output, output[-3000:]


def pathlib_text(path):
    with open(path) as f:
        return f.read()
