"""The paper-budget runs' Makefile targets (issue 24: "the runs reproduce from the Makefile targets
on a fresh clone, resuming where they stopped"): each `make replicate-<run>` starts its config on
its own database, and resumes once that database exists. Read with `make -n` (nothing runs)."""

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


@pytest.mark.parametrize("run", RUNS)
def test_replicate_target_starts_its_config_and_resumes_once_its_database_exists(run, tmp_path):
    words = dry_run(f"replicate-{run}", tmp_path)
    params = dict(w.split(":=", 1) for w in words if ":=" in w)
    assert params["config"] == f"configs/replicate_{run}.yaml" and (REPO / params["config"]).is_file()
    assert params["db"] == f"{tmp_path}/{run}.sqlite" and params["backend"] == "local"
    assert "resume" not in params  # a fresh clone: a new run
    (tmp_path / f"{run}.sqlite").write_bytes(b"")
    assert (
        dict(w.split(":=", 1) for w in dry_run(f"replicate-{run}", tmp_path) if ":=" in w)["resume"] == "true"
    )


def test_report_targets_read_each_runs_database_into_its_docs_folder(tmp_path):
    for run in RUNS:
        out = subprocess.run(["make", "-n", f"report-{run}", f"CONVERGED={tmp_path}"], cwd=REPO,
                             capture_output=True, text=True, timeout=60, check=True).stdout  # fmt: skip
        line = " ".join(next(x for x in out.replace("\\\n", " ").splitlines() if "/report --db" in x).split())
        assert f"--db {tmp_path}/{run}.sqlite" in line and f"--out docs/replication/{run} " in line
        if run == "exp1_converged":  # Figs. 6-7's active-only walker: the exp1b run of the same budget
            assert f"--active-db {tmp_path}/exp1b_active_converged.sqlite" in line
