"""The paper against each paper-budget run in one table, with issue 24's goals judged
(``docs/replication/README.md``).

Each run's row is read from the ``summary.json`` its report wrote (report/goals.py), so the table
holds no number of its own; the paper's rows come from report/paper.py. A run without a report yet
gets a row that says so. The table is written between two marker lines of the README, so the hand-
written text around it stays as it is.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from ppdw_evolve.report import goals, paper
from ppdw_evolve.report import markdown as md

START = "<!-- paper-vs-runs: start (written by `make replication-table` from each run's summary.json) -->"
END = "<!-- paper-vs-runs: end -->"

HEADERS = (
    "run", "scale (share of the paper's episodes)", "physics", "best walkers by actuated type: hip / knee / ankle / torso",
    f"torso seeds (goal >= {md.pct(goals.TORSO_SEEDS_MIN)})",
    f"free + suspension (goal >= {md.pct(goals.FREE_SUSPENSION_MIN)})",
    f"converged (goal >= {md.pct(goals.CONVERGED_MIN)})", f"other engine keeps (goal >= {md.pct(goals.TRANSFER_MIN)})",
    "best walkers' distance (m): nominal / dt/10",
)  # fmt: skip


def _scale(s: paper.Scale) -> str:
    return f"{s.seeds} x {s.generations} x {s.population} = {s.seeds * s.generations * s.population:,}"


def paper_rows() -> list[list[str]]:
    """The paper's two experiments: what it reports for each column ('not reported' where nothing)."""
    t8 = paper.TABLE8
    free_susp = (t8["free"] + t8["suspension"]) / sum(t8.values())
    types = " / ".join(str(paper.TABLE10[t]["seeds"]) for t in paper.TABLE10_TYPES)
    torso = paper.TABLE10["torso"]["seeds"] / paper.EXP2_SCALE.seeds
    t10 = ", ".join(f"{t} {paper.TABLE10[t]['distance_m']:g}" for t in paper.TABLE10_TYPES)
    t6 = [row[1] for row in paper.TABLE6]
    nr = "not reported"
    return [
        ["paper exp2 (section 4)", _scale(paper.EXP2_SCALE), "ODE, dt 0.01 s", f"{types} of 100", md.pct(torso),
         nr, nr, nr, f"Table 10, per type: {t10}"],
        ["paper exp1 (section 3)", _scale(paper.EXP1_SCALE), "ODE, dt 0.01 s", "-", "-",
         f"{md.pct(free_susp)} (Table 8, best 9)", nr, nr, f"{min(t6):g}-{max(t6):g} (Table 6, best 9 of 30)"],
    ]  # fmt: skip


def _range(values: Sequence[float | None]) -> str:
    done = [v for v in values if v is not None]
    return f"{min(done):.2f}-{max(done):.2f}" if done else "-"


def _goal(s: dict, text: str) -> str:
    g = next((g for g in s["goals"] if g["goal"] == text), None)
    if g is None or g["value"] is None:
        return "-"
    verdict = "does not apply" if g["met"] is None else "met" if g["met"] else "**not met**"
    return f"{md.pct(g['value'])} ({verdict})"


def run_row(name: str, link: str, s: dict | None, missing: str = "no report yet") -> list[str]:
    """One run's row from its summary dict; None: the run has no report yet (``missing`` says why)."""
    if s is None:
        return [f"{name}", missing, *["-"] * (len(HEADERS) - 2)]
    share = s.get("paper_share")
    gens = "/".join(map(str, s["generations_committed"]))
    scale = f"{s['seeds']} x {gens} x {s['population']} = {s['episodes']:,}" + (
        f" ({md.pct(share)})" if share else ""
    )
    by_type = s.get("best_by_type")
    types = (
        " / ".join(str(by_type[t]) for t in paper.TABLE10_TYPES) + f" of {s['best_walkers']}"
        if by_type
        else "-"
    )
    if s.get("pinned_type"):
        types += f" (pinned: {s['pinned_type']})"
    c = s.get("convergence") or {}
    distance = f"{_range(c.get('distance_m', []))} / {_range(c.get('distance_dt10_m', []))}" if c else "-"
    converged = f"{c['converged']} of {c['walkers']}: " if c else ""
    transfer = f"{c['other_engine_keeps']} of {c['walkers']}: " if c else ""
    return [f"[{name}]({link})", scale, f"{s['engine']}, dt {s['timestep_s']:g} s", types,
            _goal(s, goals.TORSO_GOAL), _goal(s, goals.FREE_SUSPENSION_GOAL),
            converged + _goal(s, goals.CONVERGED_GOAL), transfer + _goal(s, goals.TRANSFER_GOAL), distance]  # fmt: skip


def load_summary(run_dir: Path) -> dict | None:
    """A run's summary.json, None if it has none yet. Raises ValueError for a summary that does not
    parse or lacks the goals (a report older than report/goals.py)."""
    path = run_dir / "summary.json"
    if not path.exists():
        return None
    try:
        s = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not JSON ({exc})") from exc
    missing = [k for k in ("seeds", "episodes", "engine", "timestep_s", "goals") if k not in s]
    if missing:
        raise ValueError(f"{path}: no {', '.join(missing)} (regenerate its report)")
    return s


def table(replication_dir: Path, runs: Sequence[str]) -> list[str]:
    """Markdown lines: the paper's rows, then one row per run (its folder under ``replication_dir``)."""
    rows = paper_rows()
    for name in runs:
        rows.append(run_row(name, f"{name}/report.md", load_summary(replication_dir / name)))
    return [md.table(HEADERS, rows)]


def splice(text: str, lines: Sequence[str]) -> str:
    """``text`` with everything between the START and END marker lines replaced by ``lines``.
    Raises ValueError unless each marker occurs exactly once, START first."""
    all_lines = text.splitlines()
    starts = [i for i, line in enumerate(all_lines) if line.strip() == START]
    ends = [i for i, line in enumerate(all_lines) if line.strip() == END]
    if len(starts) != 1 or len(ends) != 1 or starts[0] > ends[0]:
        raise ValueError(f"expected one '{START}' line followed by one '{END}' line")
    out = [*all_lines[: starts[0] + 1], "", *lines, "", *all_lines[ends[0] :]]
    return "\n".join(out) + "\n"
