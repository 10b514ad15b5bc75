"""The result of one episode from its integrals: fitness, distance, energies, ratios (both engines).

episode.py documents every key. Pure arithmetic (no engine): the pybullet and the MuJoCo episode
call :func:`episode_result` with the same quantities, so the keys and formulas cannot drift apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.experiment.config import ExperimentConfig


@dataclass
class EpisodeResult:
    """The per-episode result keys of `evaluate --json` (SI units)."""

    fitness: float
    distance_m: float
    energy_paper_j: float | None
    efficiency_paper_j_per_m: float | None
    energy_paper_25nm_j: float | None
    efficiency_paper_25nm_j_per_m: float | None
    mechanical_energy_j: float
    cost_of_transport: float | None
    walking_cycle_s: float | None
    angular_velocity_rad_s: float | None
    actuated_joints: list[str]
    actuated_sets: list[str]
    terminated: str | None
    sim_time_s: float

    def to_dict(self) -> dict:
        """JSON-safe dict (non-finite numbers become null)."""
        out = {}
        for k, v in self.__dict__.items():
            out[k] = None if isinstance(v, float) and not math.isfinite(v) else v
        return out


def episode_result(
    spec: WalkerSpec,
    cfg: ExperimentConfig,
    com0: np.ndarray,
    com: np.ndarray,
    sim_time: float,
    work_abs: float,
    travel: float,
    n_osc: int,
    cycle: float | None,
    terminated: str | None,
) -> EpisodeResult:
    """The result keys from the start and end COG (m), the simulated time (s), the integrals
    sum |tau dq| dt (J) and sum |dq| dt (rad) over the oscillators, and the termination."""
    finite = terminated != "unstable"
    distance = float(com[0] - com0[0]) if finite else float("nan")
    fitness = cfg.termination.fitness_on_termination if terminated else distance
    mech = work_abs if finite else float("nan")
    energy_paper = eff = energy_25 = eff_25 = cot = None
    if cycle is not None and finite and sim_time > 0:
        n_cycles = sim_time / cycle
        energy_paper = 2.0 * math.pi * work_abs / n_cycles * cycle
        energy_25 = 2.0 * math.pi * cfg.energy.paper_average_torque_nm * travel / n_cycles * cycle
        per_cycle = distance / n_cycles
        eff = energy_paper / per_cycle if per_cycle > 0 else None
        eff_25 = energy_25 / per_cycle if per_cycle > 0 else None
    if finite and distance > 0 and cfg.physics.gravity_m_s2 > 0:  # no weight, no cost of transport
        cot = mech / (spec.total_mass_kg * cfg.physics.gravity_m_s2 * distance)
    ang = travel / max(1, n_osc) / sim_time if (cycle is not None and finite and sim_time > 0) else None
    return EpisodeResult(
        fitness=float(fitness),
        distance_m=distance,
        energy_paper_j=energy_paper,
        efficiency_paper_j_per_m=eff,
        energy_paper_25nm_j=energy_25,
        efficiency_paper_25nm_j_per_m=eff_25,
        mechanical_energy_j=mech,
        cost_of_transport=cot,
        walking_cycle_s=cycle,
        angular_velocity_rad_s=ang,
        actuated_joints=spec.actuated_joints,
        actuated_sets=spec.actuated_sets,
        terminated=terminated,
        sim_time_s=round(sim_time, 9),
    )
