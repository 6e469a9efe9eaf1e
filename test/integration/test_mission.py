"""The orchard mission end to end: it completes without collision, its bag is closed and
analyses; one seed gives one flight; another planner can be swapped in; a GPS dropout ends well;
bad input stops everything with the file and key named."""
import hashlib
import json
import re
import math
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import rosbag
import yaml

from conftest import REPO, roslaunch

sys.path.insert(0, str(REPO / "scripts"))
import agri_fly_analysis as fa  # noqa: E402

SHORT = REPO / "test/fixtures/missions/almond_short.json"
# Navigation only (no data or chase cameras): the planner's depth camera is all a flight needs.
NAV = ("cameras:=[front]", "collect_data:=false")


def mission(env, run_dir, *args, launch="orchard_mission.launch", timeout=900):
    result = roslaunch(env, launch, f"run_dir:={run_dir}", *args, timeout=timeout)
    report_path = run_dir / "report.json"
    report = json.loads(report_path.read_text()) if report_path.exists() else None
    return result, report


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def leftovers(tmp_path):
    """Processes of this test still running (their command lines carry its ROS_HOME)."""
    ps = subprocess.run(["pgrep", "-af", str(tmp_path)], capture_output=True, text=True)
    return [l for l in ps.stdout.splitlines() if "pgrep" not in l]


MISSION_LAUNCHES = ("orchard_mission", "walnut_demo", "vineyard_mission", "greenhouse_mission",
                    "vertical_farm_mission")


def test_missions_fly_the_d455_depth_model_by_default():
    # The missions' navigation depth is the RealSense D455 model (docs/sensors.md), a preset the
    # shipped cameras config has; every flight in these tests flies it.
    presets = yaml.safe_load((REPO / "config/cameras.yaml").read_text())["effects_presets"]
    assert presets["d455"]["depth_stereo_baseline_m"] == 0.095
    for name in MISSION_LAUNCHES:
        args = {a.get("name"): a.get("default") for a in ET.parse(REPO / f"launch/{name}.launch").getroot().findall("arg")}
        assert args["depth_preset"] == "d455", name


def test_orchard_mission_completes_and_its_bag_analyses(ros_env, tmp_path):
    run = tmp_path / "almond"
    result, report = mission(ros_env, run, *NAV, "record:=true")
    assert report, result.stdout[-4000:] + result.stderr[-2000:]
    spec = json.loads((REPO / "config/missions/almond_orchard.json").read_text())
    assert report["success"], report
    assert report["collisions"] == 0
    assert report["waypoints_reached"] == report["waypoints_total"] == len(spec["waypoints"])
    assert report["duration_s"] < spec["time_limit_s"]
    # Measured 0.72 m (seed 1; docs/benchmarks.md: 0.71-0.78 m over seeds and speeds); the margin
    # allows other seeds of randomness in the planner, not a planner that flies into the canopy.
    assert report["min_clearance_m"] > 0.6, report
    # Flew the corridor: at least the straight-line distance start -> waypoints (1.5 m up and down).
    assert report["path_length_m"] > (55.0 - -4.0) + 2 * 1.5
    # A success ends quietly: no roslaunch banner for the mission manager, no URDF inertia warning.
    output = result.stdout + result.stderr
    assert "REQUIRED process" not in output, output[-3000:]
    assert "has an inertia specified" not in output

    bag = run / "mission.bag"
    info = subprocess.run(["rosbag", "info", "--yaml", str(bag)], capture_output=True, text=True, env=ros_env)
    assert info.returncode == 0, info.stderr  # closed and indexed (an unclosed bag needs reindexing)
    topics = {t["topic"].lstrip("/") for t in yaml.safe_load(info.stdout)["topics"]}
    for needed in ("ground_truth/odometry", "odometry", "command/rotor_speeds", "trajectory", "mission/status",
                   "ground_truth/clearance", "scene/plants", "scene/parts"):
        assert needed in topics

    out = tmp_path / "analysis"
    analysis = subprocess.run([str(REPO / "scripts/analyze_bag"), str(bag), "--out", str(out), "--mission",
                               str(REPO / "config/missions/almond_orchard.json")],
                              capture_output=True, text=True, env=ros_env, timeout=300)
    assert analysis.returncode == 0, analysis.stderr
    summary = json.loads((out / "summary.json").read_text())
    # Two independent accounts of one flight: the mission manager's (live) and the bag's (offline).
    assert abs(summary["path_length_m"] - report["path_length_m"]) < 0.02 * report["path_length_m"]
    assert abs(summary["min_clearance_m"] - report["min_clearance_m"]) < 1e-6
    assert summary["collisions"] == 0
    for png in ("map.png", "tracking.png", "estimation.png", "clearance.png", "speed.png"):
        assert (out / png).stat().st_size > 1000


def scene_loads(output, scene):
    """(built, read) counts of the nodes' "scene '<scene>' built / read from the cache" lines."""
    built = len(re.findall(rf"scene '{scene}' from \S+: built in", output))
    read = len(re.findall(rf"scene '{scene}' from \S+: read from the cache in", output))
    return built, read


def test_same_seed_same_mission_other_seed_differs(ros_env, tmp_path):
    # A fresh scene cache: the first launch's four scene users (simulator, renderer, scene manager,
    # mission manager) build the scene once and share it; every later launch reads it. Flight "b"
    # (scene read from the cache) must be flight "a" (scene built) bit for bit.
    env = dict(ros_env, AGRI_FLY_SCENE_CACHE=str(tmp_path / "scene_cache"))
    scene = json.loads(SHORT.read_text())["scene"]
    digests = []
    # The vehicle as one nodelet (the default) and as separate processes fly the same flight.
    for name, seed, nodelets in (("a", 3, "true"), ("b", 3, "true"), ("c", 4, "true"), ("d", 3, "false")):
        result, report = mission(env, tmp_path / name, *NAV, f"mission:={SHORT}", f"seed:={seed}",
                                 f"nodelets:={nodelets}")
        assert report and report["success"], result.stdout[-4000:]
        digests.append(digest(tmp_path / name / "ground_truth.csv"))
        built, read = scene_loads(result.stdout + result.stderr, scene)
        assert (built, read) == ((1, 3) if name == "a" else (0, 4)), (name, built, read, result.stdout[-3000:])
    assert digests[0] == digests[1]
    assert digests[0] != digests[2]
    assert digests[0] == digests[3]


def test_planner_swap(ros_env, tmp_path):
    run = tmp_path / "swap"
    result, report = mission(ros_env, run, *NAV, f"mission:={SHORT}", "planner:=straight_line", "record:=true")
    assert report and report["success"], result.stdout[-4000:]
    spec = json.loads(SHORT.read_text())
    waypoints = [w["position"] for w in spec["waypoints"]]
    assert report["collisions"] == 0
    assert report["waypoints_reached"] == report["waypoints_total"] == len(waypoints)
    assert "depth_planner (agri_fly/depth_planner)" not in result.stdout  # the default planner never started
    # The flight was planned by the swapped-in planner: every trajectory not sent by the mission
    # manager (take-off, landing) is the straight-line planner's, and each of its plans ends at a
    # waypoint (it flies straight at the goal and stops there).
    with rosbag.Bag(str(run / "mission.bag")) as bag:
        trajectories = [m for _, m, _ in bag.read_messages(topics=["/trajectory", "trajectory"])]
    planned = [m for m in trajectories if m.segments and m.source != "mission_manager"]
    assert {m.source for m in planned} == {"straight_line"}, {m.source for m in trajectories}
    for m in planned:
        end = fa.evaluate_trajectory(fa.trajectory_from_msg(m), m.start_time.to_sec() + 1e6)[0]
        assert min(math.dist(end, w) for w in waypoints) < 1e-6, end
    assert {tuple(fa.evaluate_trajectory(fa.trajectory_from_msg(m), 1e9)[0].round(6)) for m in planned} == \
        {tuple(round(v, 6) for v in w) for w in waypoints}  # every waypoint was planned to


def test_gps_dropout_ends_in_success_or_a_safe_abort(ros_env, tmp_path):
    sensors = yaml.safe_load((REPO / "config/sensors.yaml").read_text())
    sensors["gps"]["dropouts"] = [{"start_s": 12.0, "end_s": 15.0}]  # 3 s while flying to the waypoint
    config = tmp_path / "sensors_dropout.yaml"
    config.write_text(yaml.safe_dump(sensors))
    result, report = mission(ros_env, tmp_path / "dropout", *NAV, f"mission:={SHORT}", f"sensors_config:={config}")
    assert report, result.stdout[-4000:]
    assert report["collisions"] == 0
    if not report["success"]:  # a safe abort: a reason, and the vehicle came down under control
        assert report["reason"] and report["reason"] != "landed", report
        last = (tmp_path / "dropout/ground_truth.csv").read_text().splitlines()[-1].split(",")
        assert float(last[3]) < 0.2 and abs(float(last[10])) < 0.3, last


def bad_mission(ros_env, tmp_path, text):
    path = tmp_path / "bad.json"
    path.write_text(text)
    run = tmp_path / "run"
    result, report = mission(ros_env, run, *NAV, f"mission:={path}", "record:=true", timeout=300)
    assert report is None  # nothing reported as flown
    assert not leftovers(tmp_path)
    bag = run / "mission.bag"
    if bag.exists():  # if the recorder got going, its bag was closed properly
        assert subprocess.run(["rosbag", "info", str(bag)], capture_output=True, env=ros_env).returncode == 0
    assert not run.exists() or not list(run.glob("*.active"))  # no recorder's file left open
    return path, result.stdout + result.stderr


def test_malformed_mission_json(ros_env, tmp_path):
    path, out = bad_mission(ros_env, tmp_path, '{"name": "x", "waypoints": [[1, 2, 3],]}')
    assert f"mission_manager: {path}:" in out and "JSON" in out


def test_waypoint_inside_a_trunk(ros_env, tmp_path):
    spec = json.loads(SHORT.read_text())
    spec["waypoints"] = [{"position": [9.0, 3.35, 1.5]}, {"position": [5.5, 0.0, 1.0]}]  # a tree of row 0
    path, out = bad_mission(ros_env, tmp_path, json.dumps(spec))
    assert f"{path}: waypoints[1].position:" in out and "trunk" in out


def test_waypoint_outside_the_scene(ros_env, tmp_path):
    spec = json.loads(SHORT.read_text())
    spec["waypoints"] = [{"position": [300.0, 3.35, 1.5]}]
    path, out = bad_mission(ros_env, tmp_path, json.dumps(spec))
    assert f"{path}: waypoints[0].position:" in out and "outside the scene" in out


def test_unknown_scene_and_missing_mission_file(ros_env, tmp_path):
    result, report = mission(ros_env, tmp_path / "unknown", "scene:=moon_orchard", timeout=300)
    assert report is None and "moon_orchard" in result.stdout + result.stderr
    assert "almond_orchard" in result.stdout + result.stderr  # the known scenes are listed
    missing = tmp_path / "nope.json"
    result, report = mission(ros_env, tmp_path / "missing", *NAV, f"mission:={missing}", timeout=300)
    assert report is None and f"{missing}: cannot open file" in result.stdout + result.stderr
    assert not leftovers(tmp_path)


def test_walnut_demo_writes_annotated_images(ros_env, tmp_path):
    run = tmp_path / "walnut"
    result, report = mission(ros_env, run, "cameras:=[front, left, right]", launch="walnut_demo.launch")
    assert report and report["success"], result.stdout[-4000:]
    dataset = run / "dataset"
    coco = json.loads((dataset / "annotations.json").read_text())
    images = {image["id"]: image for image in coco["images"]}
    assert images, "the side cameras saved no frame"
    for image in images.values():  # every listed image exists and has its stated size
        png = dataset / image["file_name"]
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (image["width"], image["height"]) == (1280, 960)
    fruit_ids = {c["id"] for c in coco["categories"] if c["supercategory"] == "fruit"}
    fruits = [a for a in coco["annotations"] if a["category_id"] in fruit_ids]
    assert fruits, "no walnut annotated"
    for a in fruits:  # boxes inside their image, area no larger than the box
        x, y, w, h = a["bbox"]
        image = images[a["image_id"]]
        assert 0 <= x and 0 <= y and x + w <= image["width"] and y + h <= image["height"]
        assert 0 < a["area"] <= w * h
    # The report counts distinct fruits annotated; the dataset has at least that many distinct part ids.
    assert report["fruits_imaged"] == len({a["attributes"]["part_id"] for a in fruits})
    # Both side cameras, and only while the mission captured (flying to waypoints 1 and 2).
    cameras = {image.get("camera") for image in images.values()}
    assert cameras == {"left", "right"}, cameras
    stamps = sorted(image["stamp_ns"] * 1e-9 for image in images.values())
    assert stamps[-1] - stamps[0] < report["duration_s"] - 5.0  # not during take-off, the last leg, landing
