"""Test-session guards and shared fixtures.

The network rule: DDS must stay on loopback. The run fails at once without
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.

Layout: the tests mirror the packages (`sim/`, `evolve/`, `servo/`). This conftest and
`sim_fixtures.py` (shared result keys, genomes, loci helpers) stay here at the top, and this
folder is on `sys.path`, so every subfolder imports them as `conftest` and `sim_fixtures`.
Test file basenames must stay unique across subfolders (the folders hold no `__init__.py`).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
INSTALL = Path(os.environ.get("PPDW_INSTALL", REPO / "ros_ws" / "install"))

if os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE") != "LOCALHOST":
    pytest.exit(
        "ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST is required (DDS must not leave this machine); "
        "run the tests through `make test`.",
        returncode=3,
    )

# Keep concurrent test sessions on one machine out of each other's graphs.
os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))

# Shared helpers (`conftest`, `sim_fixtures`) importable from every test subfolder.
sys.path.insert(0, str(Path(__file__).resolve().parent))
for pkg in ("ppdw_sim", "ppdw_evolve", "ppdw_servo_bridge"):
    sys.path.insert(0, str(REPO / "src" / pkg))


def executable(pkg: str, exe: str) -> Path:
    """Path of an installed executable, as `ros2 run <pkg> <exe>` would start it."""
    path = INSTALL / pkg / "lib" / pkg / exe
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: build the workspace with `make build`")
    return path


@pytest.fixture
def exe():
    """Fixture returning `executable(pkg, exe)`."""
    return executable
