"""Bag replay into state_estimator alone: a figure-8 flown on ground truth is recorded (at test
time, into the test's own folder), then test/replay/estimator_replay.test plays its IMU and GPS into
a fresh state_estimator and checks the estimate against the recorded truth."""
import subprocess

import yaml

from conftest import REPO, roslaunch


def test_replayed_figure8_estimate_follows_the_recorded_truth(ros_env, tmp_path):
    # The vehicle rests for 20 s of simulated time before taking off, so that the bag (whose recorder
    # connects a moment after the simulator starts) holds the still period the estimator aligns on.
    config = yaml.safe_load((REPO / "config/figure8.yaml").read_text())
    config["start_time_s"] = 20.0
    config["time_limit_s"] = config["time_limit_s"] + 20.0
    config_path = tmp_path / "figure8.yaml"
    config_path.write_text(yaml.safe_dump(config))
    run = tmp_path / "figure8"
    result = roslaunch(ros_env, "fly_figure8.launch", f"run_dir:={run}", "estimator:=false", "record:=true",
                       f"figure8_config:={config_path}", timeout=600)
    bag = run / "figure8.bag"
    assert bag.exists() and (run / "report.json").exists(), result.stdout[-4000:] + result.stderr[-2000:]
    replay = subprocess.run(["rostest", "--text",
                             str(REPO / "test/replay/estimator_replay.test"), f"bag:={bag}"],
                            env=ros_env, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    out = replay.stdout + replay.stderr
    assert replay.returncode == 0, out[-6000:]
    assert "RESULT: SUCCESS" in out and "FAILED (failures" not in out, out[-6000:]
