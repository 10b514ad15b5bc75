"""A run's database as committed, append-only chunks (store/archive.py): what a fresh clone restores
is the database the run wrote, and the restored run resumes to the uninterrupted run's database."""

from __future__ import annotations

import hashlib
import json
import os
import sqlite3
import subprocess
import threading
from pathlib import Path

import pytest
from ppdw_evolve.nodes import archive as archive_cli
from ppdw_evolve.store import archive
from ppdw_evolve.store.results import ResultsStore
from test_store_resume import CONFIG, evolve

REPO = Path(__file__).resolve().parents[2]
INSTALLED = REPO / "ros_ws/install/ppdw_evolve/lib/ppdw_evolve/archive"


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """Outcome and content of the run never stopped."""
    return evolve(tmp_path_factory.mktemp("uninterrupted") / "run.sqlite")


def whole(path: Path) -> dict[str, list[tuple]]:
    """Every row of every table, volatile columns included."""
    with sqlite3.connect(path) as conn:
        tables = [
            r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table' ORDER BY name")
        ]
        return {t: sorted(conn.execute(f"SELECT * FROM {t}").fetchall(), key=repr) for t in tables}


def stopped_run(path: Path, at: tuple[int, int]) -> None:
    """The uninterrupted run stopped once seed ``at[0]`` committed generation ``at[1]``."""
    stop = threading.Event()
    evolve(path, stop_flag=stop, on_generation=lambda r: stop.set() if (r.seed, r.generation) == at else None)


def test_restore_gives_every_row_the_run_wrote_and_chunks_only_grow(tmp_path, uninterrupted):
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    stopped_run(db, (1, 2))
    first = archive.append(db, folder)
    assert first.chunk == folder / "chunk-0001.json.xz" and (first.generations, first.individuals) == (8, 80)
    first_bytes = first.chunk.read_bytes()
    assert archive.append(db, folder).chunk is None  # nothing new: no chunk
    with ResultsStore.open_for_trials(db) as store:
        store.add_trial(0, 0.42, 6.0, "kitchen floor")
    evolve(db, resume=True)
    second = archive.append(db, folder)
    assert (second.generations, second.individuals) == (10, 100)
    assert first.chunk.read_bytes() == first_bytes
    manifest = archive.read_manifest(folder)
    assert [c["generations"] for c in manifest["chunks"]] == [
        {"0": [0, 2], "1": [0, 2], "2": [0, 1]},
        {"0": [3, 5], "1": [3, 5], "2": [2, 5]},
    ]
    assert archive.archived_generations(manifest) == {0: 5, 1: 5, 2: 5}
    restored = tmp_path / "fresh" / "run.sqlite"
    restored.parent.mkdir()
    assert archive.restore(folder, restored) == 18
    assert sorted(p.name for p in restored.parent.iterdir()) == ["run.sqlite"]  # no temp or WAL files left
    assert whole(restored) == whole(db)  # sessions, trials, wall times and commit times too
    with ResultsStore.open_readonly(restored) as store:
        assert store.content() == uninterrupted[1] and len(store.trials()) == 1


def test_a_restored_run_resumes_to_the_uninterrupted_database(tmp_path, uninterrupted):
    db, folder = tmp_path / "machine1.sqlite", tmp_path / "archive"
    stopped_run(db, (0, 3))
    archive.append(db, folder)
    db.unlink()  # the next session's machine has only the committed archive
    fresh = tmp_path / "machine2.sqlite"
    archive.restore(folder, fresh)
    outcome, content = evolve(fresh, resume=True)
    assert content == uninterrupted[1] and outcome.best == uninterrupted[0].best
    archive.append(fresh, folder)  # the resumed run's new generations and its session continue the archive
    again = tmp_path / "machine3.sqlite"
    archive.restore(folder, again)
    assert whole(again) == whole(fresh)


def test_a_complete_run_resumed_again_archives_its_session_alone(tmp_path, uninterrupted):
    """Restarting a run chain resumes its complete runs too: the archive gets a chunk holding only
    the new session row, which restores like any other (and holds no genomes to re-check)."""
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    evolve(db)
    archive.append(db, folder)
    _outcome, content = evolve(db, resume=True)  # nothing left to evaluate
    assert content == uninterrupted[1]
    alone = archive.append(db, folder)
    assert alone.chunk is not None and (alone.generations, alone.individuals) == (0, 0)
    chunk = archive.read_manifest(folder)["chunks"][-1]
    assert chunk["rows"] == {"session": 1} and chunk["generations"] == {}
    restored = tmp_path / "restored.sqlite"
    archive.restore(folder, restored)
    assert whole(restored) == whole(db)


def test_append_reads_one_snapshot_while_the_run_holds_its_database(tmp_path):
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    stopped_run(db, (2, 1))
    with ResultsStore.resume(db, CONFIG):  # the run's writer lock and connection are held
        out = archive.append(db, folder)
    assert (out.generations, out.individuals) == (6, 60)


def test_a_changed_or_missing_chunk_restores_nothing(tmp_path):
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    stopped_run(db, (1, 1))
    chunk = archive.append(db, folder).chunk
    data = bytearray(chunk.read_bytes())
    data[len(data) // 2] ^= 0xFF
    chunk.write_bytes(bytes(data))
    target = tmp_path / "out" / "run.sqlite"
    target.parent.mkdir()
    with pytest.raises(archive.ArchiveError, match="does not match its SHA-256.*check it out again"):
        archive.restore(folder, target)
    chunk.unlink()
    with pytest.raises(archive.ArchiveError, match="cannot be read"):
        archive.restore(folder, target)
    assert list(target.parent.iterdir()) == []


def test_archiving_refuses_another_run_or_a_database_behind_its_archive(tmp_path):
    db, other, folder = tmp_path / "run.sqlite", tmp_path / "other.sqlite", tmp_path / "archive"
    stopped_run(db, (1, 2))
    archive.append(db, folder)
    evolve(other, config=CONFIG.with_ga(generations=1))
    with pytest.raises(archive.ArchiveError, match="archives another run .* use another folder"):
        archive.append(other, folder)
    behind = tmp_path / "behind.sqlite"
    archive.restore(folder, behind)
    with sqlite3.connect(behind) as conn:
        for table in ("individual", "generation", "ga_state"):
            conn.execute(f"DELETE FROM {table} WHERE seed=0 AND generation=2")
    with pytest.raises(archive.ArchiveError, match="seed 0 to generation 1, the archive to 2: restore"):
        archive.append(behind, folder)
    before = behind.read_bytes()
    with pytest.raises(archive.ArchiveError, match="exists: restore into a new path"):
        archive.restore(folder, behind)
    assert behind.read_bytes() == before
    with pytest.raises(archive.ArchiveError, match="holds no manifest.json"):
        archive.restore(tmp_path / "nowhere", tmp_path / "x.sqlite")
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "manifest.json").write_text('{"format": "zip"}')
    with pytest.raises(archive.ArchiveError, match="not a ppdw-results-archive/1 manifest"):
        archive.append(db, tmp_path / "bad")


def test_cli_appends_restores_and_refuses_with_exit_2(tmp_path, capsys):
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    stopped_run(db, (2, 0))
    assert archive_cli.main(["append", "--db", str(db), "--dir", str(folder)]) == 0
    assert "chunk-0001.json.xz (3 generations, 30 individuals" in capsys.readouterr().out
    assert archive_cli.main(["restore", "--dir", str(folder), "--db", str(db)]) == 2
    assert "exists: restore into a new path" in capsys.readouterr().err
    assert archive_cli.main(["append", "--db", str(tmp_path / "none.sqlite"), "--dir", str(folder)]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_installed_executable_restores_a_run(tmp_path):
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    stopped_run(db, (2, 2))
    archive.append(db, folder)
    out = subprocess.run([str(INSTALLED), "restore", "--dir", str(folder), "--db", str(tmp_path / "r.sqlite")],
                         capture_output=True, text=True, timeout=60, env=os.environ)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "restored" in out.stdout and "3 seeds at generations 0-2, 90 individuals" in out.stdout
    assert whole(tmp_path / "r.sqlite") == whole(db)


@pytest.mark.parametrize("manifest", sorted((REPO / "results/archive").glob("*/manifest.json")),
                         ids=lambda p: p.parent.name)  # fmt: skip
def test_committed_archives_hold_every_chunk_their_manifest_names(manifest):
    """A chunk written but not committed (or committed cut short) fails here, not on the next clone."""
    data = json.loads(manifest.read_text())
    assert data["format"] == archive.FORMAT
    for chunk in data["chunks"]:
        path = manifest.parent / chunk["file"]
        assert path.is_file(), f"{path} is named in its manifest but missing: git add it"
        assert hashlib.sha256(path.read_bytes()).hexdigest() == chunk["sha256"], path
    archive.archived_generations(data)


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True, text=True).stdout


def test_archive_loop_commits_only_each_runs_archive_into_the_target_checkout(tmp_path):
    """scripts/archive_loop.sh once (interval 0): a run clone's database becomes a commit of its archive
    folder in the target checkout, other staged work there stays staged, and a second pass with
    nothing new commits nothing."""
    run_clone, target = tmp_path / "run", tmp_path / "main"
    (run_clone / "results/converged").mkdir(parents=True)
    # the clone's built environment and its run list (`make archive-runs`): this checkout's
    for name in (".venv", "ros_ws", "Makefile"):
        (run_clone / name).symlink_to(REPO / name)
    stopped_run(run_clone / "results/converged/exp2_no_stuck.sqlite", (1, 1))
    target.mkdir()
    _git(target, "init", "-q")
    _git(target, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "--allow-empty", "-m", "start")
    (target / "work.txt").write_text("staged, not the loop's\n")
    _git(target, "add", "work.txt")
    env = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@t"}  # fmt: skip
    script = [str(REPO / "scripts/archive_loop.sh"), str(run_clone), str(target), "0"]
    for _ in range(2):
        out = subprocess.run(script, capture_output=True, text=True, timeout=120, env=env)
        assert out.returncode == 0, out.stderr
    log = _git(target, "log", "--format=%s", "--name-only")
    assert log.count("archive: exp2_no_stuck") == 1, log
    assert "results/archive/exp2_no_stuck/manifest.json" in log and "work.txt" not in log
    assert _git(target, "status", "--porcelain").splitlines() == ["A  work.txt"]
    restored = tmp_path / "restored.sqlite"
    archive.restore(target / "results/archive/exp2_no_stuck", restored)
    assert whole(restored) == whole(run_clone / "results/converged/exp2_no_stuck.sqlite")


def test_database_or_restored_gives_the_database_or_a_temporary_restore(tmp_path):
    db, folder = tmp_path / "run.sqlite", tmp_path / "archive"
    stopped_run(db, (0, 1))
    archive.append(db, folder)
    with archive.database_or_restored(db, None) as path:
        assert path == db
    with archive.database_or_restored(None, folder) as path:
        assert path != db and whole(path) == whole(db)
    assert not path.exists()  # the temporary restore is gone
    for both_or_neither in ((db, folder), (None, None)):
        with pytest.raises(archive.StoreError, match="not both or neither"):
            with archive.database_or_restored(*both_or_neither):
                pass
    with pytest.raises(archive.StoreError, match="no such database"):
        with archive.database_or_restored(tmp_path / "none.sqlite", None):
            pass
