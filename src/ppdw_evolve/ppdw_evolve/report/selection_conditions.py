"""The report's "convergence against the conditions of selection" section (issue 24).

A run with a ``perturbations:`` block selects on the worst case over conditions drawn per generation
(the same for every genome of it), and each best walker's stored result keeps the conditions of its
generation, e.g. one episode in its own engine at dt x 0.63 and one in the other engine at dt x 0.77.
The convergence study then checks it at dt/2 in its own engine and at dt in the other
(:mod:`~ppdw_evolve.report.convergence`). Per check, this section puts side by side the drawn
``timestep_scale`` closest to the checked one (own engine: 0.5; other engine: 1.0) and whether the
check kept 70-143 % of the nominal distance. A drawn scale is **near** the check when it lies within
half the configured range's width of the checked scale (for [0.5, 1.0]: own engine below 0.75,
other engine above 0.75). Spearman's rank correlation between that distance and |ln kept| tells
whether walkers selected farther from the checked time step drift farther from their distance there.
Every number comes from stored results and the study (no re-simulation).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ppdw_sim.engines import other_engine

from ppdw_evolve.report import convergence as conv
from ppdw_evolve.report import data
from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.ordering import spearman

SCALE_KEY = "timestep_scale"
CHECKED_SCALE = {"own": conv.HALF, "other": 1.0}
"""The time-step factor each convergence check runs at: dt/2 in the own engine, dt in the other."""


def condition_side(condition: Mapping, own_engine: str) -> str:
    """'own' or 'other': which engine a stored condition ran in (no ``engine`` key: the run's own)."""
    engine = condition.get("engine", "same")
    if engine in ("same", own_engine):
        return "own"
    if engine == "other" or engine == other_engine(own_engine):
        return "other"
    raise ValueError(f"condition engine {engine!r} is neither the run's {own_engine!r} nor the other one")


def drawn_scales(result: Mapping, own_engine: str) -> dict[str, list[float]]:
    """The drawn time-step scales of a stored result's conditions, by side ({'own': [...], 'other': [...]});
    a condition without a ``timestep_scale`` ran at scale 1."""
    out: dict[str, list[float]] = {"own": [], "other": []}
    for c in result.get("conditions") or []:
        cond = c.get("condition") or {}
        out[condition_side(cond, own_engine)].append(float(cond.get(SCALE_KEY, 1.0)))
    return out


def closest(scales: Sequence[float], target: float) -> float | None:
    """The scale nearest ``target`` (None if there is none)."""
    return min(scales, key=lambda s: abs(s - target)) if scales else None


@dataclass(frozen=True)
class CheckRow:
    """One best walker: per side, the drawn scale nearest the check's and the check's outcome."""

    seed: int
    drawn: dict[str, float | None]  # side -> closest drawn scale
    kept: dict[str, float | None]  # side -> distance kept at the check (fraction of nominal)
    keeps: dict[str, bool | None]  # side -> the check passed (None: it could not run)
    ended: dict[str, str | None]  # side -> the check episode's termination (None: completed or not run)
    converged: bool | None


def rows(
    walkers: Sequence[data.Walker], results: Sequence[conv.WalkerConvergence], own_engine: str
) -> list[CheckRow]:
    """One row per walker that has a convergence study (matched by the study's name 'seed N'), by seed."""
    by_name = {wc.walker.name: wc for wc in results}
    out = []
    for w in sorted(walkers, key=lambda w: w.seed):
        wc = by_name.get(f"seed {w.seed}")
        if wc is None:
            continue
        scales = drawn_scales(w.result, own_engine)
        runs = {"own": wc.run(own_engine, conv.HALF), "other": wc.run(wc.other, 1.0)}
        out.append(CheckRow(
            seed=w.seed,
            drawn={s: closest(scales[s], CHECKED_SCALE[s]) for s in CHECKED_SCALE},
            kept={s: conv.kept(wc.nominal, runs[s]) for s in CHECKED_SCALE},
            keeps={s: conv.keeps(wc.nominal, runs[s]) for s in CHECKED_SCALE},
            ended={s: (runs[s] or {}).get("terminated") for s in CHECKED_SCALE},
            converged=wc.converged,
        ))  # fmt: skip
    return out


def is_near(drawn: float, side: str, scale_range: tuple[float, float]) -> bool:
    """The drawn scale lies within half the range's width of the side's checked scale."""
    lo, hi = scale_range
    return abs(drawn - CHECKED_SCALE[side]) < (hi - lo) / 2


def split(
    check_rows: Sequence[CheckRow], side: str, scale_range: tuple[float, float]
) -> dict[str, tuple[int, int]]:
    """{'near': (passed, n), 'far': (passed, n)} over rows with a drawn scale on ``side`` and a check that ran."""
    out = {"near": [0, 0], "far": [0, 0]}
    for r in check_rows:
        if r.drawn[side] is None or r.keeps[side] is None:
            continue
        cell = out["near" if is_near(r.drawn[side], side, scale_range) else "far"]
        cell[0] += bool(r.keeps[side])
        cell[1] += 1
    return {k: (v[0], v[1]) for k, v in out.items()}


def drift_correlation(check_rows: Sequence[CheckRow], side: str) -> tuple[float | None, int]:
    """Spearman's rho of |drawn - checked scale| against |ln kept| over rows with both (rho, n);
    a check that lost all distance or went backwards has no finite |ln kept| and is left out."""
    xs, ys = [], []
    for r in check_rows:
        k, d = r.kept[side], r.drawn[side]
        if d is not None and k is not None and k > 0:
            xs.append(abs(d - CHECKED_SCALE[side]))
            ys.append(abs(math.log(k)))
    return spearman(xs, ys), len(xs)


def table(check_rows: Sequence[CheckRow], other: str) -> str:
    """Markdown: seed, drawn own / other scale, dt/2 kept (and how it ended) and passed, the same for the
    other engine, converged."""
    head = ["seed", "drawn own-engine scale", "dt/2 kept", "dt/2 passed",
            f"drawn {other} scale", f"{other} at dt kept", f"{other} passed", "converged"]  # fmt: skip
    body = [[str(r.seed), md.fmt(r.drawn["own"], 2), conv.kept_cell(r.kept["own"], r.ended["own"]), conv.verdict(r.keeps["own"]),
             md.fmt(r.drawn["other"], 2), conv.kept_cell(r.kept["other"], r.ended["other"]), conv.verdict(r.keeps["other"]),
             conv.verdict(r.converged)] for r in check_rows]  # fmt: skip
    return md.table(head, body)


def _split_line(
    name: str, side: str, check_rows: Sequence[CheckRow], scale_range: tuple[float, float]
) -> str:
    s = split(check_rows, side, scale_range)
    rho, n = drift_correlation(check_rows, side)
    (pn, nn), (pf, nf) = s["near"], s["far"]
    rho_text = "-" if rho is None else f"{rho:+.2f}"
    return (f"- {name} (checked at scale {CHECKED_SCALE[side]:g}): passed by {pn} of {nn} walkers selected near it "
            f"and {pf} of {nf} selected far from it; Spearman rho(|drawn - checked scale|, |ln kept|) = "
            f"{rho_text} over {n}.")  # fmt: skip


def section(run: data.RunData, results: Sequence[conv.WalkerConvergence] | None) -> list[str]:
    """Markdown lines of the section ([] without perturbations drawing a time-step scale, or no study)."""
    pert = run.config.perturbations
    if pert is None or SCALE_KEY not in pert.ranges or not results:
        return []
    own = run.config.physics.engine
    scale_range = pert.ranges[SCALE_KEY]
    check_rows = rows(run.walkers, results, own)
    if not check_rows:
        return []
    other = other_engine(own)
    lo, hi = scale_range
    return [
        "### Convergence against the conditions of selection", "",
        f"Each generation drew its conditions' time-step scales from [{lo:g}, {hi:g}] x dt; the convergence "
        f"checks run at dt/2 in {own} and at dt in {other}. Per best walker, the drawn scale nearest each "
        f"checked one (near: within {(hi - lo) / 2:g} of it):", "",
        table(check_rows, other), "",
        _split_line(f"dt/2 in {own}", "own", check_rows, scale_range),
        _split_line(f"dt in {other}", "other", check_rows, scale_range), "",
    ]  # fmt: skip
