"""An export folder belongs to one run: another run's folder is refused (nothing written), the
same run exports into it again, and each exported seed's files are one set (no stale params file
or build plan beside a changed genome). Pure: fake evaluations, no ROS graph."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.nodes.export import main
from ppdw_evolve.store.export import export_best, export_run
from ppdw_evolve.store.export_folder import MARKER, STAGING, ExportFolderError, read_marker
from ppdw_evolve.store.results import ResultsStore
from test_evaluators_fakes import N_LOCI, FakeConfig, fake_eval

CONFIG = FakeConfig().with_ga(population=6, generations=3)


def make_run(path: Path, seeds=(0, 1)) -> Path:
    with ResultsStore.create(path, CONFIG) as store, LocalEvaluator(CONFIG, fake_eval) as ev:
        run_evolution(CONFIG, ev, store, list(seeds), n_loci=N_LOCI)
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    """Two runs of the same config in two databases (each its own run start)."""
    root = tmp_path_factory.mktemp("runs")
    return {"a": make_run(root / "a.sqlite"), "b": make_run(root / "b.sqlite")}


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def params(path: Path, doc: dict) -> list[Path]:
    """A stand-in for export --servo: one more file of the walker beside its genome."""
    extra = path.with_name(f"{path.stem}.servo_test.yaml")
    extra.write_text(f"seed {doc['seed']} loci {doc['loci'][:2]}\n")
    return [extra]


def test_another_runs_folder_is_refused_and_left_untouched(runs, tmp_path, capsys):
    out = tmp_path / "best"
    export_run(runs["a"], out, extras=params)
    before = snapshot(out)
    marker = read_marker(out)
    assert marker is not None and marker["database"] == str(runs["a"])
    assert marker["files"] == {"0": ["best_seed0.json", "best_seed0.servo_test.yaml"],
                               "1": ["best_seed1.json", "best_seed1.servo_test.yaml"]}  # fmt: skip
    with pytest.raises(ExportFolderError, match="holds the export of another run"):
        export_best(runs["b"], out)
    assert main(["--db", str(runs["b"]), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert f"holds the export of another run (fake, started {marker['run_started_at']}" in err
    assert f"database {runs['a']}); export elsewhere (--out DIR) or delete {out}" in err
    assert snapshot(out) == before and not (out / STAGING).exists()


def test_the_same_run_exports_again_and_replaces_a_changed_seeds_whole_set(runs, tmp_path):
    out = tmp_path / "best"
    export_run(runs["a"], out, extras=params)
    export_best(runs["a"], out)  # same run, same genomes: the params files still fit them
    assert sorted(snapshot(out)) == ["best_seed0.json", "best_seed0.servo_test.yaml",
                                     "best_seed1.json", "best_seed1.servo_test.yaml", MARKER]  # fmt: skip
    # seed 0's genome changes (a resumed run found a better walker): its old params file goes
    doc = json.loads((out / "best_seed0.json").read_text())
    doc["fitness"] = -1.0
    (out / "best_seed0.json").write_text(json.dumps(doc))
    (out / "best_seed0.plan.png").write_bytes(b"a plan of that older walker")
    export_best(runs["a"], out, seeds=[0])
    files = snapshot(out)
    assert sorted(files) == ["best_seed0.json", "best_seed1.json", "best_seed1.servo_test.yaml", MARKER]
    assert json.loads(files["best_seed0.json"])["fitness"] != -1.0
    marker = read_marker(out)
    assert marker is not None and marker["files"] == {"0": ["best_seed0.json"],
                                                      "1": ["best_seed1.json", "best_seed1.servo_test.yaml"]}  # fmt: skip


def test_a_failed_export_leaves_the_folder_as_it_was(runs, tmp_path):
    out = tmp_path / "best"
    export_run(runs["a"], out, extras=params)
    (out / STAGING).mkdir()  # a leftover of a killed export: cleared
    (out / STAGING / "best_seed0.json").write_text("half")
    before = snapshot(out)

    def broken(path: Path, doc: dict) -> list[Path]:
        raise ValueError("no plan for this walker")

    with pytest.raises(ValueError, match="no plan"):
        export_run(runs["a"], out, extras=broken)
    assert snapshot(out) == before and not (out / STAGING).exists()


def test_folders_without_a_marker(runs, tmp_path):
    loose = tmp_path / "loose"
    loose.mkdir()
    (loose / "best_seed0.json").write_text("{}")  # by hand, or by an earlier version
    with pytest.raises(ExportFolderError, match=f"{loose} holds 1 best_seed files of an unknown run"):
        export_best(runs["a"], loose)
    shared = tmp_path / "shared"  # a folder with other things in it and no export: taken
    shared.mkdir()
    (shared / "notes.txt").write_text("mine")
    assert [p.name for p in export_best(runs["a"], shared)] == ["best_seed0.json", "best_seed1.json"]
    assert (shared / "notes.txt").read_text() == "mine"
    moved = tmp_path / "moved"  # a database copied elsewhere is the same run
    moved.mkdir()
    copy = tmp_path / "copy.sqlite"
    with sqlite3.connect(runs["a"]) as src, sqlite3.connect(copy) as dst:
        src.backup(dst)
    export_best(runs["a"], moved)
    export_best(copy, moved)
    marker = read_marker(moved)
    assert marker is not None and marker["database"] == str(copy)
