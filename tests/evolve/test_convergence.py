"""The convergence study: the definition on synthetic numbers, the study's plumbing with a fake
simulator, the study on a fixture of real walkers (both engines, every time step), and the CLI."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import pytest
from ppdw_evolve.evolution.job import EvolveJob, JobSettings
from ppdw_evolve.nodes import convergence as convergence_cli
from ppdw_evolve.report import convergence as conv
from ppdw_evolve.report import robustness
from ppdw_evolve.report.robustness import evaluate_variant, nominal_fitness, variant_config
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.walker import write_genome_file
from ppdw_sim.engines import ENGINE_NAMES
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict, load_config
from sim_fixtures import PPDW_BIPED_WALKER, PPDW_QUAD_WALKER

REPO = Path(__file__).resolve().parents[2]
FIXTURE_S = 2.0  # episode length of the fixture walkers (their configs say 10 s)
# The definition as issue 22 states it, written out here rather than read from the module.
LOW, HIGH = 0.70, 1.43


def ep(distance, terminated=None, sim_time_s=1.0) -> dict:
    return {"distance_m": distance, "terminated": terminated, "sim_time_s": sim_time_s, "fitness": distance}


def spec_verdict(nominal: dict, half: dict, other: dict) -> bool:
    """Issue 22's rule, independently of conv.converged."""
    d0 = nominal["distance_m"]
    if nominal["terminated"] is not None or d0 <= 0:
        return False
    return all(r["terminated"] is None and r["distance_m"] > 0 and LOW <= r["distance_m"] / d0 <= HIGH
               for r in (half, other))  # fmt: skip


# ----------------------------------------------------------------------------- the definition (pure)


def test_the_numbers_are_the_issues():
    assert (conv.KEPT_MIN, conv.KEPT_MAX) == (LOW, HIGH)
    assert conv.DT_FACTORS == (1.0, 0.5, 0.25, 0.1)
    assert [conv.dt_label(f) for f in conv.DT_FACTORS] == ["dt", "dt/2", "dt/4", "dt/10"]
    assert conv.dt_label(0.3) == "dt x0.3"


@pytest.mark.parametrize(
    ("nominal", "half", "other", "expected"),
    [
        (ep(1.0), ep(0.8), ep(1.2), True),
        (ep(1.0), ep(0.70), ep(1.43), True),  # both ends of the band count
        (ep(1.0), ep(0.69), ep(1.0), False),
        (ep(1.0), ep(1.0), ep(1.44), False),
        (ep(1.0), ep(0.9, "fell"), ep(1.0), False),  # kept enough but did not complete
        (ep(1.0), ep(1.0), ep(1.0, "crawled"), False),
        (ep(1.0), ep(-0.8), ep(1.0), False),  # backwards
        (ep(1.0, "stuck"), ep(1.0), ep(1.0), False),  # the nominal must complete ...
        (ep(0.0), ep(0.0), ep(0.0), False),  # ... going forward
        (ep(-0.5), ep(-0.5), ep(-0.5), False),
        (ep(1.0), ep(1.0), None, None),  # the other engine could not run: undetermined ...
        (ep(1.0), ep(0.5), None, False),  # ... unless the other check already fails
    ],
)
def test_converged_on_synthetic_numbers(nominal, half, other, expected):
    assert conv.converged(nominal, half, other) is expected
    if other is not None:
        assert spec_verdict(nominal, half, other) is expected


def test_kept_and_factors():
    assert conv.kept(ep(2.0), ep(1.0)) == 0.5
    assert conv.kept(ep(2.0, "fell"), ep(1.0)) is None and conv.kept(ep(-1.0), ep(1.0)) is None
    assert conv.kept(ep(2.0), None) is None
    assert (
        conv.mean_speed(ep(0.5, sim_time_s=2.0)) == 0.25 and conv.mean_speed(ep(0.5, sim_time_s=0.0)) is None
    )
    assert conv.study_factors([0.25]) == (1.0, 0.5, 0.25)
    assert conv.study_factors([0.1, 1, 0.5, 0.1]) == (1.0, 0.5, 0.1)
    for bad in (0.0, -0.5, 2.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="not in"):
            conv.study_factors([bad])


def _walker(name="w", engine="pybullet", dt=0.01) -> conv.StudyWalker:
    cfg = (
        load_config(REPO / "configs/ppdw_quadruped.yaml")
        .with_overrides(duration_s=1.0, engine=engine)
        .to_dict()
    )
    cfg.pop("source_path", None)
    cfg["physics"]["timestep_s"] = dt
    return conv.StudyWalker(name, cfg, tuple(PPDW_QUAD_WALKER))


def test_study_plumbing_with_a_fake_simulator(monkeypatch):
    """Which episodes run, with which config; known episodes are taken, not re-run; a summary."""
    calls = []

    def fake(config: dict, loci):  # distance by engine and dt: pybullet 1.0 m at any dt, mujoco 0.5 m
        config_from_dict(config)
        calls.append((config["physics"]["engine"], config["physics"]["timestep_s"]))
        return ep(1.0 if config["physics"]["engine"] == "pybullet" else 0.5, sim_time_s=config["duration_s"])

    monkeypatch.setattr(robustness, "evaluate_variant", fake)  # the episode seam of run_variants
    a, b = _walker("a"), _walker("b", engine="mujoco", dt=0.004)
    out = conv.run_study([a, b], workers=1)
    assert len(calls) == 2 * len(ENGINE_NAMES) * 4
    assert {(e, t) for e, t in calls} == {
        (e, t) for e in ENGINE_NAMES for t in (0.01, 0.005, 0.0025, 0.001)
    } | {(e, t) for e in ENGINE_NAMES for t in (0.004, 0.002, 0.001, 0.0004)}
    ra, rb = out
    assert list(ra.runs) == [(e, f) for e in ENGINE_NAMES for f in conv.DT_FACTORS]
    assert ra.kept("pybullet", 0.5) == 1.0 and ra.kept("mujoco", 1.0) == 0.5 and ra.converged is False
    assert rb.walker.engine == "mujoco" and rb.other == "pybullet" and rb.kept("pybullet", 1.0) == 2.0
    assert rb.converged is False
    d = ra.to_dict()
    assert d["converged"] is False and d["kept_half"] == 1.0 and len(d["runs"]) == 8
    assert {r["mean_speed_m_s"] for r in d["runs"]} == {1.0, 0.5}  # 1.0 m or 0.5 m in 1 s
    # Known episodes (the robustness checks') are not simulated again.
    calls.clear()
    known = {("a", "pybullet", 1.0): ep(1.0), ("a", "pybullet", 0.5): ep(0.9), ("a", "mujoco", 1.0): ep(1.1)}
    (only,) = conv.run_study([a], factors=(1.0, 0.5), engines=(), known=known)
    assert calls == [] and only.converged is True
    (sweep,) = conv.run_study([a], known=known)
    assert len(calls) == 8 - 3 and sweep.run("pybullet", 0.5) == ep(0.9)
    assert conv.summary_line([only, sweep, rb]) == "converged: 2 of 3 best walkers"
    assert conv.summary_line([only], extra_not_converged=2) == "converged: 1 of 3 best walkers"
    table = conv.summary_table([only], skipped=["seed 7"])
    assert "| a | pybullet | 0.01 | 1.000 | 90 % | 110 % (mujoco) | yes |" in table
    assert "| seed 7 |" in table and table.rstrip().endswith("| no |")
    with pytest.raises(ValueError, match="unknown physics engine"):
        conv.run_study([a], engines=("ode",))


# ----------------------------------------------------------------------------- the study on a fixture


def _fixture_configs():
    out = {}
    for name, cfg_name, loci in (("quad", "ppdw_quadruped", PPDW_QUAD_WALKER), ("biped", "ppdw_biped", PPDW_BIPED_WALKER)):  # fmt: skip
        out[name] = (
            load_config(REPO / f"configs/{cfg_name}.yaml").with_overrides(duration_s=FIXTURE_S),
            loci,
        )
    return out


@pytest.fixture(scope="module")
def genome_files(tmp_path_factory) -> list[Path]:
    d = tmp_path_factory.mktemp("genomes")
    paths = []
    for name, (cfg, loci) in _fixture_configs().items():
        write_genome_file(d / f"{name}.json", cfg, loci)
        paths.append(d / f"{name}.json")
    return paths


@pytest.fixture(scope="module")
def study(genome_files, tmp_path_factory) -> tuple[dict, dict, str]:
    """The CLI on the fixture with 1 and with 2 workers: (json of 1, json of 2, printed by 2)."""
    docs, printed = [], ""
    for workers in (1, 2):
        out = tmp_path_factory.mktemp(f"conv{workers}")
        assert convergence_cli.main(["--genome", *map(str, genome_files), "--out", str(out),
                                     "--workers", str(workers)]) == 0  # fmt: skip
        docs.append(json.loads((out / "convergence.json").read_text()))
        assert (out / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        md = (out / "convergence.md").read_text()
        printed = md
    return docs[0], docs[1], printed


def test_the_study_on_a_fixture(study):
    one, two, md = study
    assert one == two  # the result does not depend on the number of worker processes
    assert [w["walker"] for w in one["walkers"]] == ["quad.json", "biped.json"]
    configs = _fixture_configs()
    n_converged = 0
    for w, (cfg, loci) in zip(one["walkers"], configs.values(), strict=True):
        runs = {(r["engine"], r["label"]): r for r in w["runs"]}
        assert set(runs) == {(e, lab) for e in ENGINE_NAMES for lab in ("dt", "dt/2", "dt/4", "dt/10")}
        for r in w["runs"]:
            assert r["timestep_s"] == pytest.approx(0.01 * r["factor"], rel=1e-9)
            assert r["terminated"] in (None, "fell", "crawled", "stuck", "unstable")
            if r["terminated"] is None:
                assert r["sim_time_s"] == pytest.approx(FIXTURE_S)
            assert r["mean_speed_m_s"] == pytest.approx(r["distance_m"] / r["sim_time_s"])
        # The nominal is the walker's ordinary evaluation; dt/2 and the other engine are the robustness checks'.
        d = cfg.to_dict()
        d.pop("source_path", None)
        nominal, half, other = runs[("pybullet", "dt")], runs[("pybullet", "dt/2")], runs[("mujoco", "dt")]
        assert nominal["distance_m"] == evaluate_loci(d, loci)["distance_m"]
        assert half["distance_m"] == evaluate_variant(variant_config(cfg, "dt/2"), loci)["distance_m"]
        assert (
            other["distance_m"] == evaluate_variant(variant_config(cfg, "other engine"), loci)["distance_m"]
        )
        assert w["converged"] is spec_verdict(nominal, half, other)
        assert w["kept_half"] == pytest.approx(half["distance_m"] / nominal["distance_m"])
        n_converged += w["converged"]
    assert one["summary"] == f"converged: {n_converged} of 2 best walkers"
    assert f"converged: {n_converged} of 2 best walkers" in md and "![convergence](convergence.png)" in md
    assert md.count("| quad.json | pybullet |") == 1 + 4  # the verdict row + its pybullet episodes


def test_cli_prints_the_tables(genome_files, capsys):
    assert (
        convergence_cli.main(
            ["--genome", str(genome_files[1]), "--factors", "1,0.5", "--engines", "pybullet"]
        )
        == 0
    )
    text = capsys.readouterr().out
    rows = [line for line in text.splitlines() if line.startswith("| biped.json |")]
    # pybullet at dt and dt/2 (the sweep), mujoco at dt (the definition), and the verdict row
    assert len(rows) == 4 and sum("| mujoco | dt |" in r for r in rows) == 1
    assert "converged: " in text and " of 1 best walkers" in text


@pytest.fixture(scope="module")
def tiny_db(tmp_path_factory) -> Path:
    db = tmp_path_factory.mktemp("convdb") / "exp2.sqlite"
    job = EvolveJob(JobSettings(config=str(REPO / "configs/exp2_single_actuator.yaml"), backend="local", workers=1,
                                db=str(db), seeds=2, generations=1, population=4, duration_s=0.4))  # fmt: skip
    try:
        job.run()
    finally:
        job.close()
    return db


def test_cli_on_a_database(tiny_db, tmp_path, capsys):
    out = tmp_path / "db"
    assert convergence_cli.main(["--db", str(tiny_db), "--factors", "1,0.5", "--out", str(out)]) == 0
    doc = json.loads((out / "convergence.json").read_text())
    with ResultsStore.open_readonly(tiny_db) as store:
        bests = {f"seed {s}": store.best_individual(s) for s in store.seeds()}
    assert [w["walker"] for w in doc["walkers"]] == list(bests)
    for w in doc["walkers"]:
        assert w["loci"] == bests[w["walker"]]["loci"]
        nominal = next(r for r in w["runs"] if r["engine"] == "pybullet" and r["label"] == "dt")
        assert nominal["fitness"] == nominal_fitness(
            bests[w["walker"]]["result"]
        )  # the stored walker, re-run
    assert "best walkers" in capsys.readouterr().out


def test_cli_bad_input(genome_files, tmp_path, capsys):
    good = str(genome_files[0])
    cases = [
        (["--genome", str(tmp_path / "missing.json")], "genome file not found"),
        (["--genome", good, "--engines", "pybullet,ode"], "unknown physics engine 'ode'"),
        (["--genome", good, "--factors", "1,0"], "time-step factor 0.0 not in (0, 1]"),
        (["--genome", good, "--factors", "2"], "not in (0, 1]"),
        (["--genome", good, "--factors", "1,half"], "--factors: not a comma-separated list of numbers"),
        (["--genome", good, "--workers", "0"], "--workers must be >= 1"),
        (["--db", str(tmp_path / "missing.sqlite")], "does not exist"),
    ]
    for argv, message in cases:
        assert convergence_cli.main(argv) == 2, argv
        captured = capsys.readouterr()
        err = captured.err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (argv, captured.err)
        assert captured.out == ""
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert convergence_cli.main(["--genome", str(bad)]) == 2
    assert "not readable JSON" in capsys.readouterr().err


def test_installed_executable(exe, genome_files, tmp_path):
    """What `ros2 run ppdw_evolve convergence` starts: exit 2 and one line for bad input, 0 otherwise."""
    path = str(exe("ppdw_evolve", "convergence"))
    bad = subprocess.run([path, "--genome", str(genome_files[0]), "--factors", "1,1.5"], capture_output=True,
                         text=True, timeout=120, env=os.environ.copy())  # fmt: skip
    assert bad.returncode == 2 and bad.stderr.strip() == "convergence: time-step factor 1.5 not in (0, 1]"
    ok = subprocess.run([path, "--genome", str(genome_files[0]), "--factors", "1", "--engines", "mujoco"],
                        capture_output=True, text=True, timeout=120, env=os.environ.copy())  # fmt: skip
    assert ok.returncode == 0, ok.stderr
    assert "converged: " in ok.stdout and " of 1 best walkers" in ok.stdout
