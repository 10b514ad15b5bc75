"""scripts/continue_runs.sh: clones or fast-forwards the run clone, starts the run chain and the
archive loop each in its own process group, and starts neither twice. Exercised in a throw-away
repository whose Makefile and archive loop are stand-ins that only sleep (the real targets are
read in test_make_replicate_targets.py)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
STUB_MAKEFILE = "replicate-converged:\n\t@echo chain started; sleep 60\n"
STUB_LOOP = '#!/usr/bin/env bash\necho "loop $1 -> $2 every $3 s"; sleep 60\n'


def git(cwd: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, text=True).stdout


@pytest.fixture
def checkout(tmp_path):
    repo = tmp_path / "main"
    (repo / "scripts").mkdir(parents=True)
    shutil.copy(REPO / "scripts" / "continue_runs.sh", repo / "scripts")
    (repo / "scripts" / "archive_loop.sh").write_text(STUB_LOOP)
    (repo / "scripts" / "archive_loop.sh").chmod(0o755)
    (repo / "Makefile").write_text(STUB_MAKEFILE)
    git(repo, "init", "-q", "-b", "main")
    git(repo, "add", "-A")
    git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "stub")
    return repo


def run_script(repo: Path, clone: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(repo / "scripts" / "continue_runs.sh"), str(clone), "5"], cwd=repo,
                          capture_output=True, text=True, timeout=60)  # fmt: skip


def group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def test_starts_the_chain_and_the_loop_once_each_in_their_own_groups(checkout, tmp_path):
    clone = tmp_path / "run"
    first = run_script(checkout, clone)
    assert first.returncode == 0, first.stderr
    state = clone / "results" / "converged"
    pgids = {name: int((state / f"{name}.pgid").read_text()) for name in ("run", "archive_loop")}
    try:
        assert "run: started" in first.stdout and "archive_loop: started" in first.stdout
        assert all(group_alive(g) for g in pgids.values())
        assert os.getpgid(0) not in pgids.values()  # not in this test's group: a kill of theirs spares it
        (checkout / "new.txt").write_text("y")  # new code upstream: the running chain's clone keeps its own
        git(checkout, "add", "-A")
        git(checkout, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "upstream")
        second = run_script(checkout, clone)
        assert not (clone / "new.txt").exists()
        assert second.returncode == 0, second.stderr
        assert f"run: still running (process group {pgids['run']})" in second.stdout
        assert f"archive_loop: still running (process group {pgids['archive_loop']})" in second.stdout
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not (
            "chain started" in (state / "run.log").read_text()
            and "loop" in (state / "archive_loop.log").read_text()
        ):
            time.sleep(0.2)
        assert (state / "run.log").read_text().count("chain started") == 1
        assert (state / "archive_loop.log").read_text() == f"loop {clone} -> {checkout} every 5 s\n"
        stop(pgids["run"])  # the chain stopped (a session ended): the next call updates the clone first
        third = run_script(checkout, clone)
        assert third.returncode == 0, third.stderr
        assert (clone / "new.txt").exists() and "run: started" in third.stdout
        pgids["run"] = int((state / "run.pgid").read_text())
    finally:
        for g in pgids.values():
            stop(g)


def stop(pgid: int) -> None:
    """SIGTERM the group and wait until it has gone."""
    if group_alive(pgid):
        os.killpg(pgid, signal.SIGTERM)
    deadline = time.monotonic() + 10
    while group_alive(pgid) and time.monotonic() < deadline:
        time.sleep(0.05)


def test_a_run_clone_with_commits_of_its_own_stops_it(checkout, tmp_path):
    clone = tmp_path / "run"
    git(tmp_path, "clone", "-q", str(checkout), str(clone))
    (clone / "local.txt").write_text("x")
    git(clone, "add", "-A")
    git(clone, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "local")
    (checkout / "new.txt").write_text("y")
    git(checkout, "add", "-A")
    git(checkout, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "upstream")
    out = run_script(checkout, clone)
    assert out.returncode != 0 and "run:" not in out.stdout  # nothing started
    assert not (clone / "results" / "converged" / "run.pgid").exists()
