"""The SQLite results store: open modes, schema checks, one atomic transaction per generation."""

from __future__ import annotations

import json
import math
import sqlite3

import numpy as np
import pytest
from ppdw_evolve.evolution.ga import ElitistGA
from ppdw_evolve.store.results import (
    ConfigMismatchError,
    ResultsStore,
    SchemaError,
    StoreError,
    StoreExistsError,
)
from test_evaluators_fakes import N_LOCI, FakeConfig, fake_eval

CONFIG = FakeConfig().with_ga(population=6)


def population(seed=0, generation=0, n=6) -> tuple[np.ndarray, list[dict]]:
    loci = ElitistGA(N_LOCI, n, 0.1, 0.1, seed + 100 * generation).ask()
    return loci, [fake_eval(CONFIG, row) for row in loci.tolist()]


def commit(store, seed, generation, **kw):
    loci, results = population(seed, generation)
    store.commit_generation(seed, generation, loci, results, **kw)
    return loci, results


def count(path, table) -> int:
    with sqlite3.connect(path) as conn:
        return conn.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0]


# ----------------------------------------------------------------------------- open modes
def test_new_db_refuses_an_existing_run_and_says_how_to_resume(tmp_path):
    path = tmp_path / "sub" / "run.sqlite"
    with ResultsStore.create(path, CONFIG) as store:
        commit(store, 0, 0)
        assert store._conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    with pytest.raises(
        StoreExistsError, match=r"already holds run 'fake' .*1 generations committed.*resume:=true"
    ):
        ResultsStore.create(path, CONFIG)
    assert count(path, "individual") == 6


def test_new_db_accepts_an_existing_empty_file(tmp_path):
    path = tmp_path / "empty.sqlite"
    path.write_bytes(b"")
    with ResultsStore.create(path, CONFIG) as store:
        assert store.run_info()["config_name"] == "fake"


def test_resume_checks_the_config(tmp_path):
    path = tmp_path / "run.sqlite"
    ResultsStore.create(path, CONFIG).close()
    with pytest.raises(ConfigMismatchError, match=r"ga\.population \(stored 6, requested 10\)"):
        ResultsStore.resume(path, CONFIG.with_ga(population=10))
    with pytest.raises(ConfigMismatchError, match=r"duration_s \(stored 2.0, requested 3.0\)"):
        ResultsStore.resume(path, FakeConfig(duration_s=3.0, ga=CONFIG.ga))
    moved = FakeConfig(source_path="/elsewhere/fake.yaml", ga=CONFIG.ga)
    with ResultsStore.resume(path, moved) as store:  # where the YAML lives is not compared
        assert store.config_dict() == CONFIG.to_dict()
        assert [r[0] for r in store._conn.execute("SELECT mode FROM session ORDER BY id")] == [
            "new",
            "resume",
        ]


def test_resume_needs_an_existing_run(tmp_path):
    with pytest.raises(StoreError, match="cannot resume: .*missing.sqlite does not exist"):
        ResultsStore.resume(tmp_path / "missing.sqlite", CONFIG)
    path = tmp_path / "empty.sqlite"
    path.write_bytes(b"")
    with pytest.raises(StoreError, match="holds no run"):
        ResultsStore.resume(path, CONFIG)


def test_open_for_run_resumes_only_an_existing_run(tmp_path):
    path = tmp_path / "run.sqlite"
    with ResultsStore.open_for_run(path, CONFIG, resume=True) as store:  # nothing to resume: new run
        commit(store, 0, 0)
    with ResultsStore.open_for_run(path, CONFIG, resume=True) as store:
        assert store.last_generation(0) == 0
    with pytest.raises(StoreExistsError):
        ResultsStore.open_for_run(path, CONFIG, resume=False)
    with pytest.raises(ConfigMismatchError):
        ResultsStore.open_for_run(path, CONFIG.with_ga(mutation_rate=0.05), resume=True)


def test_read_only_mode(tmp_path):
    with pytest.raises(StoreError, match="does not exist"):
        ResultsStore.open_readonly(tmp_path / "nope.sqlite")
    path = tmp_path / "run.sqlite"
    with ResultsStore.create(path, CONFIG) as store:
        loci, results = commit(store, 2, 0)
    with ResultsStore.open_readonly(path) as ro:
        got_loci, got_results = ro.population(2, 0)
        assert np.array_equal(got_loci, loci) and got_results == results
        with pytest.raises(StoreError, match="read-only"):
            ro.commit_generation(2, 1, loci, results)
    assert count(path, "generation") == 1


def test_unknown_schema_or_foreign_file_gives_a_clear_message(tmp_path):
    path = tmp_path / "old.sqlite"
    ResultsStore.create(path, CONFIG).close()
    with sqlite3.connect(path) as conn:
        conn.execute("UPDATE meta SET value='0' WHERE key='schema_version'")
    for opener in (lambda: ResultsStore.open_readonly(path), lambda: ResultsStore.resume(path, CONFIG)):
        with pytest.raises(SchemaError, match="schema version 0; this ppdw_evolve reads versions 1-2"):
            opener()
    other = tmp_path / "other.sqlite"
    with sqlite3.connect(other) as conn:
        conn.execute("CREATE TABLE stuff (x)")
    with pytest.raises(SchemaError, match="not a ppdw results database"):
        ResultsStore.create(other, CONFIG)
    text = tmp_path / "notes.sqlite"
    text.write_text("hello, this is not a database at all" * 10)
    with pytest.raises(SchemaError, match="not an SQLite database"):
        ResultsStore.open_readonly(text)


# ----------------------------------------------------------------------------- writing
class FailingConnection:
    """Delegates to a real connection but raises on the statement that starts with ``fail_on``."""

    def __init__(self, conn, fail_on):
        self._conn, self._fail_on = conn, fail_on

    def execute(self, sql, *args):
        if sql.startswith(self._fail_on):
            raise RuntimeError("simulated crash in the middle of a generation")
        return self._conn.execute(sql, *args)

    def __getattr__(self, name):
        return getattr(self._conn, name)


@pytest.mark.parametrize("fail_on", ["INSERT INTO generation", "INSERT INTO ga_state"])
def test_a_crash_mid_generation_commits_nothing_of_it(tmp_path, fail_on):
    path = tmp_path / "run.sqlite"
    store = ResultsStore.create(path, CONFIG)
    commit(store, 0, 0, ga_state={"gen": 1})
    real = store._conn
    store._conn = FailingConnection(real, fail_on)
    with pytest.raises(RuntimeError, match="simulated crash"):
        commit(store, 0, 1, ga_state={"gen": 2})
    # Another connection (as after a crash) sees generation 0 only.
    with sqlite3.connect(path) as other:
        assert other.execute("SELECT COUNT(*), MAX(generation) FROM individual").fetchone() == (6, 0)
        assert other.execute("SELECT COUNT(*) FROM generation").fetchone()[0] == 1
        assert other.execute("SELECT COUNT(*) FROM ga_state").fetchone()[0] == 1
    store._conn = real
    assert store.last_generation(0) == 0
    commit(store, 0, 1)
    assert store.last_generation(0) == 1 and count(path, "individual") == 12
    store.close()


def test_an_unserializable_result_commits_nothing(tmp_path):
    store = ResultsStore.create(tmp_path / "run.sqlite", CONFIG)
    loci, results = population()
    results[3] = {**results[3], "extra": object()}
    with pytest.raises(TypeError):
        store.commit_generation(0, 0, loci, results)
    assert store.last_generation(0) is None and store.content()["individual"] == []


def test_generations_must_follow_each_other(tmp_path):
    store = ResultsStore.create(tmp_path / "run.sqlite", CONFIG)
    with pytest.raises(StoreError, match="seed 0: committing generation 1, expected 0"):
        commit(store, 0, 1)
    commit(store, 0, 0)
    with pytest.raises(StoreError, match="committing generation 0, expected 1"):
        commit(store, 0, 0)
    with pytest.raises(ValueError, match=r"\(6, 6\) loci for 5 results"):
        store.commit_generation(0, 1, *(lambda lr: (lr[0], lr[1][:5]))(population()))


def test_rows_hold_every_result_key_and_generation_stats(tmp_path):
    store = ResultsStore.create(tmp_path / "run.sqlite", CONFIG)
    loci, results = population()
    results[1] = {**results[1], "cost_of_transport": float("nan"), "terminated": "stuck"}
    store.commit_generation(
        0, 0, loci, results, parents=[0, 1, 2, 0, 1, 2], copied=[0, 0, 0, 1, 1, 1], evals=4, wall_time_s=0.5
    )
    row = store._conn.execute(
        "SELECT parent, copied, loci, fitness, distance_m, cost_of_transport, terminated, sim_time_s, result "
        "FROM individual WHERE idx=1"
    ).fetchone()
    assert row[:2] == (1, 0) and json.loads(row[2]) == loci[1].tolist()
    assert row[3] == results[1]["fitness"] and row[4] == results[1]["distance_m"]
    assert row[5] is None and row[6] == "stuck" and row[7] == 2.0
    stored = json.loads(row[8])
    assert set(stored) == set(results[1]) and math.isnan(stored["cost_of_transport"])
    fit = [r["fitness"] for r in results]
    (gen,) = store.generation_rows(0)
    assert (gen["best_fitness"], gen["mean_fitness"], gen["worst_fitness"]) == (
        max(fit),
        np.mean(fit),
        min(fit),
    )
    assert gen["evals"] == 4 and gen["wall_time_s"] == 0.5


def test_best_individual_over_generations_ties_go_to_the_earliest(tmp_path):
    store = ResultsStore.create(tmp_path / "run.sqlite", CONFIG)
    loci = np.zeros((3, N_LOCI))
    for g, fits in enumerate([[1.0, 2.0, 0.5], [2.0, 1.5, 2.0], [3.0, 1.0, 3.0]]):
        store.commit_generation(5, g, loci + g / 100, [{"fitness": f, "g": g} for f in fits])
    best = store.best_individual(5)
    assert (best["generation"], best["index"], best["result"]) == (2, 0, {"fitness": 3.0, "g": 2})
    assert best["loci"] == [0.02] * N_LOCI
    store.commit_generation(6, 0, loci, [{"fitness": 1.0}, {"fitness": 1.0}, {"fitness": 0.0}])
    assert (store.best_individual(6)["generation"], store.best_individual(6)["index"]) == (0, 0)
    assert store.best_individual(7) is None and store.seeds() == [5, 6]


def test_individual_columns_of_chosen_generations_only(tmp_path):
    store = ResultsStore.create(tmp_path / "run.sqlite", CONFIG)
    for seed in (0, 1):
        for g in range(4):
            commit(store, seed, g)
    every = list(store.individual_columns(("fitness",)))
    assert len(every) == 2 * 4 * 6 and every == sorted(every)
    some = list(store.individual_columns(("fitness",), generations=[3, 1, 3, 9]))
    assert some == [row for row in every if row[1] in (1, 3)]
    assert list(store.individual_columns(("fitness",), generations=())) == []
