"""The report's robust-fitness section: nominal and robust fitness of every seed's best, side by side.

Only for runs whose config has a ``perturbations:`` block (issue 11 section 2). Every number comes
from the stored results (no re-simulation): the nominal episode's fitness, the worst case and the
mean over the generation's conditions, how many conditions the walker completed, and the kinds of
the condition it did worst in. ``fitness`` elsewhere in the report is what the GA selected on
(``ga.fitness``).

:func:`nominal_lines` adds how often that selection left the nominal episode behind: over each
seed's best genome of every generation, the share whose nominal episode (run, but not part of a
worst-case or mean fitness) ended early or went less than 70 % as far as the selected fitness;
and, because a seed's best walker is its fittest generation best (the maximum over generations of a
fitness measured in each generation's own worlds), how often the nominal episode ended among each
seed's :data:`TOP_K` fittest generation bests, among the others, and in each seed's last generation.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from ppdw_evolve.report import data
from ppdw_evolve.report import markdown as md
from ppdw_evolve.store.results import ResultsStore

NOMINAL_KEPT_MIN = 0.70
"""A generation's best 'leaves its nominal episode behind' below this fraction of its selected fitness."""
TOP_K = 5
"""How many of each seed's fittest generation bests :func:`ended_by_rank` sets apart."""

HEAD = [
    "seed", "generation", "nominal fitness (m)", "worst-case fitness (m)", "mean fitness (m)",
    "nominal distance (m)", "conditions completed", "worst condition",
]  # fmt: skip


def _worst(result: dict) -> str:
    conds = result.get("conditions") or []
    if not conds:
        return "-"
    worst = min(conds, key=lambda c: c["fitness"])
    kinds = ", ".join(f"{k} {v:.3g}" if isinstance(v, (int, float)) else f"{k} {v}"
                      for k, v in worst["condition"].items()) or "nominal"  # fmt: skip
    return f"{kinds} ({worst['terminated'] or 'completed'})"


def rows(run: data.RunData) -> list[list[str]]:
    """One row per seed's best walker, by seed."""
    out = []
    for w in sorted(run.walkers, key=lambda w: w.seed):
        r = w.result
        conds = r.get("conditions") or []
        done = sum(c.get("terminated") is None for c in conds)
        out.append([
            str(w.seed), str(w.generation), md.fmt(data.finite(r.get("nominal_fitness")), 3),
            md.fmt(data.finite(r.get("worst_case_fitness")), 3), md.fmt(data.finite(r.get("mean_fitness")), 3),
            md.fmt(data.finite(r.get("distance_m")), 3), f"{done}/{len(conds)}", _worst(r),
        ])  # fmt: skip
    return out


def section(run: data.RunData) -> list[str]:
    """Markdown lines of the section ([] for a run without perturbations)."""
    pert = run.config.perturbations
    if pert is None:
        return []
    kinds = [f"{k} [{lo:g}, {hi:g}]" for k, (lo, hi) in pert.ranges.items()]
    if pert.engines:  # the conditions cycle through these engines (not drawn)
        kinds.append(f"engine cycle [{', '.join(pert.engines)}]")
    kinds = ", ".join(kinds)
    return [
        "## Robust fitness: nominal and perturbed", "",
        f"The GA selected on **{run.config.ga.fitness}** fitness over {pert.conditions} perturbed "
        f"conditions per generation (drawn from the seed and generation, the same for every genome; "
        f"{1 + pert.conditions} episodes per genome): {kinds}. Per seed's best walker, from the stored "
        "results:", "",
        md.table(HEAD, rows(run)), "",
    ]  # fmt: skip


@dataclass(frozen=True)
class NominalGap:
    """Generation bests with a positive selected fitness, and how their nominal episode did."""

    bests: int  # generation bests with a positive selected fitness
    nominal_ended: int  # ... whose nominal episode ended early (fall, crawl, stuck, unstable)
    nominal_below: int  # ... completed, but nominal fitness < NOMINAL_KEPT_MIN x selected fitness
    median_ratio: float | None  # median nominal / selected fitness over the completed ones


@dataclass(frozen=True)
class EndedByRank:
    """(nominal episodes ended early, generation bests counted) in three groups of generation bests."""

    top: tuple[int, int]  # each seed's TOP_K fittest
    rest: tuple[int, int]  # the others
    last: tuple[int, int]  # each seed's last committed generation


def _ended(r: Mapping) -> bool:
    return r.get("terminated") is not None or data.finite(r.get("nominal_fitness")) is None


def ended_by_rank(rows: Iterable[tuple[int, int, Mapping]], top_k: int = TOP_K) -> EndedByRank:
    """Over ``(seed, generation, result)`` generation bests with a positive selected fitness: how often the
    nominal episode ended early among each seed's ``top_k`` fittest (ties: earlier generation first),
    among the rest, and in each seed's last generation (counted if that best has a positive fitness)."""
    per_seed: dict[int, list[tuple[float, int, bool]]] = {}
    last_gen: dict[int, int] = {}
    for seed, gen, r in rows:
        last_gen[seed] = max(gen, last_gen.get(seed, gen))
        f = data.finite(r.get("fitness"))
        if f is not None and f > 0:
            per_seed.setdefault(seed, []).append((f, gen, _ended(r)))
    top, rest, last = [0, 0], [0, 0], [0, 0]
    for seed, bests in per_seed.items():
        for i, (_f, gen, ended) in enumerate(sorted(bests, key=lambda b: (-b[0], b[1]))):
            group = top if i < top_k else rest
            group[0] += ended
            group[1] += 1
            if gen == last_gen[seed]:
                last[0] += ended
                last[1] += 1
    return EndedByRank(tuple(top), tuple(rest), tuple(last))


def nominal_gap(results: Iterable[Mapping]) -> NominalGap:
    """Count over stored robust results (each with ``fitness``, ``nominal_fitness``, ``terminated``, the
    nominal episode's termination); results with a selected fitness <= 0 are left out."""
    n = ended = below = 0
    ratios = []
    for r in results:
        f, nominal = data.finite(r.get("fitness")), data.finite(r.get("nominal_fitness"))
        if f is None or f <= 0:
            continue
        n += 1
        if _ended(r):
            ended += 1
            continue
        ratios.append(nominal / f)
        below += nominal < NOMINAL_KEPT_MIN * f
    return NominalGap(n, ended, below, statistics.median(ratios) if ratios else None)


def read_generation_bests(path: str) -> list[tuple[int, int, dict]]:
    """``(seed, generation, result)`` of each seed's best genome of every committed generation."""
    with ResultsStore.open_readonly(path) as store, store.read_snapshot():  # safe while a run writes
        return list(store.generation_best_results())


def read_nominal_gap(path: str) -> NominalGap:
    """:func:`nominal_gap` over each seed's best genome of every committed generation of a database."""
    return nominal_gap(r for _seed, _gen, r in read_generation_bests(path))


def _share(ended_counted: tuple[int, int]) -> str:
    ended, counted = ended_counted
    return f"{ended} of {counted} ({md.pct(ended / counted if counted else None)})"


def nominal_lines(run: data.RunData) -> list[str]:
    """The paragraph (module doc); [] for a run that selects on the nominal episode or has no perturbations."""
    if run.config.perturbations is None or run.config.ga.fitness == "nominal":
        return []
    bests = read_generation_bests(run.path)
    g = nominal_gap(r for _seed, _gen, r in bests)
    if not g.bests:
        return []
    ratio = "-" if g.median_ratio is None else f"{g.median_ratio:.2f}"
    k = ended_by_rank(bests)
    return [
        f"The nominal episode is run but is not part of the {run.config.ga.fitness} fitness. Over each seed's "
        f"best genome of every generation ({g.bests} with a positive selected fitness), it ended early in "
        f"{g.nominal_ended} ({md.pct(g.nominal_ended / g.bests)}) and went less than {md.pct(NOMINAL_KEPT_MIN)} as "
        f"far as the selected fitness in {g.nominal_below} more ({md.pct(g.nominal_below / g.bests)}); the "
        f"median nominal / selected fitness of the ones that completed: {ratio}. A seed's best walker is its "
        f"fittest generation best, measured in that generation's own worlds, which favours a genome whose worlds "
        f"suited it: the nominal episode ended early in {_share(k.top)} of each seed's {TOP_K} fittest generation "
        f"bests, in {_share(k.rest)} of the others and in {_share(k.last)} of each seed's last generation's best.",
        "",
    ]  # fmt: skip
