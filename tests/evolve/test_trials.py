"""trial (issue 11, section 3): measured runs of a built walker stored beside the run; schema 1 -> 2;
the report's measured-versus-simulated speed."""

from __future__ import annotations

import sqlite3

import pytest
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.nodes.trial import main
from ppdw_evolve.report.trials import section, trial_rows
from ppdw_evolve.store.results import SCHEMA_VERSION, ResultsStore
from test_evaluators_fakes import N_LOCI, FakeConfig, fake_eval

pytestmark = pytest.mark.timeout(120)

CONFIG = FakeConfig().with_ga(population=6, generations=3)


@pytest.fixture
def db(tmp_path):
    path = tmp_path / "run.sqlite"
    with ResultsStore.create(path, CONFIG) as store, LocalEvaluator(CONFIG, fake_eval) as ev:
        run_evolution(CONFIG, ev, store, [0, 3], n_loci=N_LOCI)
    return path


def _version(path) -> str:
    with sqlite3.connect(path) as conn:
        return conn.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()[0]


def test_trial_is_stored_against_the_seeds_best_walker(db, capsys):
    assert (
        main(
            [
                "--db",
                str(db),
                "--seed",
                "3",
                "--distance-m",
                "0.84",
                "--seconds",
                "20",
                "--notes",
                "oak floor",
            ]
        )
        == 0
    )
    assert "0.840 m in 20.0 s = 0.0420 m/s" in capsys.readouterr().out  # prints what it stored
    with ResultsStore.open_readonly(db) as store:
        (t,) = store.trials()
        best = store.best_individual(3)
    assert (t["seed"], t["generation"], t["index"]) == (3, best["generation"], best["index"])
    assert (t["distance_m"], t["seconds"], t["notes"]) == (0.84, 20.0, "oak floor")


def test_report_shows_measured_against_simulated_speed(db):
    assert main(["--db", str(db), "--seed", "0", "--distance-m", "0.5", "--seconds", "10"]) == 0
    assert (
        main(["--db", str(db), "--seed", "0", "--distance-m", "0.7", "--seconds", "10", "--notes", "a | b"])
        == 0
    )
    with ResultsStore.open_readonly(db) as store:
        best = store.best_individual(0)
    simulated = best["result"]["distance_m"] / best["result"]["sim_time_s"]
    rows = trial_rows(db)
    assert [r["measured_speed_m_s"] for r in rows] == pytest.approx([0.05, 0.07])
    assert rows[0]["simulated_speed_m_s"] == pytest.approx(simulated)
    text = "\n".join(section(db))
    assert "Sim versus real" in text
    ratio = f"{0.05 / simulated:.2f}" if simulated > 0 else "-"  # no ratio to a walker that went backwards
    assert f"| 0.0500 | {simulated:.4f} | {ratio} |" in text
    assert "a / b" in text  # free text cannot break the table


def test_no_trials_no_section(db):
    assert section(db) == []


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seed", "9", "--distance-m", "1", "--seconds", "5"], "no committed generation for seed 9"),
        (["--seed", "0", "--distance-m", "1", "--seconds", "0"], "--seconds must be a positive number"),
        (["--seed", "0", "--distance-m", "nan", "--seconds", "5"], "--distance-m must be a finite number"),
    ],
)
def test_bad_input_is_refused_and_stores_nothing(db, args, message, capsys):
    assert main(["--db", str(db), *args]) == 2
    assert message in capsys.readouterr().err
    with ResultsStore.open_readonly(db) as store:
        assert store.trials() == []


def test_missing_database_is_a_clear_error_and_not_created(tmp_path, capsys):
    path = tmp_path / "nothing.sqlite"
    assert main(["--db", str(path), "--seed", "0", "--distance-m", "1", "--seconds", "5"]) == 2
    assert "does not exist" in capsys.readouterr().err and not path.exists()


def test_a_schema_1_database_still_opens_and_gains_the_trial_table(db):
    with sqlite3.connect(db) as conn:  # what a database written before trials looks like
        conn.execute("DROP TABLE trial")
        conn.execute("UPDATE meta SET value='1' WHERE key='schema_version'")
    with ResultsStore.open_readonly(db) as store:  # reading leaves it as it is
        assert store.trials() == [] and store.seeds() == [0, 3]
    assert _version(db) == "1"
    assert section(db) == []
    assert main(["--db", str(db), "--seed", "0", "--distance-m", "0.3", "--seconds", "6"]) == 0
    assert _version(db) == str(SCHEMA_VERSION) == "2"
    with ResultsStore.open_readonly(db) as store:
        assert len(store.trials()) == 1 and store.best_individual(0) is not None


def test_an_unknown_schema_version_is_still_refused(db):
    with sqlite3.connect(db) as conn:
        conn.execute("UPDATE meta SET value='99' WHERE key='schema_version'")
    with pytest.raises(Exception, match="schema version 99"):
        ResultsStore.open_readonly(db)


def test_a_run_stored_before_the_kit_keys_still_resumes(tmp_path):
    """A real experiment config stored without the keys issue 11 added (actuator, kit, the speed
    limit) resumes under today's config; a config that really differs is still refused."""
    import json
    from pathlib import Path

    from ppdw_evolve.store.results import ConfigMismatchError
    from ppdw_sim.experiment.config import load_config

    config = load_config(Path(__file__).resolve().parents[2] / "configs" / "demo.yaml")
    path = tmp_path / "old.sqlite"
    ResultsStore.create(path, config).close()
    with sqlite3.connect(path) as conn:
        old = json.loads(conn.execute("SELECT config_json FROM run").fetchone()[0])
        for key in ("actuator", "kit"):
            del old[key]
        del old["physics"]["oscillator_speed_limit_rad_s"]
        conn.execute("UPDATE run SET config_json=?", (json.dumps(old),))
    ResultsStore.resume(path, config).close()
    with pytest.raises(ConfigMismatchError, match="duration_s"):
        ResultsStore.resume(path, config.with_overrides(duration_s=3.0))
