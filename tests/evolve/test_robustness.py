"""Robustness checks: perturbed configs, the slope-aware fall test, and the CLI on a tiny real run."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from ppdw_evolve.evolution.job import EvolveJob, JobSettings
from ppdw_evolve.nodes import robustness as robustness_cli
from ppdw_evolve.report.robustness import VARIANT_NAMES, evaluate_variant, variant_config
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.genome import gene_table
from ppdw_sim.engines import other_engine
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import load_config

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def tiny_db(tmp_path_factory) -> Path:
    db = tmp_path_factory.mktemp("rob") / "exp2.sqlite"
    job = EvolveJob(JobSettings(config=str(REPO / "configs/exp2_single_actuator.yaml"), backend="local", workers=1,
                                db=str(db), seeds=3, generations=2, population=6, duration_s=0.4,
                                export_dir=str(db.parent / "best")))  # fmt: skip
    try:
        job.run()
    finally:
        job.close()
    return db


def test_variant_configs_change_one_thing():
    cfg = load_config(REPO / "configs/exp2_single_actuator.yaml")
    base = variant_config(cfg, "nominal")
    expected = {
        "dt/2": ("timestep_s", 0.005), "friction x0.8": ("friction", 0.8), "friction x1.2": ("friction", 1.2),
        "stiffness x0.5": ("contact_stiffness_n_m", 2500.0), "stiffness x2": ("contact_stiffness_n_m", 10000.0),
        "uphill 2deg": ("slope_rad", math.radians(2)), "downhill 2deg": ("slope_rad", -math.radians(2)),
        "other engine": ("engine", "mujoco"),
    }  # fmt: skip
    assert set(expected) == set(VARIANT_NAMES)
    for name, (key, value) in expected.items():
        d = variant_config(cfg, name)
        assert d["physics"][key] == (value if isinstance(value, str) else pytest.approx(value))
        changed = {k for k in d["physics"] if d["physics"][k] != base["physics"][k]}
        assert changed == {key}
        assert {k: v for k, v in d.items() if k != "physics"} == {
            k: v for k, v in base.items() if k != "physics"
        }
    with pytest.raises(ValueError, match="unknown perturbation"):
        variant_config(cfg, "gravity x2")


def test_the_bottle_walker_is_checked_in_the_other_engine_too():
    """The RC servo model runs in both engines: the kit's 'other engine' column is a real episode."""
    cfg = load_config(REPO / "configs/bottle_ppdw.yaml").with_overrides(duration_s=1.0)
    loci = [0.0] * len(gene_table(cfg.body))
    other = variant_config(cfg, "other engine")
    assert other["physics"]["engine"] == other_engine(cfg.physics.engine) != cfg.physics.engine
    assert other["actuator"] == cfg.to_dict()["actuator"]
    there, here = evaluate_variant(other, loci), evaluate_variant(variant_config(cfg, "nominal"), loci)
    assert there["sim_time_s"] > 0.0 and there != here


def test_evaluate_variant_matches_the_stored_result(tiny_db):
    with ResultsStore.open_readonly(tiny_db) as store:
        config = store.config_dict()
        best = max((store.best_individual(s) for s in store.seeds()), key=lambda b: b["result"]["fitness"])
    config.pop("source_path", None)
    nominal = evaluate_variant(config, best["loci"])
    assert nominal["fitness"] == best["result"]["fitness"]
    assert nominal["distance_m"] == best["result"]["distance_m"]
    # On a slope the ground-relative fall test replaces the stock one; a flat "slope" equals the stock run.
    up = dict(config, physics=dict(config["physics"], slope_rad=math.radians(2)))
    r = evaluate_variant(up, best["loci"])
    assert set(r) == {"distance_m", "fitness", "terminated", "sim_time_s"}
    assert r["terminated"] in (None, "fell", "crawled", "stuck", "unstable")
    stock = evaluate_loci(config, best["loci"])
    assert stock["fitness"] == nominal["fitness"]


def test_robustness_cli_on_tiny_run(tiny_db, tmp_path, capsys):
    out = tmp_path / "rob.json"
    assert robustness_cli.main(["--db", str(tiny_db), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    with ResultsStore.open_readonly(tiny_db) as store:
        bests = {s: store.best_individual(s) for s in store.seeds()}
    completed = sorted(s for s, b in bests.items() if b["result"]["terminated"] is None)
    assert completed
    doc = json.loads(out.read_text())
    assert [r["seed"] for r in doc["seeds"]] == completed
    assert sorted(doc["skipped_seeds"]) == sorted(set(bests) - set(completed))
    for r in doc["seeds"]:
        assert set(r["variants"]) == set(VARIANT_NAMES)
        assert r["nominal"]["fitness"] == bests[r["seed"]]["result"]["fitness"]
        assert r["reproduced"] is True
        assert set(r["kept"]) == set(VARIANT_NAMES)
    rows = [line for line in printed.splitlines() if line.startswith("| ") and not line.startswith("| seed")]
    assert len(rows) == len(completed)
    assert "(differs)" not in printed
    for name in VARIANT_NAMES:
        assert name in printed
    # The cross-engine column: the same genome in MuJoCo, counted in the summary, not in "robust".
    for r in doc["seeds"]:
        other = r["variants"]["other engine"]
        assert other["terminated"] in (None, "fell", "crawled", "stuck", "unstable")
        kept = r["kept"]["other engine"]
        expected = None if kept is None else (other["terminated"] is None and kept >= 0.5)
        assert r["kept_across_engines"] == expected
    if any(r["kept"]["other engine"] is not None for r in doc["seeds"]):
        assert "Across engines (other engine):" in printed
    # Markdown output and a seed filter.
    md = tmp_path / "rob.md"
    assert robustness_cli.main(["--db", str(tiny_db), "--out", str(md), "--seeds", str(completed[0])]) == 0
    assert md.read_text().count(f"| {completed[0]} |") == 1


def test_robustness_cli_errors(tiny_db, tmp_path, capsys):
    bad = tmp_path / "bad.sqlite"
    bad.write_bytes(b"\x00garbage" * 200)
    assert robustness_cli.main(["--db", str(bad)]) == 2
    assert "not an SQLite database" in capsys.readouterr().err
    assert robustness_cli.main(["--db", str(tiny_db), "--seeds", "99"]) == 2
    assert "no committed generation for seeds [99]" in capsys.readouterr().err
