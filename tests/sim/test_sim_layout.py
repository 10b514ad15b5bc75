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


SIM = REPO / "src" / "ppdw_sim" / "ppdw_sim"
ENGINE_LIBRARIES = {"pybullet", "pybullet_data", "pybullet_utils", "mujoco"}


def _imported_roots(path: Path) -> set[str]:
    import ast

    roots = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            roots.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            roots.add(node.module.split(".")[0])
    return roots


def test_only_the_engine_folders_import_a_physics_engine():
    offenders = []
    for pkg in PACKAGES:
        for path in sorted((REPO / "src" / pkg / pkg).rglob("*.py")):
            inside = SIM / "engines" in path.parents and path.parent != SIM / "engines"
            if not inside and _imported_roots(path) & ENGINE_LIBRARIES:
                offenders.append(str(path.relative_to(REPO)))
    assert not offenders, f"import pybullet/mujoco outside ppdw_sim/engines/<engine>/: {offenders}"


def test_ppdw_sim_is_grouped_by_concern():
    top = sorted(p.name for p in SIM.glob("*.py"))
    subpackages = sorted(p.name for p in SIM.iterdir() if (p / "__init__.py").is_file())
    assert len(top) <= 10, top
    assert len(subpackages) >= 3, subpackages
    for pkg_dir in [SIM, *(p.parent for p in SIM.rglob("__init__.py"))]:
        text = (pkg_dir / "__init__.py").read_text().strip()
        assert text.startswith('"""'), f"{pkg_dir.relative_to(REPO)}/__init__.py says what it holds"


def test_every_registered_engine_is_one_folder_with_its_engine_object():
    import importlib

    from ppdw_sim.engines import REGISTRY

    for name, module in REGISTRY.items():
        assert module == f"ppdw_sim.engines.{name}"
        assert (SIM / "engines" / name / "__init__.py").is_file()
        assert importlib.import_module(module).ENGINE.name == name


@pytest.mark.parametrize("pkg", PACKAGES)
def test_every_module_imports(pkg):
    """No module imports a path that does not exist (e.g. a module moved by a refactor)."""
    import importlib

    base = REPO / "src" / pkg
    failed = {}
    for path in sorted((base / pkg).rglob("*.py")):
        name = ".".join(path.relative_to(base).with_suffix("").parts).removesuffix(".__init__")
        try:
            importlib.import_module(name)
        except Exception as exc:  # noqa: BLE001 - collect every failure, name it
            failed[name] = f"{type(exc).__name__}: {exc}"
    assert not failed, failed
