"""The evaluation entry points every backend calls: config + loci -> result dict
(:func:`evaluate_loci`), and a batch of them per call (:func:`evaluate_batch`).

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

from collections.abc import Callable, Iterable, Sequence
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


class BatchItemError(ValueError):
    """An item of :func:`evaluate_batch` failed; ``index`` is its position in the batch."""

    def __init__(self, index: int, error: BaseException) -> None:
        super().__init__(f"item {index}: {error!r}")
        self.index = index
        self.error = error

    def __reduce__(self):  # picklable across processes with its index and cause
        return (BatchItemError, (self.index, self.error))


def evaluate_one(
    fn: Callable[..., dict] | None, config: Any, loci: Sequence[float], condition: Any = None
) -> dict:
    """One batch item: ``condition`` None is the nominal world, a Condition (or its dict) that world,
    a list of them the robust result over them (:func:`evaluate_robust`)."""
    fn = fn or evaluate_loci
    if condition is None:
        return fn(config, loci)
    if isinstance(condition, (list, tuple)):
        return evaluate_robust(config, loci, condition, fn=fn)
    return fn(config, loci, condition=condition)


def evaluate_batch(
    items: Iterable[tuple[Any, Sequence[float], Any]], fn: Callable[..., dict] | None = None
) -> list[dict]:
    """Results of (config, loci, condition) items, in order (condition as :func:`evaluate_one` takes it).

    The batched entry point the backends send populations to (one call per task instead of one per
    genome) and the contract another engine's batch (e.g. a GPU engine stepping a population at
    once) implements: the same result dicts as one :func:`evaluate_loci` call per item, bit for
    bit, whatever the batch's size, order or process. Configs given as dicts are parsed once per
    batch. Raises :class:`BatchItemError` (naming the item) at the first failing item.
    """
    parsed: dict[int, tuple[dict, ExperimentConfig]] = {}  # id -> (the dict, kept alive; parsed)
    out = []
    for i, (config, loci, condition) in enumerate(items):
        try:
            if isinstance(config, dict):
                if id(config) not in parsed:
                    parsed[id(config)] = (config, config_from_dict(config))
                config = parsed[id(config)][1]
            out.append(evaluate_one(fn, config, loci, condition))
        except Exception as exc:
            raise BatchItemError(i, exc) from exc
    return out
