"""Picklable fakes shared by the GA / store / evaluator / export tests (this module holds no tests).

``fake_eval`` stands in for ``ppdw_sim.evaluate.evaluate_loci``: deterministic, distinct genomes get
distinct fitness, and it takes a genome-dependent few milliseconds so a pool finishes out of order.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

N_LOCI = 6


@dataclass(frozen=True)
class FakeGAConfig:
    """Duck-typed ``GAConfig``."""

    seeds: int = 2
    generations: int = 4
    population: int = 8
    crossover_rate: float = 0.1
    mutation_rate: float = 0.1


@dataclass(frozen=True)
class FakeConfig:
    """Duck-typed ``ExperimentConfig`` (name, body, duration_s, source_path, ga, to_dict)."""

    name: str = "fake"
    body: str = "biped"
    duration_s: float = 2.0
    source_path: str = "configs/fake.yaml"
    ga: FakeGAConfig = field(default_factory=FakeGAConfig)

    def to_dict(self) -> dict:
        """JSON-safe dict of the whole config."""
        return asdict(self)

    def with_ga(self, **kw) -> FakeConfig:
        """A copy with some GA fields replaced."""
        return replace(self, ga=replace(self.ga, **kw))


def fake_eval(config, loci) -> dict:
    """Deterministic result dict: fitness = -sum((x - 0.3)^2) plus a tiny locus-order term (m)."""
    x = np.asarray(loci, dtype=np.float64)
    fitness = -float(np.sum((x - 0.3) ** 2)) + 1e-3 * float(np.dot(x, np.arange(1, x.size + 1)))
    return {
        "fitness": fitness,
        "distance_m": fitness,
        "energy_paper_j": float(np.sum(np.abs(x))),
        "efficiency_paper_j_per_m": float(np.sum(np.abs(x))) / (abs(fitness) + 1e-9),
        "mechanical_energy_j": float(np.sum(x**2)),
        "cost_of_transport": 0.5,
        "walking_cycle_s": 1.0 + float(x[0]),
        "angular_velocity_rad_s": 2.0,
        "actuated_joints": ["hip_left", "hip_right"],
        "terminated": "fell" if fitness < -3.0 else None,
        "sim_time_s": float(config.duration_s),
    }


def jittery_eval(config, loci) -> dict:
    """``fake_eval`` after a genome-dependent 0-4 ms sleep (results complete out of order)."""
    time.sleep(0.002 * (1.0 + float(loci[0])))
    return fake_eval(config, loci)


def slow_eval(config, loci) -> dict:
    """``fake_eval`` after 20 ms (for the kill -9 test)."""
    time.sleep(0.02)
    return fake_eval(config, loci)


def sleepy_eval(config, loci) -> dict:
    """``fake_eval`` after sleeping ``loci[0]`` seconds if it is positive (batches that overlap)."""
    time.sleep(max(0.0, float(loci[0])))
    return fake_eval(config, loci)


def failing_eval(config, loci) -> dict:
    """``fake_eval`` but raises for genomes whose first locus is 0.5."""
    if loci[0] == 0.5:
        raise RuntimeError(f"simulated failure for first locus {loci[0]}")
    return fake_eval(config, loci)


def slow_failing_eval(config, loci) -> dict:
    """``failing_eval``, but a failing genome whose second locus is 0.5 fails only after 0.5 s."""
    if loci[0] == 0.5 and loci[1] == 0.5:
        time.sleep(0.5)
    return failing_eval(config, loci)


def no_fitness_eval(config, loci) -> dict:
    """A broken evaluation function: its result has no fitness."""
    return {"distance_m": 0.0}
