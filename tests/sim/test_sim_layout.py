"""Workspace layout: three real ament_python packages, installed where `ros2 run` looks for them."""

from __future__ import annotations

import configparser
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import INSTALL, REPO, executable

pytestmark = pytest.mark.timeout(120)

PACKAGES = ("ppdw_sim", "ppdw_evolve", "ppdw_servo_bridge")
ROS_DEPS = {
    "ppdw_sim": {"rclpy", "std_msgs", "sensor_msgs", "rcl_interfaces"},
    "ppdw_evolve": {"rclpy", "ppdw_sim"},
    "ppdw_servo_bridge": {"rclpy", "ppdw_sim"},
}


def console_scripts(pkg: str) -> dict[str, str]:
    text = (REPO / "src" / pkg / "setup.py").read_text()
    return dict(re.findall(r"[\"']\s*([A-Za-z_][\w-]*)\s*=\s*([\w.]+:\w+)\s*[\"']", text))


def test_colcon_workspace_is_the_src_packages():
    assert (REPO / "ros_ws" / "src").resolve() == (REPO / "src").resolve()
    for pkg in PACKAGES:
        assert (REPO / "ros_ws" / "src" / pkg / "package.xml").is_file()


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_xml_is_format_3_ament_python_with_exec_depends(pkg):
    root = ET.parse(REPO / "src" / pkg / "package.xml").getroot()
    assert root.tag == "package" and root.get("format") == "3"
    assert root.findtext("name") == pkg
    for tag in ("version", "description", "maintainer", "license"):
        assert (root.findtext(tag) or "").strip(), tag
    assert root.find("maintainer").get("email")
    deps = {e.text for e in root.findall("exec_depend")}
    assert ROS_DEPS[pkg] <= deps, f"{pkg}: missing exec_depend {sorted(ROS_DEPS[pkg] - deps)}"
    assert root.findtext("export/build_type") == "ament_python"


@pytest.mark.parametrize("pkg", PACKAGES)
def test_setup_files_and_resource_marker(pkg):
    base = REPO / "src" / pkg
    assert (base / pkg / "__init__.py").is_file()
    assert (base / "resource" / pkg).is_file(), "ament resource marker"
    setup = (base / "setup.py").read_text()
    assert "share/ament_index/resource_index/packages" in setup and "resource/" in setup
    assert "package.xml" in setup and "find_packages" in setup
    cfg = configparser.ConfigParser()
    cfg.read(base / "setup.cfg")
    assert cfg.get("develop", "script_dir") == f"$base/lib/{pkg}"
    assert cfg.get("install", "install_scripts") == f"$base/lib/{pkg}"
    assert console_scripts(pkg), f"{pkg} declares no executables"


def test_sim_entry_points_name_real_functions():
    scripts = console_scripts("ppdw_sim")
    assert {"sim", "evaluate"} <= set(scripts)
    import importlib

    for target in scripts.values():
        module, func = target.split(":")
        assert callable(getattr(importlib.import_module(module), func))


@pytest.mark.parametrize("pkg", PACKAGES)
def test_installed_executables_exist(pkg):
    for exe in console_scripts(pkg):
        path = executable(pkg, exe)
        assert path == INSTALL / pkg / "lib" / pkg / exe
        assert os.access(path, os.X_OK), f"{path} is not executable"
    assert (INSTALL / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg).is_file()
    assert (INSTALL / pkg / "share" / pkg / "package.xml").is_file()


def test_installed_evaluate_runs():
    out = subprocess.run(
        [str(executable("ppdw_sim", "evaluate")), "--help"],
        capture_output=True,
        text=True,
        timeout=60,
        env=os.environ.copy(),
    )
    assert out.returncode == 0, out.stderr
    assert "--genome" in out.stdout and "--json" in out.stdout


def test_ament_index_finds_every_package_with_the_install_sourced():
    code = (
        "from ament_index_python.packages import get_package_prefix, get_package_share_directory\n"
        f"for p in {PACKAGES!r}:\n"
        "    print(p, get_package_prefix(p), get_package_share_directory(p))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=os.environ.copy()
    )
    assert out.returncode == 0, (
        f"ament_index cannot find the packages (is the install sourced?):\n{out.stderr}"
    )
    rows = {line.split()[0]: line.split()[1:] for line in out.stdout.splitlines()}
    for pkg in PACKAGES:
        prefix, share = rows[pkg]
        assert Path(prefix).resolve() == (INSTALL / pkg).resolve()
        assert Path(share).resolve() == (INSTALL / pkg / "share" / pkg).resolve()
