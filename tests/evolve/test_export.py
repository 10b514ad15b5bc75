"""export: best genome of each seed as a genome JSON file with its result keys."""

from __future__ import annotations

import json
import sqlite3

import pytest
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.nodes.export import main
from ppdw_evolve.store.export import export_best
from ppdw_evolve.store.results import ResultsStore
from test_evaluators_fakes import N_LOCI, FakeConfig, fake_eval

CONFIG = FakeConfig().with_ga(population=8, generations=5)


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "run.sqlite"
    with ResultsStore.create(path, CONFIG) as store, LocalEvaluator(CONFIG, fake_eval) as ev:
        run_evolution(CONFIG, ev, store, [0, 7], n_loci=N_LOCI)
    return path


def test_best_genome_files_hold_the_best_individual_and_every_result_key(db, tmp_path):
    paths = export_best(db, tmp_path / "out")
    assert [p.name for p in paths] == ["best_seed0.json", "best_seed7.json"]
    with sqlite3.connect(db) as conn:
        for seed, path in zip((0, 7), paths, strict=True):
            doc = json.loads(path.read_text())
            top = conn.execute(
                "SELECT generation, idx, loci, fitness FROM individual WHERE seed=? ORDER BY fitness DESC, generation, idx",
                (seed,),
            ).fetchone()
            assert (doc["generation"], doc["index"], doc["loci"], doc["fitness"]) == (
                top[0],
                top[1],
                json.loads(top[2]),
                top[3],
            )
            assert (doc["config"], doc["config_name"], doc["body"], doc["seed"]) == (
                "configs/fake.yaml",
                "fake",
                "biped",
                seed,
            )
            assert doc["config_data"] == {k: v for k, v in CONFIG.to_dict().items() if k != "source_path"}
            result = fake_eval(CONFIG, doc["loci"])
            assert {k: doc[k] for k in result} == result
            assert len(doc["loci"]) == N_LOCI


def test_cli_writes_files_and_prints_them(db, tmp_path, capsys):
    assert main(["--db", str(db), "--out", str(tmp_path), "--seeds", "7"]) == 0
    out = capsys.readouterr().out
    assert "best_seed7.json  seed 7 gen" in out and (tmp_path / "best_seed7.json").exists()
    assert not (tmp_path / "best_seed0.json").exists()


def test_cli_missing_db_or_seed_is_a_clear_error(db, tmp_path, capsys):
    assert main(["--db", str(tmp_path / "nope.sqlite"), "--out", str(tmp_path / "o")]) == 2
    assert "nope.sqlite does not exist" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
    assert main(["--db", str(db), "--out", str(tmp_path / "o"), "--seeds", "3"]) == 2
    assert "no committed generation for seeds [3] (it has [0, 7])" in capsys.readouterr().err
