"""The one evaluation entry point every backend calls: config + loci -> result dict.

Robust fitness (config ``perturbations:``, ``ga.fitness``): :func:`evaluate_robust` runs the nominal
episode and one episode per condition of the generation; the result is the nominal result dict
(every key as :func:`evaluate_loci` gives it) with

* ``fitness``: what the GA selects on, ``ga.fitness`` of the conditions' fitnesses (nominal: the
  nominal fitness; worst_case: their minimum; mean: their mean), in m;
* ``nominal_fitness``, ``worst_case_fitness``, ``mean_fitness`` (m) side by side;
* ``conditions``: per condition ``{"condition": Condition.to_dict(), "fitness", "distance_m",
  "terminated", "sim_time_s"}`` in draw order.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from ppdw_sim.description.families import decode_for
from ppdw_sim.experiment.config import ExperimentConfig, config_from_dict
from ppdw_sim.experiment.perturbation import Condition, aggregate
from ppdw_sim.simulation import Episode

CONDITION_KEYS = ("fitness", "distance_m", "terminated", "sim_time_s")
"""Result keys kept per condition in a robust result."""


def evaluate_loci(
    config: ExperimentConfig | dict, loci: Sequence[float], condition: Condition | dict | None = None
) -> dict:
    """Decode and simulate one genome (under ``condition``, default nominal); the JSON-safe result
    dict (see episode.EpisodeResult).

    Deterministic: the same config, loci and condition give a bit-identical result in any process.
    Raises ValueError for invalid loci or condition.
    """
    if isinstance(config, dict):
        config = config_from_dict(config)
    if condition is None:
        spec = decode_for(config, loci)
        return Episode(spec, config).run().to_dict()
    if isinstance(condition, dict):
        condition = Condition.from_dict(condition)
    perturbed = condition.apply(config)
    dt = perturbed.physics.timestep_s
    spec = decode_for(perturbed, loci)
    return Episode(spec, perturbed, condition.latency_steps(dt), condition.push(dt)).run().to_dict()


def robust_result(mode: str, nominal: dict, per_condition: Sequence[dict], conditions: Sequence[Any]) -> dict:
    """The robust result dict (module docstring) from the nominal and per-condition results."""
    fits = [float(r["fitness"]) for r in per_condition]
    out = dict(nominal)
    out["nominal_fitness"] = float(nominal["fitness"])
    out["worst_case_fitness"] = aggregate("worst_case", nominal["fitness"], fits)
    out["mean_fitness"] = aggregate("mean", nominal["fitness"], fits)
    out["fitness"] = aggregate(mode, nominal["fitness"], fits)
    out["conditions"] = [
        {"condition": _as_dict(c), **{k: r.get(k) for k in CONDITION_KEYS}}
        for c, r in zip(conditions, per_condition, strict=True)
    ]
    return out


def _as_dict(condition: Condition | dict) -> dict:
    return condition.to_dict() if isinstance(condition, Condition) else dict(condition)


def evaluate_robust(
    config: Any,
    loci: Sequence[float],
    conditions: Sequence[Condition | dict],
    fn: Callable[..., dict] | None = None,
) -> dict:
    """``fn(config, loci)`` and ``fn(config, loci, condition=c)`` for each condition (default
    :func:`evaluate_loci`), combined by :func:`robust_result` with the config's ``ga.fitness``."""
    fn = fn or evaluate_loci
    if isinstance(config, dict):
        config = config_from_dict(config)
    nominal = fn(config, loci)
    per = [fn(config, loci, condition=c) for c in conditions]
    return robust_result(getattr(config.ga, "fitness", "nominal"), nominal, per, conditions)
