"""Cost of the compliant-joint model: episodes/s with joint_model.CompliantJoints against the
previous model (one torque-limited velocity motor per joint, kept here only as the baseline) and
a bare stepSimulation loop, on exp2 walkers (one actuated joint set, all others compliant).

Terminations are disabled so every episode runs its full 6 s. Prints ratios measured in this one
run; target: the new model keeps >= 0.8x the previous model's episodes per second.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src" / "ppdw_sim"))

from ppdw_sim.description.families import decode  # noqa: E402
from ppdw_sim.description.genome import random_loci  # noqa: E402
from ppdw_sim.engines.pybullet import session as episode_module  # noqa: E402
from ppdw_sim.engines.pybullet.world import World  # noqa: E402
from ppdw_sim.experiment.config import config_from_dict, load_config  # noqa: E402
from ppdw_sim.simulation import Episode  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
BODY = "biped_single_actuator"
N_GENOMES = 8


class PreviousModel:
    """The model before the joint-physics issue: a velocity motor whose target never passes rest
    within a step, force limit |k q + c dq| (it lost energy near every zero crossing)."""

    def __init__(self, joints, inertia_kg_m2, dt_s: float) -> None:
        self.joints, self.dt_s = list(joints), dt_s

    def commands(self, q, dq, _motor):
        targets, limits = [], []
        for j, a, v in zip(self.joints, q, dq, strict=True):
            force = -j.elasticity * a - j.viscosity * v
            targets.append(0.0 if force * v < 0.0 else -a / self.dt_s)
            limits.append(abs(force))
        return [0.0] * len(targets), targets, limits


def _config():
    d = load_config(REPO / "configs" / "exp2_single_actuator.yaml").to_dict()
    d["termination"].update(fall_height_ratio=0.01, stuck_window_s=1e3)
    return config_from_dict(d)


def _genomes() -> list[list[float]]:
    rng = np.random.default_rng(2024)
    return [random_loci(BODY, rng).tolist() for _ in range(N_GENOMES)]


def episodes_per_s(genomes: list[list[float]], model) -> float:
    """Whole evaluations (world build included) per second with the given joint model class."""
    episode_module.CompliantJoints = model
    cfg = _config()
    t = time.perf_counter()
    for loci in genomes:
        Episode(decode(BODY, loci, cfg.total_mass_kg), cfg).run()
    return len(genomes) / (time.perf_counter() - t)


def bare_per_s(genomes: list[list[float]]) -> float:
    """The same worlds, built and stepped with no controller and no state reads."""
    cfg = _config()
    steps = int(round(cfg.duration_s / cfg.physics.timestep_s))
    t = time.perf_counter()
    for loci in genomes:
        world = World(decode(BODY, loci, cfg.total_mass_kg), cfg.physics)
        for _ in range(steps):
            world.step()
        world.close()
    return len(genomes) / (time.perf_counter() - t)


def main() -> None:
    genomes = _genomes()
    new_model = episode_module.CompliantJoints
    rates = {"new": [], "previous": [], "bare": []}
    for _ in range(2):  # interleaved, so a noisy neighbour hits both
        rates["previous"].append(episodes_per_s(genomes, PreviousModel))
        rates["new"].append(episodes_per_s(genomes, new_model))
        rates["bare"].append(bare_per_s(genomes))
    episode_module.CompliantJoints = new_model
    new, previous, bare = (max(rates[k]) for k in ("new", "previous", "bare"))
    print(f"bare loop          : {bare:6.2f} episodes/s (6 s exp2 walkers)")
    print(f"previous joint model: {previous:6.2f} episodes/s  {previous / bare:.2f}x bare")
    print(f"joint_model         : {new:6.2f} episodes/s  {new / bare:.2f}x bare")
    print(f"joint_model / previous: {new / previous:.2f}x (target >= 0.8x)")


if __name__ == "__main__":
    main()
