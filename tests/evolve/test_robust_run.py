"""Robust fitness, evolve side: every backend and every resume gives the same database, the stored
conditions are the generation's draws, the GA selects on the configured aggregate, and a nominal
config runs exactly as before."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml
from conftest import REPO, executable
from ppdw_evolve.evaluation.backends import DaskEvaluator, LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.store.results import ResultsStore, StoreError
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict, load_config
from ppdw_sim.experiment.perturbation import draw_conditions

SEEDS = [0, 1]
ROBUST_KEYS = {"nominal_fitness", "worst_case_fitness", "mean_fitness", "conditions"}


def robust_dict(fitness: str = "worst_case", generations: int = 3) -> dict:
    """configs/ppdw_biped_robust.yaml at test size: 2 conditions (with dt and engine axes), 4 genomes, 1 s."""
    d = load_config(REPO / "configs" / "ppdw_biped_robust.yaml").to_dict()
    d.pop("source_path")
    d["duration_s"] = 1.0
    d["ga"].update(seeds=2, generations=generations, population=4, fitness=fitness)
    d["perturbations"]["conditions"] = 2
    d["perturbations"]["push_time_s"] = [0.2, 0.8]
    # the integrator axes: a finer step drawn per condition, the second condition in the other engine
    d["perturbations"]["timestep_scale"] = [0.5, 1.0]
    d["perturbations"]["engine"] = ["same", "other"]
    return d


CONFIG = config_from_dict(robust_dict())


def evolve(path: Path, evaluator, config=CONFIG, **kw) -> dict:
    with ResultsStore.open_for_run(path, config, resume=True) as store:
        run_evolution(config, evaluator, store, SEEDS, **kw)
        return store.content()


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict:
    """The robust run evaluated in-process: what every backend and resume must reproduce."""
    with LocalEvaluator(CONFIG) as ev:
        return evolve(tmp_path_factory.mktemp("ref") / "ref.sqlite", ev)


def stored(content: dict) -> list[dict]:
    import json

    return [
        dict(seed=r[0], generation=r[1], fitness=r[6], result=json.loads(r[-1]))
        for r in content["individual"]
    ]


def test_stored_results_hold_the_generations_conditions_and_the_worst_case(reference):
    rows = stored(reference)
    assert len(rows) == 2 * 3 * 4
    seen = set()
    for row in rows:
        r = row["result"]
        assert ROBUST_KEYS <= set(r)
        drawn = [c.to_dict() for c in draw_conditions(CONFIG.perturbations, row["seed"], row["generation"])]
        assert [c["condition"] for c in r["conditions"]] == drawn
        assert (
            row["fitness"]
            == r["fitness"]
            == r["worst_case_fitness"]
            == min(c["fitness"] for c in r["conditions"])
        )
        seen.add(str(drawn))
    assert len(seen) == 6, "every (seed, generation) draws its own conditions"
    # the nominal keys are the nominal episode's
    first = rows[0]["result"]
    loci = [float(x) for x in __import__("json").loads(reference["individual"][0][5])]
    nominal = evaluate_loci(CONFIG, loci)
    assert {k: first[k] for k in nominal if k != "fitness"} == {
        k: v for k, v in nominal.items() if k != "fitness"
    }
    assert first["nominal_fitness"] == nominal["fitness"]


@pytest.mark.timeout(300)
def test_local_pool_and_dask_give_the_same_robust_database(tmp_path, reference):
    """Both seeds in flight (each batch under its own generation's conditions) and one seed after
    another give the in-process database."""
    with LocalEvaluator(CONFIG, workers=2) as ev:
        assert evolve(tmp_path / "pool.sqlite", ev) == reference
        assert evolve(tmp_path / "pool_sequential.sqlite", ev, concurrent_seeds=1) == reference
    with DaskEvaluator(CONFIG, workers=2) as ev:
        assert evolve(tmp_path / "dask.sqlite", ev) == reference


@pytest.mark.parametrize("concurrent,ran", [(1, 2), (0, 3)], ids=["one seed at a time", "all seeds"])
def test_stop_then_resume_equals_uninterrupted(tmp_path, reference, concurrent, ran):
    """Stopped after seed 0 generation 1: one seed at a time that is 2 generations; both seeds in
    flight (in-process, one batch at a time, round robin) seed 1's generation 0 too."""
    path = tmp_path / "run.sqlite"
    stop = threading.Event()

    def on_generation(rec):
        if (rec.seed, rec.generation) == (0, 1):
            stop.set()

    with LocalEvaluator(CONFIG) as ev:
        partial = evolve(path, ev, stop_flag=stop, on_generation=on_generation, concurrent_seeds=concurrent)
        assert len(partial["generation"]) == ran
        assert evolve(path, ev, concurrent_seeds=concurrent) == reference


KILL_SCRIPT = """
import sys
sys.path[:0] = sys.argv[3:]
from test_robust_run import CONFIG, SEEDS
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.store.results import ResultsStore
config = CONFIG.with_overrides(generations=int(sys.argv[2]))
with LocalEvaluator(config) as ev, ResultsStore.create(sys.argv[1], config) as store:
    run_evolution(config, ev, store, SEEDS)
"""


def committed(path: Path) -> int:
    try:
        with ResultsStore.open_readonly(path) as ro:
            return len(ro.generation_rows())
    except StoreError:
        return 0


@pytest.mark.timeout(300)
def test_kill_9_then_resume_equals_uninterrupted(tmp_path):
    config = CONFIG.with_overrides(generations=8)
    with LocalEvaluator(config) as ev:
        uninterrupted = evolve(tmp_path / "ref.sqlite", ev, config)
    path = tmp_path / "killed.sqlite"
    here = str(Path(__file__).resolve().parent)
    paths = [here, str(REPO / "tests"), str(REPO / "src" / "ppdw_sim"), str(REPO / "src" / "ppdw_evolve")]
    proc = subprocess.Popen([sys.executable, "-c", KILL_SCRIPT, str(path), "8", *paths])
    deadline = time.monotonic() + 120.0
    while committed(path) < 3:
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"the evolution subprocess did not commit 3 generations (exit {proc.poll()})")
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    assert proc.wait(timeout=10) == -signal.SIGKILL
    assert 3 <= committed(path) < 16, "the run must be killed part-way"
    with LocalEvaluator(config) as ev:
        assert evolve(path, ev, config) == uninterrupted


def test_mean_and_nominal_modes_select_on_their_aggregate(tmp_path):
    for mode, key in (("mean", "mean_fitness"), ("nominal", "nominal_fitness")):
        config = config_from_dict(robust_dict(mode, generations=1))
        with LocalEvaluator(config) as ev:
            rows = stored(evolve(tmp_path / f"{mode}.sqlite", ev, config))
        assert all(r["fitness"] == r["result"][key] for r in rows)
        assert any(r["result"][key] != r["result"]["worst_case_fitness"] for r in rows) or mode == "nominal"


def test_a_nominal_config_runs_as_before(tmp_path):
    """No perturbations block: the plain evaluation path, no robust keys, and the elite cache works."""
    config = load_config(REPO / "configs" / "ppdw_biped.yaml").with_overrides(
        seeds=2, generations=2, population=4, duration_s=1.0
    )
    with LocalEvaluator(config) as ev:
        plain = evolve(tmp_path / "plain.sqlite", ev, config)
        cached = evolve(tmp_path / "cached.sqlite", ev, config, reuse_elite_results=True)
    assert cached["individual"] == plain["individual"]
    for row in stored(plain):
        assert not ROBUST_KEYS & set(row["result"])
    import json

    first = plain["individual"][0]
    assert json.loads(first[-1]) == evaluate_loci(config, json.loads(first[5]))


# ------------------------------------------------------------------------ the ROS backend
def write_robust_config(tmp: Path) -> Path:
    """configs/demo.yaml with a perturbations block and worst-case fitness (what sim nodes load)."""
    d = yaml.safe_load((REPO / "configs" / "demo.yaml").read_text())
    d["ga"]["fitness"] = "worst_case"
    d["perturbations"] = robust_dict()["perturbations"]
    path = tmp / "demo_robust.yaml"
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path


def run_evolve(config: Path, db: Path, backend: str, workers: int) -> dict:
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", "-p", f"config:={config}",
           "-p", "seeds:=2", "-p", "generations:=2", "-p", "population:=4", "-p", "duration_s:=1.0",
           "-p", f"db:={db}", "-p", f"export_dir:={db.parent / 'best'}",
           "-p", f"backend:={backend}", "-p", f"workers:={workers}"]  # fmt: skip
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    with ResultsStore.open_readonly(db) as store:
        return store.content()


@pytest.mark.timeout(300)
def test_ros_backend_gives_the_local_robust_database(tmp_path):
    config = write_robust_config(tmp_path)
    local = run_evolve(config, tmp_path / "local" / "run.sqlite", "local", 1)
    ros = run_evolve(config, tmp_path / "ros" / "run.sqlite", "ros", 2)
    assert ros["individual"] == local["individual"] and ros["generation"] == local["generation"]
    assert all(ROBUST_KEYS <= set(r["result"]) for r in stored(ros))


def test_report_shows_nominal_and_robust_fitness_side_by_side(tmp_path):
    from ppdw_evolve.report.build import ReportOptions, build_report

    config = config_from_dict(robust_dict(generations=1))
    db = tmp_path / "robust.sqlite"
    with LocalEvaluator(config) as ev:
        evolve(db, ev, config)
    text = build_report(
        str(db), tmp_path / "rep", options=ReportOptions(robustness=False, render=False)
    ).read_text()
    assert "## Robust fitness: nominal and perturbed" in text and "**worst_case** fitness over 2" in text
    from ppdw_evolve.report.robustness import SeedRobustness

    checks = []

    with ResultsStore.open_readonly(db) as store:
        for seed in SEEDS:
            best = store.best_individual(seed)
            r = best["result"]
            # the robustness table's re-run check compares the nominal episode, not the robust fitness
            rerun = SeedRobustness(seed, r, evaluate_loci(config, best["loci"]))
            checks.append((rerun.reproduced, r["fitness"] != r["nominal_fitness"]))
            row = (f"| {seed} | 0 | {r['nominal_fitness']:.3f} | {r['worst_case_fitness']:.3f} | "
                   f"{r['mean_fitness']:.3f} | {r['distance_m']:.3f} |")  # fmt: skip
            assert row in text, row
    assert all(ok for ok, _ in checks) and any(robust for _, robust in checks), checks
    plain = load_config(REPO / "configs" / "ppdw_biped.yaml").with_overrides(
        seeds=1, generations=1, population=2, duration_s=0.5
    )
    with LocalEvaluator(plain) as ev:
        evolve(tmp_path / "plain.sqlite", ev, plain)
    text = build_report(
        str(tmp_path / "plain.sqlite"),
        tmp_path / "rep2",
        options=ReportOptions(robustness=False, render=False),
    ).read_text()
    assert "Robust fitness" not in text


def test_report_names_the_engine_cycle_of_the_conditions():
    """A converged config's conditions run in MuJoCo and pybullet in turn: the section says so."""
    from types import SimpleNamespace

    from ppdw_evolve.report import robust_fitness

    config = load_config(REPO / "configs" / "replicate_exp2_torso_pinned.yaml")
    lines = robust_fitness.section(SimpleNamespace(config=config, walkers=[]))
    assert "timestep_scale [0.5, 1], engine cycle [same, other]." in "\n".join(lines)
