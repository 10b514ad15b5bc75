"""The paper-vs-runs table of docs/replication/README.md (report/replication_table.py): rows from
each run's summary.json, the goals' verdicts, the marker splice, and the CLI's errors."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from ppdw_evolve.nodes import replication_table as cli
from ppdw_evolve.report import goals
from ppdw_evolve.report import replication_table as rt

REPO = Path(__file__).resolve().parents[2]


def summary(**over) -> dict:
    s = {"run": "r", "body": "biped_single_actuator", "engine": "mujoco", "timestep_s": 0.005, "seeds": 30,
         "generations_committed": [100], "population": 100, "episodes": 300000, "paper_episodes": 1000000,
         "paper_share": 0.3, "best_walkers": 30, "best_walkers_completed": 28, "free_suspension_share": 0.25,
         "pinned_type": None, "best_by_type": {"hip": 20, "knee": 2, "ankle": 5, "torso": 3},
         "convergence": {"walkers": 30, "converged": 15, "dt_half_keeps": 25, "other_engine_keeps": 16,
                         "distance_m": [1.5, None, 4.25], "distance_dt10_m": [1.25, 3.0, None]}}  # fmt: skip
    s |= over
    s["goals"] = goals.goals(s)
    return s


def test_paper_rows_come_from_the_papers_tables():
    exp2, exp1 = rt.paper_rows()
    assert (
        exp2[1] == "100 x 100 x 100 = 1,000,000"
        and exp2[3] == "56 / 3 / 12 / 29 of 100"
        and exp2[4] == "29 %"
    )
    assert exp1[1] == "30 x 200 x 200 = 1,200,000" and exp1[5].startswith("57 %")  # (3 + 5) of 14
    assert exp1[-1].startswith("7-13 ")
    assert all(len(r) == len(rt.HEADERS) for r in (exp2, exp1))


def test_a_runs_row_has_its_numbers_and_the_goals_verdicts():
    row = rt.run_row("exp2_converged", "exp2_converged/report.md", summary())
    assert row[0] == "[exp2_converged](exp2_converged/report.md)"
    assert row[1] == "30 x 100 x 100 = 300,000 (30 %)" and row[2] == "mujoco, dt 0.005 s"
    assert row[3] == "20 / 2 / 5 / 3 of 30"
    assert row[4] == "10 % (met)"  # 3 of 30 torso: exactly the goal
    assert row[5] == "25 % (**not met**)"
    assert row[6] == "15 of 30: 50 % (**not met**)" and row[7] == "16 of 30: 53 % (met)"
    assert row[8] == "1.50-4.25 / 1.25-3.00"  # the walkers that completed only


def test_pinned_unswept_and_missing_runs_say_so():
    pinned = rt.run_row("p", "p/report.md", summary(pinned_type="torso", best_by_type={
        "hip": 0, "knee": 0, "ankle": 0, "torso": 10}, best_walkers=10))  # fmt: skip
    assert pinned[3].endswith("(pinned: torso)") and pinned[4] == "100 % (does not apply)"
    unswept = rt.run_row("u", "u/report.md", summary(convergence=None, best_by_type=None, body="biped"))
    assert unswept[3] == unswept[4] == unswept[6] == unswept[7] == unswept[8] == "-"
    missing = rt.run_row("exp1_converged", "x", None)
    assert missing[:2] == ["exp1_converged", "no report yet"] and len(missing) == len(rt.HEADERS)


def test_splice_keeps_the_text_around_and_is_idempotent():
    text = f"# Title\n\nbefore\n{rt.START}\nold table\n{rt.END}\nafter\n"
    once = rt.splice(text, ["| new |"])
    assert once.startswith("# Title\n\nbefore\n") and once.endswith(f"{rt.END}\nafter\n")
    assert "old table" not in once and "| new |" in once
    assert rt.splice(once, ["| new |"]) == once
    for bad in ("no markers\n", f"{rt.END}\n{rt.START}\n", f"{rt.START}\n{rt.START}\n{rt.END}\n"):
        with pytest.raises(ValueError, match="expected one"):
            rt.splice(bad, [])


def test_cli_writes_the_table_and_refuses_a_bad_summary_losing_nothing(tmp_path, capsys):
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{rt.START}\n{rt.END}\n")
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "summary.json").write_text(json.dumps(summary()))
    assert cli.main(["--readme", str(readme), "--runs", "a", "b"]) == 0
    lines = readme.read_text().splitlines()
    rows = [line for line in lines if line.startswith("| ")][1:]  # after the header
    assert [r.split(" | ")[0] for r in rows] == [
        "| paper exp2 (section 4)",
        "| paper exp1 (section 3)",
        "| [a](a/report.md)",
        "| b",
    ]
    before = readme.read_text()
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "summary.json").write_text("{not json")
    assert cli.main(["--readme", str(readme), "--runs", "a", "b"]) == 2
    assert "not JSON" in capsys.readouterr().err and readme.read_text() == before
    (tmp_path / "b" / "summary.json").write_text(json.dumps({"seeds": 1}))
    assert cli.main(["--readme", str(readme), "--runs", "b"]) == 2
    assert "regenerate its report" in capsys.readouterr().err and readme.read_text() == before
    assert cli.main(["--readme", str(tmp_path / "nope.md"), "--runs", "a"]) == 2


def test_the_committed_table_is_the_one_the_summaries_give():
    readme = REPO / "docs" / "replication" / "README.md"
    runs = subprocess.run(["make", "-s", "table-runs"], cwd=REPO, capture_output=True, text=True, timeout=60,
                          check=True).stdout.split()  # fmt: skip
    assert {"exp2_converged", "exp2_torso_pinned", "exp1_converged", "exp1b_active_converged"} <= set(runs)
    text = readme.read_text()
    assert rt.splice(text, rt.table(readme.parent, runs)) == text, "run `make replication-table`"
