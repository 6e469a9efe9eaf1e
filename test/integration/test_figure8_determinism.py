"""Two lockstep figure-8 flights with one seed are identical bit for bit; another seed differs."""
import hashlib
import json

from conftest import roslaunch


def fly(env, run_dir, seed, *args):
    result = roslaunch(env, "fly_figure8.launch", f"run_dir:={run_dir}", f"seed:={seed}", *args)
    report = json.loads((run_dir / "report.json").read_text())
    assert report["success"], result.stdout[-3000:]
    # A digest, not the 3 MB file: pytest's diff of two large byte strings would take minutes.
    return hashlib.sha256((run_dir / "ground_truth.csv").read_bytes()).hexdigest(), report


def test_same_seed_same_flight(ros_env, tmp_path):
    first, report = fly(ros_env, tmp_path / "a", 7)
    second, _ = fly(ros_env, tmp_path / "b", 7)
    other, _ = fly(ros_env, tmp_path / "c", 8)
    assert report["samples"] > 10000
    assert first == second
    assert first != other  # the seed reaches the sensor noise the controller sees
    assert report["figure8_rmse_m"] < 0.20  # flown on the IMU/GPS estimate: below 20 cm (docs/estimator.md)

