"""Table 10 and Fig. 12 data (pure): the single-actuator experiment's best walkers by actuated joint."""

from __future__ import annotations

import math
from collections.abc import Sequence

from ppdw_sim.description.genome import SINGLE_ACTUATOR_CHOICES

from ppdw_evolve.report import paper
from ppdw_evolve.report.data import Walker, energy_episode_kj, finite


def single_actuator_type(w: Walker) -> str:
    """Table 9's selection (torso / hip / knee / ankle) of a single-actuator walker."""
    return SINGLE_ACTUATOR_CHOICES[int(w.spec.parameters["actuated_set"])]


def table10(walkers: Sequence[Walker]) -> dict[str, dict]:
    """Table 10 per actuated type: seed count and the best (highest-fitness) walker's numbers.

    ``distance_m`` / ``energy_kj`` are that walker's (energy: equation 2 summed over its episode);
    ``efficiency_kj_per_m`` = energy_kj / distance_m (equals efficiency_paper_j_per_m / 1000);
    ``energy_25nm_kj`` / ``efficiency_25nm_kj_per_m``: the same with the paper's assumed 25 N m torque.
    Exploits (``Walker.exploit``) are counted in ``seeds`` and ``exploits`` but never chosen as the best.
    The best is a walker whose nominal episode completed, if the type has one: a robust run's fitness is
    its worst perturbed world, so its highest-fitness walker can have fallen in the nominal episode whose
    distance and energy the row reports. ``fell``: its nominal episode ended early; ``ended``: how (the
    termination: fell / crawled / stuck / unstable), None if it completed.
    """
    out: dict[str, dict] = {}
    for t in paper.TABLE10_TYPES:
        group = [w for w in walkers if single_actuator_type(w) == t]
        row: dict = {"seeds": len(group), "walked": sum(w.plausible_walker for w in group),
                     "exploits": [w.seed for w in group if w.exploit], "seed": None,
                     "distance_m": None, "fell": None, "ended": None, "energy_kj": None, "efficiency_kj_per_m": None,
                     "energy_25nm_kj": None, "efficiency_25nm_kj_per_m": None}  # fmt: skip
        pool = [w for w in group if w.plausible_walker] or [w for w in group if not w.exploit]
        if pool:
            best = max(pool, key=lambda w: (w.fitness, finite(w.result.get("distance_m")) or -math.inf))
            d = finite(best.result.get("distance_m"))
            e = energy_episode_kj(best.result)
            e25 = energy_episode_kj(best.result, "energy_paper_25nm_j")
            row.update(seed=best.seed, distance_m=d, fell=not best.walked, energy_kj=e, energy_25nm_kj=e25,
                       ended=None if best.walked else best.status)  # fmt: skip
            if best.walked and e is not None and d is not None and d > 0:
                row["efficiency_kj_per_m"] = e / d
            if best.walked and e25 is not None and d is not None and d > 0:
                row["efficiency_25nm_kj_per_m"] = e25 / d
        out[t] = row
    return out


def fig12_points(walkers: Sequence[Walker]) -> list[dict]:
    """One point per seed's best (exploits left out): actuated type, distance (m), episode energy (kJ), completed."""
    pts = []
    for w in walkers:
        if w.exploit:
            continue
        d, e = finite(w.result.get("distance_m")), energy_episode_kj(w.result)
        if d is not None and e is not None:
            pts.append(
                {
                    "seed": w.seed,
                    "type": single_actuator_type(w),
                    "distance_m": d,
                    "energy_kj": e,
                    "walked": w.walked,
                }
            )
    return pts
