"""Every rviz config has the Displays panel (a user sees each display's status and can switch it off),
and scripts/setup installs rviz, which every launch's rviz:=true starts."""
import re

import yaml

from conftest import REPO


def test_every_rviz_config_has_the_displays_panel():
    configs = sorted((REPO / "rviz").glob("*.rviz"))
    assert configs
    for path in configs:
        config = yaml.safe_load(path.read_text())
        panels = [p.get("Class") for p in config.get("Panels") or []]
        assert "rviz/Displays" in panels, f"{path.name}: no Displays panel"
        assert config["Visualization Manager"]["Displays"], f"{path.name}: no displays"


def test_setup_installs_what_the_launch_files_start():
    setup = (REPO / "scripts/setup").read_text()
    packages = set(re.search(r"packages=\((.*?)\n\)", setup, re.S).group(1).split())
    launched = set()
    for launch in (REPO / "launch").rglob("*.launch"):
        launched |= set(re.findall(r'pkg="([a-z_]+)"', launch.read_text()))
    # ROS package -> the Debian package that ships it
    debian = {"rviz": "rviz", "rosbag": "python3-rosbag", "nodelet": "libnodeletlib-tools",
              "robot_state_publisher": "ros-robot-state-publisher"}
    for pkg in sorted(launched - {"agri_fly"}):
        assert pkg in debian, f"launch files start {pkg}: which Debian package ships it?"
        assert debian[pkg] in packages, f"scripts/setup does not install {debian[pkg]} (for {pkg})"
