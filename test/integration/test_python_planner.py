"""The Python planner package of docs/planner_interface.md ("Python planner", scripts/my_planner)
flies a mission when launched as its own package, under the name given as planner:=."""
import json
import os
import subprocess

from conftest import REPO, roslaunch

PACKAGE = REPO / "scripts/my_planner"
SHORT = REPO / "test/fixtures/missions/almond_short.json"


def test_my_planner_package_flies_a_mission(ros_env, tmp_path):
    env = dict(ros_env, ROS_PACKAGE_PATH=f"{PACKAGE}:{ros_env.get('ROS_PACKAGE_PATH', '')}")
    found = subprocess.run(["rospack", "find", "my_planner"], env=env, capture_output=True, text=True)
    assert found.returncode == 0 and found.stdout.strip() == str(PACKAGE), found.stderr
    run = tmp_path / "run"
    # Another name than the package's: the node is named after planner:=, as the lockstep requires.
    result = roslaunch(env, "orchard_mission.launch", f"run_dir:={run}", f"mission:={SHORT}", "cameras:=[front]",
                       "collect_data:=false", "planner:=mine",
                       f"planner_launch:={PACKAGE}/launch/my_planner.launch", timeout=900)
    report_path = run / "report.json"
    assert report_path.exists(), result.stdout[-4000:] + result.stderr[-2000:]
    report = json.loads(report_path.read_text())
    assert report["success"], report
    assert report["waypoints_reached"] == 1 and report["collisions"] == 0
    assert os.access(PACKAGE / "nodes/my_planner", os.X_OK)
