"""What to expect when you build it (report/expectation.py, the expect CLI): the rule and the files."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest
from conftest import REPO, executable
from ppdw_evolve.report.expectation import CHECKS, MIN_SPEED_M_S, expect, judge, markdown, passes
from ppdw_sim.description.genome import random_loci
from ppdw_sim.description.walker import write_genome_file
from ppdw_sim.experiment.config import load_config

NOMINAL = {"distance_m": 0.3, "terminated": None, "sim_time_s": 10.0}


@pytest.mark.parametrize(
    "name,result,expected",
    [
        ("nominal", NOMINAL, (1.0, True)),
        ("nominal", {**NOMINAL, "distance_m": 0.19}, (1.0, False)),  # 1.9 cm/s: too slow
        ("dt/2", {**NOMINAL, "distance_m": 0.21}, (0.7, True)),
        ("dt/2", {**NOMINAL, "distance_m": 0.20}, (0.2 / 0.3, False)),
        ("other engine", {**NOMINAL, "distance_m": 0.428}, (0.428 / 0.3, True)),
        ("other engine", {**NOMINAL, "distance_m": 0.44}, (0.44 / 0.3, False)),  # too far is not converged
        ("friction x1.2", {**NOMINAL, "distance_m": 0.9}, (3.0, True)),  # farther on a grippier floor is fine
        ("friction x0.8", {**NOMINAL, "distance_m": 0.3, "terminated": "crawled"}, (1.0, False)),
    ],
)  # fmt: skip
def test_the_rule(name, result, expected):
    kept, ok = judge(name, result, result if name == "nominal" else NOMINAL)
    assert kept == pytest.approx(expected[0]) and ok is expected[1]


def test_nothing_passes_without_a_forward_nominal_walk():
    fell = {**NOMINAL, "terminated": "fell"}
    assert judge("nominal", fell, fell) == (None, False)
    assert judge("dt/2", NOMINAL, fell) == (None, False)
    back = {**NOMINAL, "distance_m": -0.3}
    assert judge("nominal", back, back)[1] is False and judge("dt/2", back, back) == (None, False)
    assert MIN_SPEED_M_S == 0.02


def _genome(tmp_path, duration_s=1.0):
    config = load_config(REPO / "configs" / "bottle_ppdw.yaml").with_overrides(duration_s=duration_s)
    loci = random_loci(config.body, np.random.default_rng(4)).tolist()
    path = tmp_path / "gait.json"
    write_genome_file(path, config, loci, seed=0)
    return config, loci, path


def test_the_table_runs_each_check_in_its_world(tmp_path):
    config, loci, _ = _genome(tmp_path)
    table = expect(config, loci)
    assert [c.name for c in table] == list(CHECKS)
    by = {c.name: c for c in table}
    assert by["nominal"].engine == "mujoco" and by["other engine"].engine == "pybullet"
    assert by["dt/2"].timestep_s == config.physics.timestep_s / 2
    assert by["friction x0.8"].friction == pytest.approx(0.8 * config.physics.friction)
    assert passes(table) == all(c.passed for c in table)
    assert ("passes" if passes(table) else "NOT") in markdown(table)


def test_the_cli_prints_the_table_writes_the_builders_files_and_refuses_bad_input(tmp_path):
    _, _, path = _genome(tmp_path)
    exe = str(executable("ppdw_evolve", "expect"))
    out = subprocess.run([exe, "--genome", str(path), "--out", str(tmp_path / "kit"), "--servo", "maestro"],
                         capture_output=True, text=True, timeout=300)  # fmt: skip
    assert out.returncode in (0, 1), out.stderr
    assert "What to expect when you build it" in out.stdout and "| other engine | pybullet |" in out.stdout
    files = sorted(p.name for p in (tmp_path / "kit").iterdir())
    assert files == ["gait.expect.md", "gait.json", "gait.plan.png", "gait.servo_maestro.yaml"]
    doc = json.loads((tmp_path / "kit" / "gait.json").read_text())
    assert [c["name"] for c in doc["expectation"]] == list(CHECKS)
    for bad in (["--genome", str(tmp_path / "missing.json")], ["--db", str(path)], ["--genome", str(path), "--servo", "maestro"],
                ["--genome", str(path), "--workers", "0"]):  # fmt: skip
        r = subprocess.run([exe, *bad], capture_output=True, text=True, timeout=120)
        assert (
            r.returncode == 2 and r.stderr.startswith("expect: ") and len(r.stderr.strip().splitlines()) == 1
        ), (bad, r.stderr)
