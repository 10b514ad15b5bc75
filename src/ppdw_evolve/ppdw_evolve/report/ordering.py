"""Energy orderings (pure): is "fewer actuated types cost less per metre" true of the measured torques?

Table 6's efficiency at the paper's "average torque 25 Nm" adds one 25 N m term per actuated joint,
so more actuated types cost more by construction. The primary test is therefore the Spearman rank
correlation between a walker's actuated types and its efficiency from the *measured* torques
(equation 3, ``efficiency_paper_j_per_m``); the 25 N m convention is shown beside it. For the
single-actuator experiment (one type each) the ordering is of the types: our types' best walkers
ranked by efficiency against the paper's Table 10.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ppdw_evolve.report import markdown as md
from ppdw_evolve.report import paper

MEASURED = ("efficiency_j_per_m", "measured torques")
AT_25NM = ("efficiency_25nm_j_per_m", "25 N m convention")


def ranks(x: Sequence[float]) -> np.ndarray:
    """Ranks 1..n with ties given their average rank."""
    a = np.asarray(x, dtype=float)
    order = np.argsort(a, kind="stable")
    r = np.empty(a.size)
    r[order] = np.arange(1, a.size + 1)
    for v in np.unique(a):
        tie = a == v
        r[tie] = r[tie].mean()
    return r


def spearman(x: Sequence[float], y: Sequence[float]) -> float | None:
    """Spearman's rank correlation (Pearson's on average ranks); None for n < 3 or a constant series."""
    if len(x) != len(y):
        raise ValueError(f"spearman: {len(x)} x values for {len(y)} y values")
    if len(x) < 3:
        return None
    rx, ry = ranks(x), ranks(y)
    if np.ptp(rx) == 0 or np.ptp(ry) == 0:
        return None
    return float(np.corrcoef(rx, ry)[0, 1])


def embodiment_ordering(rows: Sequence[dict]) -> dict:
    """Over Table 6 rows (:func:`~ppdw_evolve.report.tables.table6_rows`) that completed (no exploits) with both efficiencies: per efficiency kind, the
    Spearman correlation with the actuated DOFs and the median efficiency (J/m) per DOF count."""
    pool = [r for r in rows if r.get("status") == "completed"]
    pool = [r for r in pool if all(_finite(r.get(k)) for k, _ in (MEASURED, AT_25NM))]
    dofs = [int(r["actuated_dofs"]) for r in pool]
    out: dict = {"n": len(pool), "dofs": sorted(set(dofs))}
    for key, _ in (MEASURED, AT_25NM):
        eff = [float(r[key]) for r in pool]
        medians = {
            d: float(np.median([e for e, k in zip(eff, dofs, strict=True) if k == d])) for d in set(dofs)
        }
        out[key] = {"rho": spearman(dofs, eff), "median_by_dofs": dict(sorted(medians.items()))}
    return out


def _finite(x: object) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(float(x))


def _rho(x: float | None) -> str:
    return "undefined" if x is None else f"{x:+.2f}"


def embodiment_lines(rows: Sequence[dict]) -> list[str]:
    """Markdown for the Table 6 ordering test: measured torques first, 25 N m beside."""
    o = embodiment_ordering(rows)
    head = ["### Does efficiency rise with the actuated types? (measured torques first)", ""]
    if o["n"] < 3 or len(o["dofs"]) < 2:
        return head + [f"Not testable here: {o['n']} completed best walkers with {len(o['dofs'])} distinct "
                       "actuated-type count(s) (needs at least 3 walkers and 2 counts).", ""]  # fmt: skip
    table = []
    for key, label in (MEASURED, AT_25NM):
        med = o[key]["median_by_dofs"]
        table.append([label, _rho(o[key]["rho"]), "; ".join(f"{d}: {md.fmt(v, 0)}" for d, v in med.items())])
    return head + [
        f"Spearman rank correlation between the actuated DOFs (the paper's types) and equation 3's efficiency "
        f"over the {o['n']} seeds' best walkers that completed their episode (exploits excluded); positive: fewer actuated types, fewer J/m. The primary "
        "test uses the measured torques; the 25 N m convention adds one 25 N m term per actuated joint, so it "
        "favours fewer actuated types by construction.", "",
        md.table(["efficiency from", "Spearman rho", "median J/m by actuated DOFs"], table), "",
    ]  # fmt: skip


def type_ordering(t10: dict[str, dict]) -> dict:
    """Actuated types ranked by their best walker's efficiency (kJ/m, lowest first): ours measured, ours
    at 25 N m and the paper's, and each of ours' Spearman with the paper's over the types both have."""
    ref = {t: paper.TABLE10[t]["efficiency_kj_per_m"] for t in paper.TABLE10_TYPES}
    out: dict = {"paper": sorted((t for t in ref if ref[t] is not None), key=lambda t: ref[t])}
    for key, name in (("efficiency_kj_per_m", "measured"), ("efficiency_25nm_kj_per_m", "25nm")):
        ours = {t: r[key] for t, r in t10.items() if r.get(key) is not None}
        both = [t for t in paper.TABLE10_TYPES if t in ours and ref[t] is not None]
        out[name] = sorted(ours, key=lambda t: ours[t])
        out[f"{name}_rho"] = spearman([ours[t] for t in both], [ref[t] for t in both])
        out[f"{name}_n"] = len(both)
    return out


def type_ordering_lines(t10: dict[str, dict]) -> list[str]:
    """Markdown: the types' efficiency ordering, ours (measured, then 25 N m) beside the paper's."""
    o = type_ordering(t10)
    rows = [
        [
            "ours, measured torques",
            " < ".join(o["measured"]) or "-",
            _rho(o["measured_rho"]),
            o["measured_n"],
        ],
        ["ours, 25 N m convention", " < ".join(o["25nm"]) or "-", _rho(o["25nm_rho"]), o["25nm_n"]],
        ["paper (Table 10)", " < ".join(o["paper"]), "", ""],
    ]
    return [
        "Types ordered by their best walker's efficiency (kJ/m, most efficient first). The primary comparison "
        "uses the measured torques; Spearman rho with the paper's order over the types both have (knee has no "
        "paper efficiency: its walker fell).", "",
        md.table(["ordering", "most to least efficient", "Spearman rho with the paper", "types compared"], rows), "",
    ]  # fmt: skip
