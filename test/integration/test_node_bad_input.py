"""Nodes given bad configuration exit non-zero with an error naming the file and the key."""
import os
import pathlib
import subprocess

from conftest import REPO


def node_binary(node):
    """The node's executable in the catkin devel space on CMAKE_PREFIX_PATH."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        candidate = pathlib.Path(prefix) / "lib" / "agri_fly" / node
        if candidate.exists():
            return str(candidate)
    raise FileNotFoundError(f"{node}: not built (is the workspace's setup.bash sourced?)")


def run_node(env, node, params, timeout=30):
    args = [node_binary(node)] + [f"_{k}:={v}" for k, v in params.items()]
    return subprocess.run(args, env=env, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def sim_params(**overrides):
    params = {"config": REPO / "config/sim.yaml", "sensors_config": REPO / "config/sensors.yaml",
              "airframe_urdf": REPO / "models/large_quad.urdf"}
    params.update(overrides)
    return params


def test_sim_rejects_non_numeric_value(roscore, tmp_path):
    bad = tmp_path / "sim.yaml"
    bad.write_text((REPO / "config/sim.yaml").read_text().replace("physics_step_s: 0.001", "physics_step_s: fast"))
    result = run_node(roscore, "quadcopter_sim", sim_params(config=bad))
    assert result.returncode != 0
    assert f"{bad}: physics_step_s: expected a number" in result.stdout + result.stderr


def test_sim_rejects_zero_mass_urdf(roscore, tmp_path):
    bad = tmp_path / "zero_mass.urdf"
    bad.write_text((REPO / "models/large_quad.urdf").read_text().replace('mass value="0.76"', 'mass value="0"'))
    result = run_node(roscore, "quadcopter_sim", sim_params(airframe_urdf=bad))
    assert result.returncode != 0
    assert f"{bad}: link[base_link]/inertial/mass: must be positive" in result.stdout + result.stderr


def test_sim_rejects_missing_file(roscore, tmp_path):
    missing = tmp_path / "nope.yaml"
    result = run_node(roscore, "quadcopter_sim", sim_params(sensors_config=missing))
    assert result.returncode != 0
    assert f"{missing}: cannot open file" in result.stdout + result.stderr


def test_controller_rejects_missing_gain(roscore, tmp_path):
    text = (REPO / "config/controller.yaml").read_text()
    lines = [l for l in text.splitlines() if not l.strip().startswith("natural_frequency_radps")]
    assert len(lines) < len(text.splitlines()), "test expects a natural_frequency_radps key"
    bad = tmp_path / "controller.yaml"
    bad.write_text("\n".join(lines) + "\n")
    result = run_node(roscore, "controller", {"config": bad, "airframe_urdf": REPO / "models/large_quad.urdf"})
    assert result.returncode != 0
    assert str(bad) in result.stdout + result.stderr
    assert "natural_frequency_radps: missing" in result.stdout + result.stderr


def test_sim_refuses_a_misspelt_key(roscore, tmp_path):
    bad = tmp_path / "sim.yaml"
    text = (REPO / "config/sim.yaml").read_text()
    assert "\ntf_rate_hz:" in text
    bad.write_text(text.replace("\ntf_rate_hz:", "\ntf_rat_hz:"))
    result = run_node(roscore, "quadcopter_sim", sim_params(config=bad))
    assert result.returncode != 0
    assert f"{bad}: tf_rat_hz: unknown key; did you mean 'tf_rate_hz'?" in result.stdout + result.stderr


def test_renderer_refuses_a_depth_rate_off_the_timing_contract(roscore, tmp_path):
    """The front camera's rate changed alone: a start-up error naming both files, not a simulator
    waiting forever for 30 Hz frames."""
    bad = tmp_path / "cameras.yaml"
    text = (REPO / "config/cameras.yaml").read_text()
    front = "  - name: front\n    rate_hz: 30\n"
    assert front in text
    bad.write_text(text.replace(front, "  - name: front\n    rate_hz: 20\n"))
    result = run_node(roscore, "renderer", {"config": bad, "scene": "vertical_farm"})
    out = result.stdout + result.stderr
    assert result.returncode != 0
    assert f"{bad}: cameras[0].rate_hz: 20 Hz disagrees with the timing contract" in out, out
    assert "config/timing.yaml: depth_rate_hz = 30 Hz" in out, out


def test_renderer_refuses_a_night_or_malformed_sun_time(roscore):
    """sun_time:= moves the config's sun through the day; a time of night or no time at all stops
    the renderer naming the parameter."""
    for sun_time, why in (("2026-06-21T01:00:00-07:00", "the sun is below the horizon at 2026-06-21T01:00:00-07:00"),
                          ("tomorrow", "'tomorrow' is not an ISO 8601 time")):
        result = run_node(roscore, "renderer", {"config": REPO / "config/cameras.yaml", "scene": "vertical_farm",
                                                "sun_time": sun_time})
        out = result.stdout + result.stderr
        assert result.returncode != 0
        assert "ROS parameter server: /renderer/sun_time: " + why in out, out


def test_scene_manager_rejects_bad_sway_before_building(roscore, tmp_path):
    bad = tmp_path / "sim.yaml"
    bad.write_text((REPO / "config/sim.yaml").read_text() + "sway:\n  damping_ratio: 1.5\n")
    result = run_node(roscore, "scene_manager", {"scene": "vineyard", "sim_config": bad, "wind_speed_mps": 3.0})
    assert result.returncode != 0
    assert f"{bad}: sway.damping_ratio: must be below 1" in result.stdout + result.stderr
