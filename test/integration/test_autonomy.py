"""The built-in autonomy flies what users write: every shipped scene mission, a row switch from a
start facing the wrong way, and a user's C++ planner loaded by class name (navigation-only cameras)."""
import json
import signal
import subprocess
import time

import pytest

from conftest import REPO
from test_mission import NAV, SHORT, mission

ROW_SWITCH = REPO / "test/fixtures/missions/almond_row_switch.json"


@pytest.mark.parametrize("launch", ["vineyard_mission.launch", "greenhouse_mission.launch",
                                    "vertical_farm_mission.launch"])
def test_shipped_scene_mission_succeeds(ros_env, tmp_path, launch):
    result, report = mission(ros_env, tmp_path / "run", *NAV, launch=launch)
    assert report, result.stdout[-4000:]
    assert report["success"], (report["reason"], result.stdout[-3000:])
    assert report["end_reason"] == "completed"
    assert report["collisions"] == 0
    assert report["waypoints_reached"] == report["waypoints_total"]


def test_row_switch_from_a_start_facing_away(ros_env, tmp_path):
    # Facing west with the goal east: the estimator must start at the same yaw (it used to start at
    # 0 and the vehicle ran away on take-off), the planner turns in place first, and the route
    # layer takes the second leg round the row's west end instead of through the row.
    result, report = mission(ros_env, tmp_path / "run", *NAV, f"mission:={ROW_SWITCH}", "initial_yaw:=3.14159")
    assert report, result.stdout[-4000:]
    assert report["success"], (report["reason"], result.stdout[-3000:])
    assert report["collisions"] == 0
    assert report["route_goals_passed"] >= 1
    assert report["planner_behaviour_frames"].get("turn_in_place", 0) > 0
    # Round the row end, not through it: where the path crosses the row's line (y = 6.7) it is west
    # of the first tree (x = 0) and its canopy.
    rows = [line.split(",") for line in (tmp_path / "run/ground_truth.csv").read_text().splitlines()[1:]]
    crossing = [float(r[1]) for r in rows if 5.7 < float(r[2]) < 7.7]
    assert crossing and max(crossing) < -2.0, max(crossing)


def test_cpp_planner_plugin_swaps_in(ros_env, tmp_path):
    result, report = mission(ros_env, tmp_path / "run", *NAV, f"mission:={SHORT}", "planner_class:=agri_fly/LinePlanner")
    assert report and report["success"], result.stdout[-4000:]
    assert "agri_fly/LinePlanner" in result.stdout  # the node says which planner it loaded


def test_mission_to_a_walled_in_waypoint_is_refused_before_flight(ros_env, tmp_path):
    # The waypoint stands 3 m clear of everything, but four benches wall it in: no route keeps the
    # vehicle plus margin clear of them. Refused at start-up, naming the file and the waypoint.
    scene = REPO / "test/fixtures/scenes/walled_plot.yaml"
    spec = {"name": "walled", "scene": "walled_plot", "start": {"position": [-9.0, 0.0, 0.0], "yaw_deg": 0.0},
            "takeoff_altitude_m": 1.0, "waypoints": [{"position": [0.0, 0.0, 1.0]}]}
    path = tmp_path / "walled.json"
    path.write_text(json.dumps(spec))
    result, report = mission(ros_env, tmp_path / "run", *NAV, f"scene:={scene}", f"mission:={path}", timeout=300)
    assert report is None
    out = result.stdout + result.stderr
    assert f"{path}: waypoints[0]: no route" in out, out[-3000:]
    assert "narrower than the vehicle plus margin, or walled in" in out


def test_ctrl_c_mid_mission_still_writes_a_report(ros_env, tmp_path):
    run = tmp_path / "run"
    launch = subprocess.Popen(["roslaunch", "-p", ros_env["AGRI_FLY_TEST_PORT"], "agri_fly", "orchard_mission.launch",
                               f"run_dir:={run}", f"mission:={SHORT}", *NAV], env=ros_env, stdin=subprocess.DEVNULL,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 600
    for line in launch.stdout:  # until the vehicle is on its way
        if "flying to waypoint 1" in line or time.time() > deadline:
            break
    launch.send_signal(signal.SIGINT)  # what Ctrl-C sends
    launch.communicate(timeout=120)
    report = json.loads((run / "report.json").read_text())
    assert report["success"] is False
    assert report["end_reason"] == "interrupted"
    assert "flying" in report["reason"]
    assert report["simulated_s"] > 0 and (run / "ground_truth.csv").stat().st_size > 0
