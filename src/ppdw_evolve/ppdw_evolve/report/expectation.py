"""What to expect when you build it: an exported kit gait checked in the worlds it must survive.

For one walker (config + loci) at its config's own episode length, without the config's robust-fitness
perturbations: the nominal episode, dt/2, the other engine, and the floor's friction x0.8 and x1.2
(robustness.VARIANTS' configs). The gait **passes** (issue 22, point 5) when

- the nominal episode completes and walks at least :data:`MIN_SPEED_M_S` (2 cm/s: 0.2 m in 10 s);
- dt/2 and the other engine complete, go forward and keep KEPT_MIN..KEPT_MAX (70-143 %) of it
  (the convergence rule, report/convergence.py);
- friction x0.8 and x1.2 complete and keep at least KEPT_MIN of it.

:func:`judge` is the rule on plain numbers; :func:`expect` runs the episodes (a process pool).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ppdw_sim.experiment.config import ExperimentConfig, config_from_dict

from ppdw_evolve.report.convergence import KEPT_MAX, KEPT_MIN, keeps, kept
from ppdw_evolve.report.robustness import OTHER_ENGINE, run_variants, variant_config

MIN_SPEED_M_S = 0.02
"""The slowest nominal walk a kit gait may have (m/s)."""
CHECKS = ("nominal", "dt/2", OTHER_ENGINE, "friction x0.8", "friction x1.2")
"""The episodes of the table, in its order."""
CONVERGENCE_CHECKS = ("dt/2", OTHER_ENGINE)
"""Checks that must keep KEPT_MIN..KEPT_MAX (the others: at least KEPT_MIN)."""


@dataclass(frozen=True)
class Check:
    """One row of the table."""

    name: str
    engine: str
    timestep_s: float
    friction: float
    distance_m: float | None
    sim_time_s: float | None
    terminated: str | None
    kept: float | None  # distance / the nominal distance (None: no forward nominal walk)
    passed: bool

    @property
    def speed_m_s(self) -> float | None:
        """Mean forward speed (m/s)."""
        if self.distance_m is None or not self.sim_time_s:
            return None
        return self.distance_m / self.sim_time_s


def judge(name: str, result: dict, nominal: dict) -> tuple[float | None, bool]:
    """(kept, passed) of one check's result dict (distance_m, terminated, sim_time_s) against the nominal."""
    k = kept(nominal, result)  # None unless the nominal completed going forward
    walks = k is not None or (name == "nominal" and kept(nominal, nominal) is not None)
    speed_ok = (
        walks
        and bool(nominal.get("sim_time_s"))
        and nominal["distance_m"] / nominal["sim_time_s"] >= MIN_SPEED_M_S
    )
    if name == "nominal":
        return k, speed_ok
    if name in CONVERGENCE_CHECKS:
        return k, speed_ok and bool(keeps(nominal, result))
    return k, speed_ok and k is not None and result.get("terminated") is None and k >= KEPT_MIN


def check_configs(config: ExperimentConfig) -> dict[str, dict]:
    """Each check's config dict: the config without perturbations (the worlds are the checks)."""
    base = config.to_dict()
    base.pop("perturbations", None)
    base["ga"].pop("fitness", None)
    nominal = config_from_dict(base)
    return {name: variant_config(nominal, name) for name in CHECKS}


def expect_many(
    walkers: Sequence[tuple[ExperimentConfig, Sequence[float]]], workers: int = 1
) -> list[list[Check]]:
    """The table of each walker (same order); every episode of all walkers in one pool."""
    configs = [check_configs(c) for c, _ in walkers]
    jobs = [
        (cfgs[n], [float(x) for x in loci])
        for cfgs, (_, loci) in zip(configs, walkers, strict=True)
        for n in CHECKS
    ]
    results = run_variants(jobs, workers)
    tables = []
    for i, cfgs in enumerate(configs):
        res = dict(zip(CHECKS, results[i * len(CHECKS) : (i + 1) * len(CHECKS)], strict=True))
        rows = []
        for name in CHECKS:
            kept, ok = judge(name, res[name], res["nominal"])
            p = cfgs[name]["physics"]
            rows.append(Check(name, p["engine"], p["timestep_s"], p["friction"], res[name]["distance_m"],
                              res[name]["sim_time_s"], res[name]["terminated"], kept, ok))  # fmt: skip
        tables.append(rows)
    return tables


def expect(config: ExperimentConfig, loci: Sequence[float], workers: int = 1) -> list[Check]:
    """The table of one walker."""
    return expect_many([(config, loci)], workers)[0]


def passes(table: Sequence[Check]) -> bool:
    """Every check passed."""
    return all(c.passed for c in table)


def score(table: Sequence[Check]) -> float:
    """How close a failing table comes (for picking the best candidate): the worst check's margin."""
    nominal = table[0]
    if nominal.kept is None:
        return -1.0
    margins = [min((c.kept or 0.0) / KEPT_MIN, KEPT_MAX / max(c.kept or 1e-9, 1e-9)) if c.name in CONVERGENCE_CHECKS
               else (c.kept or 0.0) / KEPT_MIN for c in table[1:]]  # fmt: skip
    speed = (nominal.speed_m_s or 0.0) / MIN_SPEED_M_S
    return min([speed, *margins])


def markdown(table: Sequence[Check]) -> str:
    """The table as Markdown, with a verdict line."""
    rows = ["| check | engine | dt (s) | friction | distance (m) | speed (cm/s) | completed | kept | ok |",
            "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for c in table:
        dist = "-" if c.distance_m is None else f"{c.distance_m:+.3f}"
        speed = "-" if c.speed_m_s is None else f"{100 * c.speed_m_s:.1f}"
        kept = "-" if c.kept is None else f"{c.kept:.0%}"
        done = "yes" if c.terminated is None else f"no ({c.terminated})"
        rows.append(f"| {c.name} | {c.engine} | {c.timestep_s:g} | {c.friction:g} | {dist} | {speed} | {done} | {kept} | "
                    f"{'yes' if c.passed else 'NO'} |")  # fmt: skip
    verdict = (
        f"passes: walks >= {100 * MIN_SPEED_M_S:g} cm/s, keeps {KEPT_MIN:.0%}-{KEPT_MAX:.0%} at dt/2 and in the other "
        f"engine, >= {KEPT_MIN:.0%} at friction x0.8 and x1.2, completing each run"
        if passes(table)
        else "does NOT pass every check (see the rows marked NO)"
    )
    return "\n".join(rows) + "\n\n" + verdict + "\n"
