"""The paper-budget runs' Makefile targets (issue 24: "the runs reproduce from the Makefile targets
on a fresh clone, resuming where they stopped"): each `make replicate-<run>` starts its config on
its own database, resuming it if there is one; on a clone without the database it first rebuilds it
from the committed archive (results/archive/<run>/, store/archive.py); `make archive-<run>` appends
the database to that archive. Read with `make -n` (nothing runs)."""

from __future__ import annotations

import shlex
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
RUNS = (
    "exp2_converged",
    "exp2_torso_pinned",
    "exp1_converged",
    "exp1b_active_converged",
    "exp2_no_stuck",
)


def dry_run(target: str, results: Path) -> list[str]:
    """The words of the `evolve` command `make -n target` would run, with CONVERGED=results."""
    out = subprocess.run(["make", "-n", target, f"CONVERGED={results}"], cwd=REPO, capture_output=True,
                         text=True, timeout=60, check=True).stdout  # fmt: skip
    lines = [line for line in out.splitlines() if "/evolve --ros-args" in line]
    assert len(lines) == 1, out
    return shlex.split(lines[0].split("&&")[-1])


def restore_words(run: str, results: Path) -> str:
    """The shell words that rebuild run's database from its committed archive if results lacks it."""
    return (f"{{ [ -e {results}/{run}.sqlite ] || [ ! -e results/archive/{run}/manifest.json ] || "
            f"ros_ws/install/ppdw_evolve/lib/ppdw_evolve/archive restore --dir results/archive/{run} "
            f"--db {results}/{run}.sqlite; }}")  # fmt: skip


@pytest.mark.parametrize("run", RUNS)
def test_replicate_target_restores_its_archive_then_starts_or_resumes_its_config(run, tmp_path):
    words = dry_run(f"replicate-{run}", tmp_path)
    params = dict(w.split(":=", 1) for w in words if ":=" in w)
    assert params["config"] == f"configs/replicate_{run}.yaml" and (REPO / params["config"]).is_file()
    assert params["db"] == f"{tmp_path}/{run}.sqlite" and params["backend"] == "local"
    assert params["resume"] == "true"  # resumes the database if it holds a run, else starts one
    out = subprocess.run(["make", "-n", f"replicate-{run}", f"CONVERGED={tmp_path}"], cwd=REPO,
                         capture_output=True, text=True, timeout=60, check=True).stdout  # fmt: skip
    line = " ".join(
        next(x for x in out.replace("\\\n", " ").splitlines() if "/evolve --ros-args" in x).split()
    )
    assert f"{restore_words(run, tmp_path)} && ros_ws/install/ppdw_evolve/lib/ppdw_evolve/evolve" in line


@pytest.mark.parametrize("run", RUNS)
def test_archive_target_appends_the_runs_database_to_its_committed_archive(run, tmp_path):
    out = subprocess.run(["make", "-n", f"archive-{run}", f"CONVERGED={tmp_path}"], cwd=REPO,
                         capture_output=True, text=True, timeout=60, check=True).stdout  # fmt: skip
    line = next(x for x in out.splitlines() if "/archive append" in x)
    assert line.endswith(f"/archive append --db {tmp_path}/{run}.sqlite --dir results/archive/{run}")


def test_report_targets_rebuild_each_runs_database_from_its_archive_then_read_it_into_its_docs_folder(
    tmp_path,
):
    for run in RUNS:
        out = subprocess.run(["make", "-n", f"report-{run}", f"CONVERGED={tmp_path}"], cwd=REPO,
                             capture_output=True, text=True, timeout=60, check=True).stdout  # fmt: skip
        line = " ".join(next(x for x in out.replace("\\\n", " ").splitlines() if "/report --db" in x).split())
        assert f"--db {tmp_path}/{run}.sqlite" in line and f"--out docs/replication/{run} " in line
        report = line.index("/report --db")
        assert 0 <= line.find(restore_words(run, tmp_path)) < report  # a fresh clone reports from the archive
        if run == "exp1_converged":  # Figs. 6-7's active-only walker: the exp1b run of the same budget
            assert 0 <= line.find(restore_words("exp1b_active_converged", tmp_path)) < report
            assert exp1_report_args(line, tmp_path) == [f"--db {tmp_path}/exp1_converged.sqlite"]
            (tmp_path / "exp1b_active_converged.sqlite").touch()  # restored from its archive, or run here
            assert exp1_report_args(line, tmp_path) == [
                f"--db {tmp_path}/exp1_converged.sqlite --active-db {tmp_path}/exp1b_active_converged.sqlite"
            ]


def exp1_report_args(line: str, results: Path) -> list[str]:
    """What `make report-exp1_converged`'s report command gets before --out, run by bash with the report
    executable replaced by echo: --active-db only when exp1b's database exists (before exp1b has run,
    Figs. 6-7 take the active-only walker from exp1 itself)."""
    command = line[line.index("active=") :].replace(
        "ros_ws/install/ppdw_evolve/lib/ppdw_evolve/report", "echo"
    )
    out = subprocess.run(
        ["bash", "-c", command], capture_output=True, text=True, timeout=30, check=True
    ).stdout
    assert str(results) in out, out
    return [x.split(" --out ")[0] for x in out.splitlines()]


def test_replicate_converged_runs_exp2_and_its_torso_pinned_twin_first_and_archive_converged_covers_every_run(
    tmp_path,
):
    out = subprocess.run(["make", "-n", "replicate-converged", f"CONVERGED={tmp_path}"], cwd=REPO,
                         capture_output=True, text=True, timeout=60, check=True).stdout  # fmt: skip
    order = [shlex.split(x.split("&&")[-1])[3].split(":=")[1] for x in out.replace("\\\n", " ").splitlines()
             if "/evolve --ros-args" in x]  # fmt: skip
    assert order == [f"configs/replicate_{r}.yaml" for r in
                     ("exp2_converged", "exp2_torso_pinned", "exp1_converged", "exp1b_active_converged")]  # fmt: skip
    out = subprocess.run(["make", "-n", "archive-converged", f"CONVERGED={tmp_path}"], cwd=REPO,
                         capture_output=True, text=True, timeout=60, check=True).stdout  # fmt: skip
    loop = next(x for x in out.replace("\\\n", " ").splitlines() if "archive append" in x)
    assert all(f" {r} " in loop.split(";")[0] + " " for r in RUNS)
