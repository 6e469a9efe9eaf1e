"""`catkin_make install` gives a working install space: the package's data is installed and the
installed programs find it there, not in the source tree (CMake's install of the built workspace
into a temporary prefix, the same rules `catkin_make install` runs)."""
import os
import pathlib
import select
import subprocess
import time

import pytest

NODES = ["quadcopter_sim", "state_estimator", "controller", "depth_planner", "renderer", "scene_manager",
         "mission_manager", "figure8_mission", "generate_scene_tool"]


def workspace_build_dir():
    """The catkin build folder of the devel space on CMAKE_PREFIX_PATH."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        devel = pathlib.Path(prefix)
        build = devel.parent / "build"
        if (devel / "lib" / "agri_fly").is_dir() and (build / "CMakeCache.txt").exists():
            return build
    pytest.fail("no catkin build folder next to a devel space on CMAKE_PREFIX_PATH (source devel/setup.bash)")


@pytest.fixture(scope="module")
def install_prefix(tmp_path_factory):
    prefix = tmp_path_factory.mktemp("install")
    result = subprocess.run(["cmake", "--install", str(workspace_build_dir()), "--prefix", str(prefix)],
                            capture_output=True, text=True, timeout=170, stdin=subprocess.DEVNULL)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    return prefix


def installed_env(prefix, base=None):
    """An environment that knows nothing of the source tree or the devel space."""
    env = dict(base or os.environ)
    for key in ("ROS_PACKAGE_PATH", "AGRI_FLY_DATA_DIR", "CMAKE_PREFIX_PATH", "CATKIN_DEVEL_PREFIX"):
        env.pop(key, None)
    env["LD_LIBRARY_PATH"] = str(prefix / "lib")
    return env


def test_install_space_holds_the_data_and_programs(install_prefix):
    share = install_prefix / "share" / "agri_fly"
    for folder in ("config", "scenes", "models", "launch", "scripts", "rviz"):
        assert (share / folder).is_dir(), folder
    for path in ("package.xml", "config/timing.yaml", "scenes/almond_orchard.yaml", "nodelet_plugins.xml",
                 "scripts/straight_line_planner", "launch/orchard_mission.launch"):
        assert (share / path).is_file(), path
    assert os.access(share / "scripts" / "straight_line_planner", os.X_OK)
    for node in NODES:
        assert os.access(install_prefix / "lib" / "agri_fly" / node, os.X_OK), node
    for library in ("libagri_fly_ros_conversions.so", "libagri_fly_nodelets.so", "libagri_fly_scene.so",
                    "libagri_fly_node_controller.so", "libagri_fly_node_state_estimator.so",
                    "libagri_fly_node_quadcopter_sim.so"):
        assert (install_prefix / "lib" / library).is_file(), library
    # The nodes whose classes live in libraries find them in the prefix alone.
    for node in ("controller", "state_estimator", "quadcopter_sim"):
        result = subprocess.run(["ldd", str(install_prefix / "lib" / "agri_fly" / node)], env=installed_env(install_prefix),
                                capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL)
        assert result.returncode == 0 and "not found" not in result.stdout, node + ": " + result.stdout


def test_installed_tool_finds_a_scene_in_the_install_space(install_prefix, tmp_path):
    share = install_prefix / "share" / "agri_fly"
    result = subprocess.run([str(install_prefix / "lib" / "agri_fly" / "generate_scene_tool"), "vertical_farm"],
                            cwd=tmp_path, env=installed_env(install_prefix), capture_output=True, text=True,
                            timeout=120, stdin=subprocess.DEVNULL)
    assert result.returncode == 0, result.stdout + result.stderr
    assert f"from {share}/scenes/vertical_farm.yaml" in result.stdout, result.stdout
    # Without an install space around it or a ROS_PACKAGE_PATH, the tool says where it looked.
    stray = tmp_path / "lib" / "agri_fly" / "generate_scene_tool"
    stray.parent.mkdir(parents=True)
    stray.write_bytes((install_prefix / "lib" / "agri_fly" / "generate_scene_tool").read_bytes())
    stray.chmod(0o755)
    lost = subprocess.run([str(stray), "vertical_farm"], cwd=tmp_path, env=installed_env(install_prefix),
                          capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert lost.returncode != 0
    assert "agri_fly data: not found" in lost.stderr + lost.stdout


def test_installed_node_finds_a_scene_in_the_install_space(install_prefix, roscore):
    share = install_prefix / "share" / "agri_fly"
    env = installed_env(install_prefix, roscore)
    env["ROSCONSOLE_STDOUT_LINE_BUFFERED"] = "1"  # the log line reaches the pipe when written
    node = subprocess.Popen([str(install_prefix / "lib" / "agri_fly" / "scene_manager"), "_scene:=vertical_farm",
                             f"_config:={share}/config/scene_manager.yaml"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
    lines = []
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            if not select.select([node.stdout], [], [], max(0.0, deadline - time.time()))[0]:
                break
            line = node.stdout.readline()
            if not line:
                break
            lines.append(line)
            if "scene_manager: scene 'vertical_farm' from" in line:
                break
    finally:
        node.terminate()
        try:
            node.wait(timeout=10)
        except subprocess.TimeoutExpired:
            node.kill()
    log = "".join(lines)
    assert f"from {share}/scenes/vertical_farm.yaml" in log, log
