"""Robustness of evolved walkers: re-evaluate each seed's best under perturbed physics.

Perturbations (each alone, everything else as in the run's config):

* ``dt/2``: ``physics.timestep_s`` halved (same episode length, twice the steps);
* ``friction x0.8`` / ``friction x1.2``: ``physics.friction`` times 0.8 / 1.2 (0.8 / 1.2 for the paper's 1.0);
* ``stiffness x0.5`` / ``stiffness x2``: ``physics.contact_stiffness_n_m`` scaled;
* ``uphill 2deg`` / ``downhill 2deg``: ``physics.slope_rad`` = +-2 degrees (ground rising/falling along +x);
* ``other engine``: ``physics.engine`` switched (pybullet <-> mujoco), the cross-engine check of
  issue 10: a walker that walks in only one simulator exploits it. It is a column like the others
  but not part of "robust" (physics perturbations only); the report counts the walkers that keep
  at least ROBUST_MIN_KEPT of their distance across engines.

"Distance kept" is the perturbed run's forward COG displacement (m, up to the end of the episode or
the termination) divided by the nominal re-evaluation's; the variant's termination, if any, is
reported beside it. On a slope the stock fall test (COG height below 90% of its initial height)
would fire after ~0.1 h0 / tan(2 deg) ~ 1-1.5 m of downhill walking without any fall, so slope runs
measure the COG height above the inclined ground instead (same 90% ratio), with the stock test
disabled; the flat variants use :class:`~ppdw_sim.simulation.Episode` unchanged.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import math
import multiprocessing
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines import other_engine
from ppdw_sim.experiment.config import ConfigError, ExperimentConfig, config_from_dict
from ppdw_sim.lifeline import watch_parent
from ppdw_sim.simulation import Episode

log = logging.getLogger(__name__)

SLOPE_RAD = math.radians(2.0)
VARIANTS: tuple[tuple[str, str, Any], ...] = (
    ("dt/2", "timestep_s", ("scale", 0.5)),
    ("friction x0.8", "friction", ("scale", 0.8)),
    ("friction x1.2", "friction", ("scale", 1.2)),
    ("stiffness x0.5", "contact_stiffness_n_m", ("scale", 0.5)),
    ("stiffness x2", "contact_stiffness_n_m", ("scale", 2.0)),
    ("uphill 2deg", "slope_rad", ("set", SLOPE_RAD)),
    ("downhill 2deg", "slope_rad", ("set", -SLOPE_RAD)),
    ("other engine", "engine", ("other", None)),
)
"""(name, physics key, ("set", value) | ("scale", factor) | ("other", None)) of every perturbation."""
OTHER_ENGINE = "other engine"
VARIANT_NAMES = tuple(v[0] for v in VARIANTS)
ROBUST_MIN_KEPT = 0.5
"""A walker is called robust when no perturbation makes it fall or keeps less than this fraction."""


def variant_config(config: ExperimentConfig, name: str) -> dict:
    """The run's config dict with one perturbation applied (``nominal``: unchanged)."""
    d = config.to_dict()
    d.pop("source_path", None)
    for vname, key, (how, value) in VARIANTS:
        if vname == name:
            if how == "other":
                d["physics"][key] = other_engine(d["physics"][key])
            else:
                d["physics"][key] = value if how == "set" else d["physics"][key] * value
            break
    else:
        if name != "nominal":
            raise ValueError(f"unknown perturbation {name!r}; known: {list(VARIANT_NAMES)}")
    config_from_dict(d)  # validate
    return d


def nominal_fitness(result: dict) -> float | None:
    """The stored nominal episode's fitness (m): ``nominal_fitness`` in a robust-fitness run, where
    ``fitness`` is the robust one the GA selected on, else ``fitness``."""
    return result.get("nominal_fitness", result.get("fitness"))


class _Fell(Exception):
    """Raised from the frame callback to end a slope episode at a fall (t_s, forward distance m)."""

    def __init__(self, t_s: float, distance_m: float) -> None:
        super().__init__(t_s, distance_m)
        self.t_s, self.distance_m = t_s, distance_m


def evaluate_variant(config_dict: dict, loci: Sequence[float]) -> dict:
    """One episode of a walker under a config: {distance_m, fitness, terminated, sim_time_s}.

    Module-level (picklable) so a process pool can run it.
    """
    config = config_from_dict(config_dict)
    spec = decode_for(config, loci)
    slope = config.physics.slope_rad
    if slope == 0.0:
        r = Episode(spec, config).run().to_dict()
        return {k: r[k] for k in ("distance_m", "fitness", "terminated", "sim_time_s")}
    ratio = config.termination.fall_height_ratio
    d = config.to_dict()
    d["termination"]["fall_height_ratio"] = 1e-3  # the ground-relative test below replaces it
    d.pop("source_path", None)
    normal = np.array([-math.sin(slope), 0.0, math.cos(slope)])
    start: dict[str, Any] = {}

    def on_frame(t_s, world, q, dq, tau) -> None:
        com = world.com()
        if not start:
            start.update(h0=float(com @ normal), x0=float(com[0]))
        elif float(com @ normal) < ratio * start["h0"]:
            raise _Fell(t_s, float(com[0]) - start["x0"])

    try:
        r = Episode(spec, config_from_dict(d)).run(on_frame=on_frame).to_dict()
    except _Fell as fell:
        return {"distance_m": fell.distance_m, "fitness": config.termination.fitness_on_termination,
                "terminated": "fell", "sim_time_s": round(fell.t_s, 9)}  # fmt: skip
    return {k: r[k] for k in ("distance_m", "fitness", "terminated", "sim_time_s")}


@dataclass
class SeedRobustness:
    """One seed's best walker: stored result, nominal re-evaluation and every perturbation."""

    seed: int
    stored: dict
    nominal: dict
    variants: dict[str, dict] = field(default_factory=dict)

    def kept(self, name: str) -> float | None:
        """Distance kept under a perturbation (ratio to nominal); None if the nominal did not walk forward."""
        d0 = self.nominal.get("distance_m")
        d = self.variants[name].get("distance_m")
        if self.nominal.get("terminated") is not None or d0 is None or d0 <= 0 or d is None:
            return None
        return float(d) / float(d0)

    @property
    def kept_across_engines(self) -> bool | None:
        """Completes its episode in the other engine keeping >= ROBUST_MIN_KEPT of its distance."""
        if OTHER_ENGINE not in self.variants or (k := self.kept(OTHER_ENGINE)) is None:
            return None
        return self.variants[OTHER_ENGINE].get("terminated") is None and k >= ROBUST_MIN_KEPT

    @property
    def reproduced(self) -> bool:
        """True if the nominal re-evaluation gives the stored fitness (the simulator is unchanged)."""
        return self.nominal.get("fitness") == nominal_fitness(self.stored)

    @property
    def robust(self) -> bool | None:
        """No fall and >= ROBUST_MIN_KEPT under every physics perturbation (not the other engine;
        None: nominal did not walk)."""
        names = [n for n in self.variants if n != OTHER_ENGINE]
        ks = [self.kept(n) for n in names]
        if any(k is None for k in ks):
            return None
        falls = any(self.variants[n].get("terminated") for n in names)
        return not falls and min(ks) >= ROBUST_MIN_KEPT  # type: ignore[type-var]


@dataclass
class RobustnessReport:
    """Robustness of a run's best walkers; ``skipped``: seeds whose best did not complete its episode."""

    run_name: str
    rows: list[SeedRobustness]
    skipped: list[int]

    def kept_matrix(self) -> np.ndarray:
        """(seeds, perturbations) distance kept, NaN where undefined."""
        return np.array(
            [[np.nan if (k := r.kept(n)) is None else k for n in VARIANT_NAMES] for r in self.rows]
        )

    def ended_matrix(self) -> np.ndarray:
        """(seeds, perturbations) True where the perturbed episode ended early (fell / stuck / unstable)."""
        return np.array([[bool(r.variants[n].get("terminated")) for n in VARIANT_NAMES] for r in self.rows])

    def to_dict(self) -> dict:
        """JSON-safe dict."""
        return {"run": self.run_name, "skipped_seeds": self.skipped, "perturbations": list(VARIANT_NAMES),
                "seeds": [{"seed": r.seed, "stored": r.stored, "nominal": r.nominal, "reproduced": r.reproduced,
                           "variants": r.variants,
                           "kept": {n: r.kept(n) for n in VARIANT_NAMES}, "robust": r.robust,
                           "kept_across_engines": r.kept_across_engines}
                          for r in self.rows]}  # fmt: skip


def run_variants(jobs: Sequence[tuple[dict, Sequence[float]]], workers: int = 1) -> list[dict]:
    """:func:`evaluate_variant` of every (config dict, loci), in order; ``workers`` > 1: a spawn pool
    whose workers end with this process (even after a kill -9). Results do not depend on workers."""
    jobs = [(c, [float(x) for x in loci]) for c, loci in jobs]
    if workers <= 1 or len(jobs) <= 1:
        return [evaluate_variant(c, loci) for c, loci in jobs]
    ctx = multiprocessing.get_context("spawn")
    pool = cf.ProcessPoolExecutor(
        max_workers=min(workers, len(jobs)), mp_context=ctx, initializer=watch_parent, initargs=(os.getpid(),)
    )
    with pool:
        return list(pool.map(evaluate_variant, *zip(*jobs, strict=True)))


def run_robustness(
    config: ExperimentConfig, bests: Sequence[dict], run_name: str, workers: int = 1
) -> RobustnessReport:
    """Re-evaluate every seed's best (``ResultsStore.best_individual`` dicts) nominally and perturbed.

    Seeds whose stored best did not complete its episode (fell / stuck) are skipped.
    """
    names = ("nominal", *VARIANT_NAMES)
    configs = {}
    for n in names:
        try:
            configs[n] = variant_config(config, n)
        except ConfigError as exc:  # a config the other engine cannot take: that column is "-"
            if n != OTHER_ENGINE:
                raise
            log.info("robustness: no '%s' check: %s", n, exc)
    run = [n for n in names if n in configs]
    keep = [b for b in bests if b is not None and b["result"].get("terminated") is None]
    skipped = sorted(b["seed"] for b in bests if b is not None and b not in keep)
    jobs = [(configs[n], list(b["loci"])) for b in keep for n in run]
    results = run_variants(jobs, workers)
    rows = []
    for i, b in enumerate(keep):
        res = dict(zip(run, results[i * len(run) : (i + 1) * len(run)], strict=True))
        for n in names:
            res.setdefault(n, {"distance_m": None, "fitness": None, "terminated": None, "sim_time_s": None})
        nominal = res.pop("nominal")
        if nominal["fitness"] != nominal_fitness(b["result"]):
            log.warning("seed %d: nominal re-evaluation %.6f differs from the stored fitness %.6f",
                        b["seed"], nominal["fitness"], nominal_fitness(b["result"]))  # fmt: skip
        rows.append(SeedRobustness(b["seed"], b["result"], nominal, res))
    return RobustnessReport(run_name, rows, skipped)


def _cell(row: SeedRobustness, name: str) -> str:
    k, term = row.kept(name), row.variants[name].get("terminated")
    text = "-" if k is None else f"{k:.2f}"
    return f"{text} ({term})" if term else text


def markdown_table(rep: RobustnessReport) -> str:
    """The robustness table (one row per seed, one column per perturbation) as Markdown."""
    head = ["seed", "stored distance (m)", "re-run distance (m)", *VARIANT_NAMES, "min kept", "robust"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rep.rows:
        ks = [k for n in VARIANT_NAMES if (k := r.kept(n)) is not None]
        cells = [str(r.seed), f"{r.stored['distance_m']:.2f}", f"{r.nominal['distance_m']:.2f}" + ("" if r.reproduced else " (differs)"),
                 *(_cell(r, n) for n in VARIANT_NAMES),
                 f"{min(ks):.2f}" if ks else "-", {True: "yes", False: "no", None: "-"}[r.robust]]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    if not rep.rows:
        lines.append("| (no seed's best completed its episode) |" + " |" * (len(head) - 1))
    text = "\n".join(lines)
    if not all(r.reproduced for r in rep.rows):
        text += ("\n\n(differs): the nominal re-run does not reproduce the stored result, so the simulator changed "
                 "since the run (see its code version); ratios are to the re-run.")  # fmt: skip
    across = [r for r in rep.rows if r.kept_across_engines is not None]
    if across:
        n = sum(bool(r.kept_across_engines) for r in across)
        text += (f"\n\nAcross engines ({OTHER_ENGINE}): {n} of {len(across)} best walkers complete the episode "
                 f"in the other engine keeping at least {ROBUST_MIN_KEPT:.0%} of their distance.")  # fmt: skip
    if rep.skipped:
        text += f"\n\nSkipped (best walker fell or got stuck at nominal physics): seeds {rep.skipped}."
    return text
