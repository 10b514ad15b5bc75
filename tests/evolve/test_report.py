"""The report CLI on tiny real runs (local backend): every figure file exists, every table has its rows."""

from __future__ import annotations

import json
import re
import sqlite3
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from ppdw_evolve.evolution.job import EvolveJob, JobSettings
from ppdw_evolve.nodes import report as report_cli
from ppdw_evolve.report.data import compliant_sets, load_run
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.families import decode

REPO = Path(__file__).resolve().parents[2]
FIGURES = ("fig4_fitness.png", "fig6_angles.png", "fig7_spectra.png", "fig12_energy_distance.png",
           "best_walker_filmstrip.png", "robustness.png", "convergence.png", "type_share.png")  # fmt: skip


class _Stop(Exception):
    pass


def tiny_run(
    db: Path, config: str, seeds: int = 3, generations: int = 3, population: int = 6, on_gen=None,
    concurrent_seeds: int = 0,
) -> Path:  # fmt: skip
    """A real evolution with the local backend: tiny GA, 0.4 s episodes (some random walkers survive)."""
    job = EvolveJob(
        JobSettings(
            config=str(REPO / config),
            backend="local",
            workers=1,
            db=str(db),
            seeds=seeds,
            generations=generations,
            population=population,
            duration_s=0.4,
            concurrent_seeds=concurrent_seeds,
            export_dir=str(db.parent / (db.stem + "_best")),
        ),  # fmt: skip
        on_generation=on_gen,
    )
    try:
        job.run()
    finally:
        job.close()
    return db


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("runs")
    return {
        "exp2": tiny_run(d / "exp2.sqlite", "configs/exp2_single_actuator.yaml"),
        "active": tiny_run(
            d / "active.sqlite", "configs/exp1b_active_only.yaml", seeds=2, generations=2, population=4
        ),
    }


def tables(md: str) -> dict[str, list[list[str]]]:
    """Markdown tables by the heading above them (a second table under one heading gets ' #2')."""
    out: dict[str, list[list[str]]] = {}
    heading, rows = "", None
    for line in md.splitlines() + [""]:
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
        if line.startswith("|"):
            if rows is None:
                rows = []
            if not re.fullmatch(r"\|(---\|)+", line):
                rows.append([c.strip() for c in line.strip("|").split("|")])
        elif rows is not None:
            key = heading
            n = 2
            while key in out:
                key, n = f"{heading} #{n}", n + 1
            out[key] = rows[1:]  # drop the header row
            rows = None
    return out


def test_report_from_tiny_real_run(runs, tmp_path, capsys):
    out = tmp_path / "report"
    assert (
        report_cli.main(["--db", str(runs["exp2"]), "--out", str(out), "--active-db", str(runs["active"])])
        == 0
    )
    assert str(out / "report.md") in capsys.readouterr().out
    for name in FIGURES:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert (out / "best_walker.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    assert ET.fromstring((out / "best_walker.urdf").read_text()).tag == "robot"
    md = (out / "report.md").read_text()
    for name in (*FIGURES, "best_walker.gif", "best_walker.urdf"):
        assert f"({name})" in md, name
    assert "<table>" in (out / "report.html").read_text()
    assert "- physics engine: `pybullet`" in md
    assert "## Compliant joints: do the dampers deliver c v?" in md
    # the summary: the same numbers as the tables below it, and summary.json
    summary = json.loads((out / "summary.json").read_text())
    assert md.index("## Summary: this run against the paper") < md.index("## Fig. 4")
    with ResultsStore.open_readonly(runs["exp2"]) as store:
        genomes = sum(1 for _ in store.individual_columns(("loci",)))
    assert summary["seeds"] == 3 and summary["episodes"] == genomes
    assert sum(summary["best_by_type"].values()) == summary["best_walkers"] == 3
    conv_rows = tables(md)["Convergence: time step and engine"]
    assert summary["convergence"]["converged"] == sum(r[-1] == "yes" for r in conv_rows)
    assert summary["pinned_type"] is None  # an unpinned run: the torso goal is judged, met or not
    assert summary["goals"][0]["met"] is (summary["best_by_type"]["torso"] / 3 >= 0.1)
    assert [g["met"] for g in summary["goals"]][2:] == [
        summary["convergence"]["converged"] / 3 >= 0.6,
        summary["convergence"]["other_engine_keeps"] / 3 >= 0.5,
    ]
    from ppdw_evolve.report import replication_table

    row = replication_table.run_row("report", "report/report.md", replication_table.load_summary(out))
    assert (
        row[3]
        == " / ".join(str(summary["best_by_type"][t]) for t in ("hip", "knee", "ankle", "torso")) + " of 3"
    )
    assert row[6].startswith(f"{summary['convergence']['converged']} of 3: ")

    with ResultsStore.open_readonly(runs["exp2"]) as store:
        bests = [store.best_individual(s) for s in store.seeds()]
    completed = [b for b in bests if b["result"]["terminated"] is None]
    assert completed, "the tiny run should have at least one walker that completes 0.4 s"
    t = tables(md)
    assert [r[0] for r in t["Scale (ours vs the paper's)"]][:3] == ["seeds", "generations", "population"]
    assert t["Scale (ours vs the paper's)"][0][1:] == ["3", "100"]
    # Table 6: one row per seed (3 < --top 9), completed walkers first, then the paper's 9 rows.
    t6 = t["Table 6: the best walkers, by energy efficiency"]
    assert len(t6) == 3 and {int(r[1]) for r in t6} == {0, 1, 2}
    assert [r[-1] for r in t6[: len(completed)]] == ["completed"] * len(completed)
    best = max(completed, key=lambda b: b["result"]["fitness"])
    assert f"{best['result']['distance_m']:.2f}" in [r[3] for r in t6]
    assert len(t["Table 6: the best walkers, by energy efficiency #2"]) == 9
    assert t["Table 6: the best walkers, by energy efficiency #2"][0][:2] == ["09", "13.0"]
    # Table 7: the five biped joint sets + total, counted over the completed walkers (re-decoded here).
    t7 = t["Table 7: compliant joints among those walkers"]
    assert [r[0] for r in t7] == ["torso", "upper_hip", "lower_hip", "knee", "ankle", "total"]
    specs = [decode("biped_single_actuator", b["loci"]) for b in completed]
    n_compliant = sum(len(compliant_sets(s)) for s in specs)
    assert int(t7[-1][1]) == n_compliant and t7[-1][2] == "14"
    assert [r[2] for r in t7[:-1]] == ["-", "4", "1", "7", "2"]
    # Table 8: three classes (paper 3 inferred / 5 / 6) and one detail row per compliant set.
    t8 = t["Table 8: compliant joints classified by elasticity Ce and viscosity Cv"]
    assert [r[0] for r in t8] == ["free", "suspension", "fixed", "free + suspension"]
    assert [r[4] for r in t8] == ["3 (inferred)", "5", "6", "57 %"]
    assert sum(int(r[2]) for r in t8[:3]) == n_compliant
    no_torso = sum(len(set(compliant_sets(s)) - {"torso"}) for s in specs)
    assert sum(int(r[3]) for r in t8[:3]) == no_torso  # the paper's count: no torso joint
    assert "% fixed (exact over the 201 x 201" in md
    # the energy ordering: one actuated type per single-actuator walker, so not testable by DOFs; by type instead
    assert "### Does efficiency rise with the actuated types? (measured torques first)" in md
    assert [r[0] for r in t["Table 10 and Fig. 12: single-actuator walkers by actuated joint #2"]] == [
        "ours, measured torques", "ours, 25 N m convention", "paper (Table 10)"]  # fmt: skip
    assert len(t["Table 8: compliant joints classified by elasticity Ce and viscosity Cv #2"]) == max(
        1, n_compliant
    )
    # Figs. 6-7: both walkers' hip and knee.
    t67 = t["Figs. 6 and 7: hip and knee angles and their spectra"]
    assert [(r[0], r[1]) for r in t67] == [("compliant walker", "lower_hip_l"), ("compliant walker", "knee_l"),
                                           ("active-only walker", "lower_hip_l"), ("active-only walker", "knee_l")]  # fmt: skip
    # Compliant knees: one row per completed walker whose knee set is compliant, with its own Ce and Cv.
    knees = sorted((b["seed"], compliant_sets(s)["knee"]) for b, s in zip(completed, specs, strict=True)
                   if "knee" in compliant_sets(s))  # fmt: skip
    rows = t.get("Compliant knees: passive swing (section 3.3)", [])
    assert [int(r[0]) for r in rows] == [seed for seed, _ in knees]
    for r, (_, knee) in zip(rows, knees, strict=True):
        assert float(r[2]) == pytest.approx(knee.elasticity, rel=0.06)
        assert float(r[3]) == pytest.approx(knee.viscosity, rel=0.06)
    # Share of each actuated type per generation: 3 generations, every seed's 6 genomes counted
    ts = t["Share of each actuated type per generation"]
    assert [r[:2] for r in ts] == [["0", "3"], ["1", "3"], ["2", "3"]]
    assert (out / "type_share.csv").read_text().count("\n") == 1 + 3 * 3 * 4
    classes = t["Table 8's classes over the whole population per generation"]  # every genome, then the prior
    assert [r[:2] for r in classes] == [
        ["0", "18"],
        ["1", "18"],
        ["2", "18"],
        ["random genome (decoder, exact)", "-"],
    ]
    assert all(int(r[2]) == sum(int(x) for x in r[3:6]) for r in classes[:-1])
    # Table 10: four types, seeds add up to the run's seeds; the paper's numbers beside.
    t10 = t["Table 10 and Fig. 12: single-actuator walkers by actuated joint"]
    assert [r[0] for r in t10] == ["hip", "knee", "ankle", "torso"]
    assert sum(int(r[1].split()[0]) for r in t10) == 3
    assert [r[2] for r in t10] == ["56", "3", "12", "29"]
    assert t10[0][-1] == "39.4" and t10[1][5] == "0.48 (fall)"
    # Robustness: one row per completed seed.
    rob = t["Robustness of the best walkers"]
    assert len(rob) == len(completed)
    # Convergence beside it, from the same episodes: one row per seed (a seed whose stored best did not
    # complete is a "no" row), dt/2 and other-engine kept as in the robustness table, the rule.
    conv = t["Convergence: time step and engine"]
    assert [r[0] for r in conv] == [f"seed {r[0]}" for r in rob] + [
        f"seed {b['seed']}" for b in bests if b["result"]["terminated"] is not None
    ]
    for c, r in zip(conv, rob, strict=False):
        assert abs(float(c[3].split()[0]) - float(r[2].split()[0])) <= 0.005 + 1e-9  # the re-run distance
        for cell, rcell in ((c[4], r[3]), (c[5].removesuffix(" (mujoco)"), r[10])):
            pct, kept = cell.split()[0], rcell.split()[0]
            if kept != "-":
                assert abs(float(pct.rstrip("%")) - 100 * float(kept)) <= 1.0, (cell, rcell)
        ok = [float(x.split()[0]) for x in (r[3], r[10]) if "(" not in x and x != "-"]
        rule = float(r[2].split()[0]) > 0 and len(ok) == 2 and all(0.70 <= k <= 1.43 for k in ok)
        if all(abs(k - b) > 0.006 for k in ok for b in (0.70, 1.43)):  # away from the rounding at the edges
            assert c[6] == ("yes" if rule else "no"), (c, r)
    assert all(c[6] in ("yes", "no") for c in conv) and all(c[6] == "no" for c in conv[len(rob) :])
    yes = sum(c[6] == "yes" for c in conv)
    assert f"**converged: {yes} of {len(bests)} best walkers**" in md
    every = (out / "convergence.md").read_text()  # the sweep: each walker in each engine at dt..dt/10
    assert "(convergence.md)" in md and sum(
        line.startswith("| seed ") for line in every.splitlines()
    ) == 8 * len(rob)


def test_report_on_run_in_progress_and_other_experiment(runs, tmp_path):
    def stop_after_first(record):
        if record.generation >= 1:
            raise _Stop

    db = tmp_path / "partial.sqlite"
    with pytest.raises(_Stop):
        tiny_run(
            db,
            "configs/exp2_single_actuator.yaml",
            seeds=2,
            generations=4,
            population=4,
            on_gen=stop_after_first,
            concurrent_seeds=1,  # one seed at a time: the second not started yet
        )
    run = load_run(str(db))
    assert not run.complete and run.last_generations() == {0: 2}
    out = tmp_path / "partial"
    notes = tmp_path / "notes.md"
    notes.write_text("## Our notes\n\nWritten by hand.\n")
    args = ["--db", str(db), "--out", str(out), "--no-render", "--no-robustness", "--notes", str(notes)]
    assert report_cli.main(args) == 0
    md = (out / "report.md").read_text()
    assert "in progress or stopped early" in md and "1 of 2 seeds started" in md
    assert md.index("## Our notes") < md.index("## Fig. 4")
    assert not (out / "best_walker.gif").exists() and (out / "best_walker.urdf").exists()
    # An active-only run reported on its own: no Table 10 (not a single-actuator run).
    out2 = tmp_path / "active"
    assert (
        report_cli.main(
            ["--db", str(runs["active"]), "--out", str(out2), "--no-render", "--no-convergence-sweep"]
        )
        == 0
    )
    md2 = (out2 / "report.md").read_text()
    assert "## Convergence: time step and engine" in md2 and "best walkers**" in md2
    assert not (out2 / "convergence.png").exists() and "`convergence --db DB` adds dt/4 and dt/10" in md2
    assert "Not applicable: this is a `biped_active` run" in md2
    assert not (out2 / "fig12_energy_distance.png").exists() and (out2 / "fig6_angles.png").exists()


def test_bad_databases_give_clear_errors(runs, tmp_path, capsys):
    text = tmp_path / "notes.sqlite"
    text.write_text("not a database at all\n" * 100)
    old = tmp_path / "old.sqlite"
    conn = sqlite3.connect(old)
    conn.executescript(
        "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT); INSERT INTO meta VALUES ('schema_version', '0');"
    )
    conn.commit()
    conn.close()
    foreign = tmp_path / "foreign.sqlite"
    sqlite3.connect(foreign).executescript("CREATE TABLE t (x INTEGER); INSERT INTO t VALUES (1);")
    cases = [(text, "not an SQLite database"), (old, "schema version 0"), (foreign, "not a ppdw results database"),
             (tmp_path / "missing.sqlite", "does not exist")]  # fmt: skip
    for db, message in cases:
        capsys.readouterr()
        assert report_cli.main(["--db", str(db), "--out", str(tmp_path / "r")]) == 2, db
        assert message in capsys.readouterr().err, db
    # --active-db must be an active-only run.
    assert report_cli.main(["--db", str(runs["exp2"]), "--out", str(tmp_path / "r"), "--active-db", str(runs["exp2"]),
                            "--no-render", "--no-robustness"]) == 2  # fmt: skip
    assert "must be an active-only run" in capsys.readouterr().err


def test_goals_apply_only_where_they_can_be_judged():
    from ppdw_evolve.report import goals

    base = {"best_walkers": 10, "free_suspension_share": 0.45, "pinned_type": None,
            "best_by_type": {"hip": 6, "knee": 2, "ankle": 1, "torso": 1},
            "convergence": {"walkers": 10, "converged": 5, "other_engine_keeps": 7}}  # fmt: skip
    met = [g["met"] for g in goals.goals(base)]
    assert met == [True, True, False, True]  # 10 % torso, 45 %, 50 % < 60 %, 70 %
    pinned = goals.goals(base | {"pinned_type": "torso"})
    assert pinned[0]["met"] is None  # a run that pins the torso cannot show that it emerges
    assert goals.goals(base | {"pinned_type": ""})[0]["met"] is True  # the config's unset value
    unswept = goals.goals(base | {"convergence": None, "best_by_type": None})
    assert [g["met"] for g in unswept] == [None, True, None, None]


def test_figs67_say_when_the_active_only_run_is_still_in_progress(runs, tmp_path):
    """make report-exp1_converged may run while exp1b is still evolving: Figs. 6-7 must say so."""
    import shutil
    import sqlite3

    partial = tmp_path / "active_partial.sqlite"
    shutil.copy(runs["active"], partial)
    with sqlite3.connect(partial) as conn:  # drop seed 1's last generation: the run is not complete
        for table in ("individual", "generation", "ga_state"):
            conn.execute(f"DELETE FROM {table} WHERE seed = 1 AND generation = 1")
    note = "That run is still in progress: this is its best walker so far."
    for active, expected in ((runs["active"], False), (partial, True)):
        out = tmp_path / active.stem
        argv = ["--db", str(runs["exp2"]), "--out", str(out), "--active-db", str(active), "--no-render",
                "--no-robustness"]  # fmt: skip
        assert report_cli.main(argv) == 0
        lines = (out / "report.md").read_text().splitlines()
        active_line = next(line for line in lines if line.startswith("- active-only walker: seed"))
        assert (note in active_line) is expected, active_line
