"""The installed `joint_response` executable: one JSON object with one sample per step, the same
numbers as the in-process rig, and a clear error with a non-zero exit on bad arguments."""

from __future__ import annotations

import json
import os
import subprocess

import pytest
from conftest import REPO, executable
from ppdw_sim.joint_response import simulate_joint

pytestmark = pytest.mark.timeout(120)

ARGS = [
    "--elasticity",
    "50",
    "--viscosity",
    "0.01",
    "--inertia",
    "0.053",
    "--angle0",
    "0.3",
    "--duration",
    "3",
]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(executable("ppdw_sim", "joint_response")), *args],
        capture_output=True, text=True, timeout=120, cwd=REPO, env=os.environ.copy(),
    )  # fmt: skip


def test_json_holds_one_sample_per_step_equal_to_the_in_process_rig():
    out = run(*ARGS, "--json")
    assert out.returncode == 0, out.stderr
    lines = [ln for ln in out.stdout.splitlines() if ln.strip()]
    assert len(lines) == 1
    rec = json.loads(lines[0])
    assert len(rec["t_s"]) == len(rec["angle_rad"]) == len(rec["velocity_rad_s"]) == 301
    assert rec["t_s"][0] == 0.0 and rec["t_s"][-1] == pytest.approx(3.0)
    assert rec["angle_rad"][0] == 0.3 and rec["regime"] == "resolved"
    ref = simulate_joint(50.0, 0.01, 0.053, 0.3, 3.0)
    assert rec["angle_rad"] == ref.angle_rad and rec["velocity_rad_s"] == ref.velocity_rad_s


def test_load_and_timestep_options():
    out = run("--elasticity", "100", "--viscosity", "5", "--inertia", "0.05", "--angle0", "0",
              "--duration", "5", "--load-nm", "2", "--timestep", "0.005", "--json")  # fmt: skip
    assert out.returncode == 0, out.stderr
    rec = json.loads(out.stdout)
    assert len(rec["t_s"]) == 1001
    assert rec["angle_rad"][-1] == pytest.approx(0.02, rel=0.05)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (["--elasticity", "-1"], "elasticity"),
        (["--inertia", "0"], "inertia"),
        (["--inertia", "abc"], "not a number"),
        (["--duration", "nan"], "finite"),
        (["--timestep", "1"], "timestep"),
    ],
)
def test_bad_arguments_give_a_clear_error_and_a_nonzero_exit(args, match):
    merged = list(ARGS)
    for flag, value in zip(args[::2], args[1::2], strict=True):
        if flag in merged:
            merged[merged.index(flag) + 1] = value
        else:
            merged += [flag, value]
    out = run(*merged, "--json")
    assert out.returncode != 0
    assert match in out.stderr and out.stdout == ""


def test_missing_required_argument_is_refused():
    out = run("--elasticity", "1")
    assert out.returncode != 0 and "required" in out.stderr


def test_engine_mujoco_prints_the_same_json_as_the_in_process_mujoco_rig():
    out = run(*ARGS, "--engine", "mujoco", "--json")
    assert out.returncode == 0, out.stderr
    rec = json.loads(out.stdout)
    assert set(rec) == {"t_s", "angle_rad", "velocity_rad_s", "regime", "inertia_kg_m2"}
    assert len(rec["t_s"]) == 301 and rec["regime"] == "resolved"
    ref = simulate_joint(50.0, 0.01, 0.053, 0.3, 3.0, engine="mujoco")
    assert rec["angle_rad"] == ref.angle_rad and rec["velocity_rad_s"] == ref.velocity_rad_s
    assert rec["inertia_kg_m2"] == pytest.approx(0.053, rel=1e-9)
    bad = run(*ARGS, "--engine", "ode")
    assert bad.returncode != 0 and "engine" in bad.stderr
