"""Re-judging favoured genomes under another stuck window: which genomes, which config, what it counts."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ppdw_evolve.report import stuck_window
from ppdw_evolve.report.data import ReportError
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.genome import gene_table, random_loci
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict

BODY = "biped_single_actuator"
SELECTOR = [g.name for g in gene_table(BODY)].index("actuated_set")
VALUE = {"torso": -0.75, "hip": -0.25, "knee": 0.25, "ankle": 1.0}
CONFIG = config_from_dict({"name": "sw", "body": BODY, "duration_s": 1.5,
                           "termination": {"stuck_window_s": 1.5},
                           "ga": {"seeds": 2, "generations": 1, "population": 4}})  # fmt: skip
# per seed: (type, stored fitness, stored termination) of generation 0's genomes, by index
POPS = {
    0: [("torso", 0.3, None), ("torso", 0.5, None), ("hip", 0.9, None), ("torso", -1.0, "crawled")],
    1: [("torso", 0.2, None), ("knee", 0.4, None), ("torso", 0.1, None), ("torso", 0.6, None)],
}


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("sw") / "sw.sqlite"
    rng = np.random.default_rng(3)
    with ResultsStore.create(path, CONFIG) as store:
        for seed, pop in POPS.items():
            loci = np.array([random_loci(BODY, rng) for _ in pop])
            loci[:, SELECTOR] = [VALUE[t] for t, _, _ in pop]
            results = [{"fitness": f, "distance_m": f, "terminated": end} for _, f, end in pop]
            store.commit_generation(seed, 0, loci, results)
    return path


def test_each_seeds_fittest_genomes_of_the_type_under_the_replaced_window(db):
    calls = []

    def fake(config, loci):  # ends the first genome re-judged: seed 0's fittest torso genome (0.5)
        calls.append((config.termination.stuck_window_s, config.duration_s, round(loci[SELECTOR], 2)))
        return {
            "terminated": "stuck" if len(calls) == 1 else None,
            "sim_time_s": 1.0 if len(calls) == 1 else 1.5,
        }

    (row,) = stuck_window.rejudge(db, [0], top=2, window_s=0.5, kind="torso", evaluate=fake)
    # seed 0: top-2 torso by fitness are 0.5 and 0.3 (the crawled -1 is not taken); seed 1: 0.6 and 0.2
    assert [c[0] for c in calls] == [0.5] * 4 and {c[1] for c in calls} == {1.5}
    assert {c[2] for c in calls} == {VALUE["torso"]}
    assert row.fitness_by_end == {"stuck": [0.5], "completed": [0.3, 0.6, 0.2]}
    assert row.genomes == 4 and row.end_s == [1.0]
    (line,) = stuck_window.lines([row], 0.5, 2)
    assert line == ("generation 0: 4 torso genomes (each seed's top 2, nominal completed) under 0.5 s windows: "
                    "completed 3 (median fitness 0.30 m); stuck 1 (median fitness 0.50 m); "
                    "ended at 1.0-1.0 s (median 1.0)")  # fmt: skip


def test_top_takes_any_type_and_skips_stored_terminations(db):
    seen = []
    rows = stuck_window.rejudge(db, [0], top=1, window_s=1.0, evaluate=lambda c, loci: seen.append(1) or {})
    # seed 0's fittest is the hip genome (0.9), seed 1's the torso one (0.6)
    assert rows[0].fitness_by_end == {"completed": [0.9, 0.6]} and len(seen) == 2
    rows = stuck_window.rejudge(db, [0], top=4, window_s=1.0, kind="torso", evaluate=lambda c, loci: {})
    assert rows[0].genomes == 5  # seed 0: 2 of its 3 torso genomes (one crawled); seed 1: all 3


def test_the_runs_own_window_reproduces_each_stored_termination_and_another_is_the_only_change(tmp_path):
    """Real episodes (no crawl rule, so random genomes complete): re-judged with the window the run
    used, every genome ends as stored; with 0.5 s windows, exactly those end that an episode built
    from the config with that window ends (here one that stands still for its last second)."""
    raw = {"name": "real", "body": BODY, "duration_s": 1.5, "termination": {"stuck_window_s": 1.5, "crawl_contact": False},
           "ga": {"seeds": 1, "generations": 1, "population": 6}}  # fmt: skip
    config = config_from_dict(raw)
    rng = np.random.default_rng(11)
    loci = np.array([random_loci(BODY, rng) for _ in range(6)])
    results = [evaluate_loci(config, list(x)) for x in loci]
    assert all(r["terminated"] is None for r in results)
    path = tmp_path / "real.sqlite"
    with ResultsStore.create(path, config) as store:
        store.commit_generation(0, 0, loci, results)
    (same,) = stuck_window.rejudge(path, [0], top=6, window_s=1.5)
    assert sorted(same.fitness_by_end["completed"]) == sorted(r["fitness"] for r in results)
    assert same.genomes == 6 and same.end_s == []
    raw["termination"]["stuck_window_s"] = 0.5
    direct = [evaluate_loci(config_from_dict(raw), list(x)) for x in loci]
    stuck = sorted(r0["fitness"] for r0, r in zip(results, direct, strict=True) if r["terminated"] == "stuck")
    assert stuck  # the check can fail: some genome does end under the shorter window
    (short,) = stuck_window.rejudge(path, [0], top=6, window_s=0.5)
    assert sorted(short.fitness_by_end["stuck"]) == stuck
    assert sorted(short.end_s) == sorted(r["sim_time_s"] for r in direct if r["terminated"] == "stuck")


def test_bad_arguments_get_clear_errors(db, tmp_path):
    with pytest.raises(ValueError, match="top must be >= 1"):
        stuck_window.rejudge(db, [0], top=0, window_s=1.0)
    with pytest.raises(ValueError, match="window_s > 0"):
        stuck_window.rejudge(db, [0], top=1, window_s=0.0)
    other = tmp_path / "biped.sqlite"
    ResultsStore.create(other, config_from_dict({"name": "b", "body": "biped"})).close()
    with pytest.raises(ReportError, match="no actuated type"):
        stuck_window.rejudge(other, [0], top=1, window_s=1.0, kind="torso")
    script = Path(__file__).resolve().parents[2] / "scripts" / "stuck_window_check.py"
    missing = subprocess.run([sys.executable, str(script), "--db", str(tmp_path / "none.sqlite")],
                             capture_output=True, text=True)  # fmt: skip
    assert missing.returncode == 1 and "no such database" in missing.stderr
    later = subprocess.run([sys.executable, str(script), "--db", str(db), "--generations", "3"],
                           capture_output=True, text=True)  # fmt: skip
    assert later.returncode == 1 and "no generation 3" in later.stderr


def test_the_script_reads_the_committed_archive(db, tmp_path):
    from ppdw_evolve.store import archive

    archive.append(db, tmp_path / "archive")
    script = Path(__file__).resolve().parents[2] / "scripts" / "stuck_window_check.py"
    run = subprocess.run(
        [sys.executable, str(script), "--archive", str(tmp_path / "archive"), "--generations", "0", "--top", "1",
         "--window-s", "0.5", "--type", "torso"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    # each seed's fittest torso genome completed as stored (0.5, 0.6): both re-run in real episodes
    assert run.stdout.startswith(
        "generation 0: 2 torso genomes (each seed's top 1, nominal completed) under 0.5 s windows: "
    )
