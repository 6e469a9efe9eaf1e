"""Bag replay into state_estimator alone: a figure-8 flown on ground truth is recorded (at test
time, into the test's own folder), then test/replay/estimator_replay.test plays its IMU and GPS into
a fresh state_estimator and checks the estimate against the recorded truth."""
import subprocess

import numpy as np
import rosbag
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
    assert not (run / "figure8.bag.active").exists()
    assert_bag_is_complete(bag, duration_s=config["time_limit_s"])
    replay = subprocess.run(["rostest", "--text",
                             str(REPO / "test/replay/estimator_replay.test"), f"bag:={bag}"],
                            env=ros_env, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    out = replay.stdout + replay.stderr
    assert replay.returncode == 0, out[-6000:]
    assert "RESULT: SUCCESS" in out and "FAILED (failures" not in out, out[-6000:]


def assert_bag_is_complete(bag_path, duration_s):
    """bag_recorder's promise (docs/mission.md, "Recording"): every sample the simulator published
    is in the bag, each stamped message filed at its stamp. The IMU and ground truth come every
    2 ms tick and the GPS every 0.1 s, from t = 0 to the end of the flight."""
    stamps, filed_at_stamp = {}, True
    with rosbag.Bag(str(bag_path)) as bag:
        for topic, msg, t in bag.read_messages(topics=["imu", "ground_truth/odometry", "gps/fix", "gps/velocity"]):
            stamps.setdefault(topic, []).append(msg.header.stamp.to_nsec())
            filed_at_stamp &= t.to_nsec() == max(msg.header.stamp.to_nsec(), 1)
    assert filed_at_stamp, "a stamped message was not filed at its stamp"
    for topic, period_ns in [("imu", 2_000_000), ("ground_truth/odometry", 2_000_000),
                             ("gps/fix", 100_000_000), ("gps/velocity", 100_000_000)]:
        s = np.array(stamps.get(topic, []), dtype=np.int64)
        assert len(s) > 0, f"{topic}: not recorded"
        assert s[0] == 0, f"{topic}: the first sample (t = 0) is missing"
        gaps = np.flatnonzero(np.diff(s) != period_ns)
        assert gaps.size == 0, f"{topic}: {gaps.size} gaps, the first after {s[gaps[0]] * 1e-9:.3f} s"
        assert s[-1] * 1e-9 > 0.5 * duration_s, f"{topic}: ends at {s[-1] * 1e-9:.1f} s"
