"""Tables 6-8 of a run (pure): the best walkers ranked as Table 6, the walkers Tables 7 and 8 count,
their compliant joint sets by Table 8 class, and that class share for a random compliant joint.

Joint sets are counted once per contralateral pair, as the paper's tables do (report/data.py).
"""

from __future__ import annotations

from collections.abc import Sequence

from ppdw_sim.description.genome import Gene, gene_table

from ppdw_evolve.report.data import CLASSES, Walker, classify_compliance, finite, paper_types


def ranked(walkers: Sequence[Walker]) -> list[Walker]:
    """Walkers ordered as Table 6: completed plausible episodes by efficiency (lower first, none last),
    then exploits, then the rest by fitness."""

    def key(w: Walker) -> tuple:
        eff = finite(w.result.get("efficiency_paper_j_per_m"))
        group = 0 if w.plausible_walker else (1 if w.walked else 2)
        return (group, eff is None, eff if eff is not None else 0.0, -w.fitness, w.seed)

    return sorted(walkers, key=key)


def table6_rows(walkers: Sequence[Walker], top: int) -> list[dict]:
    """Table 6 rows: the ``top`` best walkers (one per seed) in the order of :func:`ranked`."""
    rows = []
    for w in ranked(walkers)[:top]:
        r = w.result
        rows.append(
            {
                "seed": w.seed,
                "generation": w.generation,
                "distance_m": finite(r.get("distance_m")),
                "cycle_s": finite(r.get("walking_cycle_s")),
                "angular_velocity_rad_s": finite(r.get("angular_velocity_rad_s")),
                "efficiency_j_per_m": finite(r.get("efficiency_paper_j_per_m")),
                "efficiency_25nm_j_per_m": finite(r.get("efficiency_paper_25nm_j_per_m")),
                "cost_of_transport": finite(r.get("cost_of_transport")),
                "actuated_sets": list(w.spec.actuated_sets),
                "actuated_dofs": len(paper_types(w.spec.actuated_sets)),
                "terminated": r.get("terminated"),
                "status": w.status,
            }
        )
    return rows


def table_walkers(walkers: Sequence[Walker], top: int) -> list[Walker]:
    """The walkers Tables 7 and 8 count: Table 6's walkers that completed their episode (no exploits)."""
    return [w for w in ranked(walkers)[:top] if w.plausible_walker]


def table7_counts(walkers: Sequence[Walker], sets: Sequence[str]) -> dict[str, int]:
    """Table 7: per joint set, how many of the walkers have it compliant."""
    return {s: sum(1 for w in walkers if s in w.compliant_sets) for s in sets}


def table8_details(walkers: Sequence[Walker]) -> list[dict]:
    """Every compliant joint set of the walkers with its Ce, Cv and Table 8 class."""
    out = []
    for w in walkers:
        for s, c in w.compliant_sets.items():
            cls = classify_compliance(c.elasticity, c.viscosity)
            out.append(
                {"seed": w.seed, "set": s, "elasticity": c.elasticity, "viscosity": c.viscosity, "class": cls}
            )
    return out


def table8_counts(details: Sequence[dict], without: Sequence[str] = ()) -> dict[str, int]:
    """Table 8: number of compliant joint sets in each class (sets named in ``without`` not counted;
    the paper's Table 8 has no torso joint, so ``without=("torso",)`` is its count)."""
    return {c: sum(1 for d in details if d["class"] == c and d.get("set") not in without) for c in CLASSES}


def random_class_shares(body: str = "biped") -> dict[str, float]:
    """Table 8 class shares of a compliant joint set whose elasticity and viscosity loci are uniform on the
    grid (what a random genome's compliant joint is): exact over the 201 x 201 locus pairs, decoded by the
    family's own genes (its first ``*.elasticity`` / ``*.viscosity`` pair)."""
    table = gene_table(body)
    ce = next((g for g in table if g.name.endswith(".elasticity")), None)
    cv = next((g for g in table if g.name.endswith(".viscosity")), None)
    if ce is None or cv is None:
        raise ValueError(f"body {body!r} has no compliant joint genes")
    grid = [k / 100.0 for k in range(-100, 101)]
    counts = dict.fromkeys(CLASSES, 0)
    for e in _decoded(ce, grid):
        for v in _decoded(cv, grid):
            counts[classify_compliance(e, v)] += 1
    n = len(grid) ** 2
    return {c: counts[c] / n for c in CLASSES}


def _decoded(gene: Gene, grid: Sequence[float]) -> list[float]:
    return [float(gene.decode(g)) for g in grid]
