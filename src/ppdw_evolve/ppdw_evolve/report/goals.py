"""The run in a few numbers, against the paper and the replication goals (issue 24); ``summary.json``.

Every number comes from the report's own data: the run's scale, its engine and time step, how the
seeds' best walkers split by actuated type (single-actuator runs), the Table 8 classes of the best
walkers' compliant joints, and the convergence study of the best walkers (dt/2 in the run's engine,
the other engine at the run's dt, dt/10 if swept). The goals are the ones issue 24 sets for the
paper-budget replications; a goal that does not apply to the run (e.g. the torso share of a run that
pins the torso) is marked so, never counted as met.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from ppdw_evolve.report import convergence as conv
from ppdw_evolve.report import data, paper, tables
from ppdw_evolve.report import markdown as md

TORSO_SEEDS_MIN = 0.10
"""Goal: torso-actuated best walkers in at least this share of an exp2 run's seeds."""
FREE_SUSPENSION_MIN = 0.40
"""Goal: free + suspension joints at least this share of the best walkers' compliant joints."""
CONVERGED_MIN = 0.60
"""Goal: at least this share of the best walkers converged."""
TRANSFER_MIN = 0.50
"""Goal: at least this share of the best walkers keep 70-143 % of their distance in the other engine."""
TORSO_GOAL = "torso-actuated best walkers (share of seeds)"
FREE_SUSPENSION_GOAL = "free + suspension (share of the best walkers' compliant joints)"
CONVERGED_GOAL = "best walkers converged (dt/2 and the other engine keep 70-143 %)"
TRANSFER_GOAL = "best walkers that transfer (the other engine keeps 70-143 %)"
GOALS = (TORSO_GOAL, FREE_SUSPENSION_GOAL, CONVERGED_GOAL, TRANSFER_GOAL)
"""Each goal's text, as summary.json and the report name it, in the order goals() lists them."""
FINEST = conv.DT_FACTORS[-1]
"""The finest time step of the sweep (dt/10): its distance is the nearest to the walk's own."""


def summary(run: data.RunData, results: Sequence[conv.WalkerConvergence] | None) -> dict:
    """The JSON-safe summary of a run (module doc); ``results`` None: no convergence study ran."""
    ga, ph = run.config.ga, run.config.physics
    ref = data.paper_scale(run.body)
    episodes = sum(len(rows) for rows in run.generations.values()) * ga.population
    plausible = [w for w in run.walkers if w.plausible_walker]
    classes = tables.table8_counts(tables.table8_details(plausible))
    compliant = sum(classes.values())
    out: dict = {
        "run": run.info["config_name"], "body": run.body, "engine": ph.engine, "timestep_s": ph.timestep_s,
        "seeds": len(run.seeds), "generations_committed": sorted({len(r) for r in run.generations.values()}),
        "population": ga.population, "episodes": episodes,
        "paper_episodes": None if ref is None else ref.seeds * ref.generations * ref.population,
        "best_walkers": len(run.walkers), "best_walkers_completed": len(plausible),
        "compliant_classes": classes,
        "free_suspension_share": None if not compliant else (classes["free"] + classes["suspension"]) / compliant,
        "pinned_type": ga.actuated_type or None,  # the config's unset value is ""
    }  # fmt: skip
    if out["paper_episodes"]:
        out["paper_share"] = episodes / out["paper_episodes"]
    if run.body == data.SINGLE_ACTUATOR_BODY:
        out["best_by_type"] = {t: sum(w.actuated_type == t for w in run.walkers) for t in paper.TABLE10_TYPES}
    if results is not None:
        n = len(run.walkers)  # a seed whose best did not complete is not converged
        half = [conv.keeps(r.nominal, r.run(r.walker.engine, conv.HALF)) for r in results]
        other = [conv.keeps(r.nominal, r.run(r.other, 1.0)) for r in results]
        dt10 = [r.run(r.walker.engine, FINEST) for r in results]
        out["convergence"] = {
            "walkers": n, "converged": sum(r.converged is True for r in results),
            "dt_half_keeps": sum(k is True for k in half), "other_engine_keeps": sum(k is True for k in other),
            "distance_m": [r.nominal.get("distance_m") for r in results],
            "distance_dt10_m": [None if d is None else d.get("distance_m") for d in dt10],
        }  # fmt: skip
    out["goals"] = goals(out)
    return out


def goals(s: dict) -> list[dict]:
    """Each goal: its text, the measured value, and met (True / False / None: does not apply)."""
    rows = []

    def add(text: str, value: float | None, target: float, applies: bool) -> None:
        met = None if not applies or value is None else value >= target
        rows.append({"goal": text, "value": value, "target": target, "met": met})

    by_type, n = s.get("best_by_type"), s["best_walkers"]
    add(TORSO_GOAL, None if not by_type or not n else by_type["torso"] / n,
        TORSO_SEEDS_MIN, bool(by_type) and not s["pinned_type"])  # fmt: skip
    add(FREE_SUSPENSION_GOAL, s["free_suspension_share"],
        FREE_SUSPENSION_MIN, True)  # fmt: skip
    c = s.get("convergence")
    m = c["walkers"] if c else 0
    add(CONVERGED_GOAL, c["converged"] / m if m else None,
        CONVERGED_MIN, bool(c))  # fmt: skip
    add(TRANSFER_GOAL, c["other_engine_keeps"] / m if m else None,
        TRANSFER_MIN, bool(c))  # fmt: skip
    return rows


def section(s: dict) -> list[str]:
    """Markdown lines: the summary and the goals, met or not."""
    share = s.get("paper_share")
    scale = f"{s['episodes']:,} genomes evaluated" + (
        f" ({md.pct(share)} of the paper's {s['paper_episodes']:,})" if share else ""
    )
    lines = ["## Summary: this run against the paper and the replication goals", "",
             f"- scale: {s['seeds']} seeds x generations {'/'.join(map(str, s['generations_committed']))} x "
             f"{s['population']} = {scale}; engine {s['engine']}, dt {s['timestep_s']:g} s",
             f"- best walkers: {s['best_walkers']} ({s['best_walkers_completed']} completed their episode)"]  # fmt: skip
    if "best_by_type" in s:
        lines.append(
            "- best walkers by actuated type: " + ", ".join(f"{t} {k}" for t, k in s["best_by_type"].items())
        )
    c = s.get("convergence")
    if c:
        lines.append(f"- convergence: {c['converged']} of {c['walkers']} converged; dt/2 keeps 70-143 % for "
                     f"{c['dt_half_keeps']}, the other engine for {c['other_engine_keeps']}")  # fmt: skip
    head = ["goal (issue 24)", "target", "this run", "met"]
    rows = [[g["goal"], f">= {md.pct(g['target'])}", md.pct(g["value"]),
             "does not apply" if g["met"] is None else "yes" if g["met"] else "no"] for g in s["goals"]]  # fmt: skip
    return lines + ["", md.table(head, rows), "", "Machine-readable: [summary.json](summary.json).", ""]


def write(s: dict, out: Path) -> Path:
    """Write ``summary.json`` into ``out``."""
    path = out / "summary.json"
    path.write_text(json.dumps(s, indent=2) + "\n")
    return path
