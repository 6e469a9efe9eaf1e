"""A dataset survives its renderer: SIGKILLed mid-capture, the renderer leaves annotation lines
whose images are all on disk and at most one frame's images without a line; merge_dataset then
makes annotations.json list exactly the images on disk (docs/renderer.md, "Dataset writer")."""
import json
import os
import signal
import subprocess
import time

from conftest import REPO

MISSION = REPO / "test/fixtures/missions/walnut_capture_short.json"


def renderer_pid(tmp_path):
    """The renderer of this test's launch (its command line carries the test's ROS_HOME)."""
    ps = subprocess.run(["pgrep", "-f", f"__name:=renderer .*{tmp_path}"], capture_output=True, text=True)
    pids = [int(p) for p in ps.stdout.split()]
    return pids[0] if pids else None


def lines_of(dataset):
    path = dataset / "annotations.jsonl"
    text = path.read_bytes().decode() if path.exists() else ""
    return [json.loads(l) for l in text.split("\n")[:-1]]  # the last piece: "" or a line cut short


def test_renderer_killed_mid_capture_leaves_a_consistent_dataset(ros_env, tmp_path):
    run = tmp_path / "walnut"
    dataset = run / "dataset"
    log = open(tmp_path / "launch.log", "w")  # a pipe could fill up and stall the launch
    launch = subprocess.Popen(
        ["roslaunch", "-p", ros_env["AGRI_FLY_TEST_PORT"], "agri_fly", "walnut_demo.launch", f"run_dir:={run}",
         f"mission:={MISSION}", "cameras:=[front, left, right]"],
        env=ros_env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    try:
        deadline = time.time() + 600
        while time.time() < deadline and len(lines_of(dataset)) < 4:
            assert launch.poll() is None, "the mission ended before capturing"
            time.sleep(0.05)
        assert len(lines_of(dataset)) >= 4, "no capture within 600 s"
        pid = renderer_pid(tmp_path)
        assert pid, "renderer not found"
        os.kill(pid, signal.SIGKILL)
        launch.wait(timeout=120)  # the renderer is required: the launch ends
    finally:
        if launch.poll() is None:
            launch.send_signal(signal.SIGINT)
            launch.wait(timeout=60)
        log.close()

    # As the kill left it: every complete line's files exist; at most one frame's PNGs lack a line.
    lines = lines_of(dataset)
    for line in lines:
        for key in ("file_name", "depth_file", "instance_file"):
            assert (dataset / line["image"][key]).is_file(), line["image"][key]
    rgb_on_disk = [p for p in (dataset / "images").iterdir() if p.suffix == ".png"]
    assert len(lines) <= len(rgb_on_disk) <= len(lines) + 1

    merged = subprocess.run(["rosrun", "agri_fly", "merge_dataset", str(dataset)], env=ros_env,
                            capture_output=True, text=True, timeout=120)
    assert merged.returncode == 0, merged.stderr
    coco = json.loads((dataset / "annotations.json").read_text())
    listed = set()
    for image in coco["images"]:
        for key in ("file_name", "depth_file", "instance_file"):
            assert (dataset / image[key]).is_file()
            listed.add(image[key])
    on_disk = {f"{sub}/{p.name}" for sub in ("images", "depth", "instance") for p in (dataset / sub).iterdir()}
    assert on_disk == listed
    assert len(coco["images"]) == len(lines)
    image_ids = {image["id"] for image in coco["images"]}
    assert all(a["image_id"] in image_ids for a in coco["annotations"])
    assert not [p for p in dataset.rglob("*.tmp")]
