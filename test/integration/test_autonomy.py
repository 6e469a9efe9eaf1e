"""The built-in autonomy flies what users write: every shipped scene mission, a row switch from a
start facing the wrong way, and a user's C++ planner loaded by class name (navigation-only cameras)."""
import json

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


def test_mission_through_an_aisle_too_narrow_is_refused_before_flight(ros_env, tmp_path):
    # The aisle between two strawberry tables is ~1.2 m wide: narrower than the vehicle (0.75 m)
    # plus margin. Refused at start-up, naming the file and the waypoint; nothing flies.
    spec = {"name": "strawberry_aisle", "scene": "greenhouse",
            "start": {"position": [-2.0, 1.75, 0.0], "yaw_deg": 0.0}, "takeoff_altitude_m": 1.5,
            "waypoints": [{"position": [8.0, 1.75, 1.5]}, {"position": [16.0, 1.75, 1.5]}]}
    path = tmp_path / "aisle.json"
    path.write_text(json.dumps(spec))
    result, report = mission(ros_env, tmp_path / "run", *NAV, "scene:=greenhouse", f"mission:={path}", timeout=300)
    assert report is None
    out = result.stdout + result.stderr
    assert f"{path}: waypoints[0]: no route" in out, out[-3000:]
    assert "narrower than the vehicle plus margin" in out
