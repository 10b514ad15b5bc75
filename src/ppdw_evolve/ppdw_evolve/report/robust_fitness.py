"""The report's robust-fitness section: nominal and robust fitness of every seed's best, side by side.

Only for runs whose config has a ``perturbations:`` block (issue 11 section 2). Every number comes
from the stored results (no re-simulation): the nominal episode's fitness, the worst case and the
mean over the generation's conditions, how many conditions the walker completed, and the kinds of
the condition it did worst in. ``fitness`` elsewhere in the report is what the GA selected on
(``ga.fitness``).
"""

from __future__ import annotations

from ppdw_evolve.report import data
from ppdw_evolve.report import markdown as md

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
