"""Benchmark the episode loop: control steps/s and episodes/s, 1 vs 2 processes, vs a bare loop.

The bare loop loads the same URDF into the same world and only calls stepSimulation (no
controller, no state reads). Terminations are disabled so every episode runs its full length.
Prints ratios measured in this one run; targets: loop >= 0.8x bare, 2 processes >= 1.7x one.
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src" / "ppdw_sim"))

from ppdw_sim.description.families import decode  # noqa: E402
from ppdw_sim.description.genome import random_loci  # noqa: E402
from ppdw_sim.engines.pybullet.world import World  # noqa: E402
from ppdw_sim.experiment.config import config_from_dict, load_config  # noqa: E402
from ppdw_sim.simulation import Episode  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
N_GENOMES = 8


def _config():
    d = load_config(REPO / "configs" / "exp1_biped.yaml").to_dict()
    d["termination"].update(fall_height_ratio=0.01, stuck_window_s=1e3)
    return config_from_dict(d)


def _genomes() -> list[list[float]]:
    rng = np.random.default_rng(2024)
    return [random_loci("biped", rng).tolist() for _ in range(N_GENOMES)]


def bare(loci: list[float]) -> float:
    """Seconds for the bare loop over one episode's steps (world built outside the timing)."""
    cfg = _config()
    spec = decode("biped", loci)
    world = World(spec, cfg.physics)
    steps = int(round(cfg.duration_s / cfg.physics.timestep_s))
    t = time.perf_counter()
    for _ in range(steps):
        world.step()
    elapsed = time.perf_counter() - t
    world.close()
    return elapsed


def ours(loci: list[float]) -> float:
    """Seconds for our episode's step loop (world build excluded to compare the loops alone)."""
    cfg = _config()
    episode = Episode(decode("biped", loci), cfg)
    t0 = time.perf_counter()
    marks: list[float] = []
    episode.run(on_frame=lambda t_s, *a: marks.append(time.perf_counter()), frame_every=10_000)
    return time.perf_counter() - (marks[0] if marks else t0)


def full_episode(loci: list[float]) -> float:
    """Wall seconds of a whole evaluation (world build included)."""
    t = time.perf_counter()
    Episode(decode("biped", loci), _config()).run()
    return time.perf_counter() - t


def main() -> None:
    genomes = _genomes()
    steps = int(round(_config().duration_s / _config().physics.timestep_s))
    t_bare = sum(bare(g) for g in genomes)
    t_ours = sum(ours(g) for g in genomes)
    print(f"bare loop     : {steps * N_GENOMES / t_bare:9.0f} steps/s")
    print(
        f"episode loop  : {steps * N_GENOMES / t_ours:9.0f} steps/s  ratio to bare {t_bare / t_ours:.2f}x (target >= 0.8x)"
    )
    t = time.perf_counter()
    for g in genomes:
        full_episode(g)
    one = N_GENOMES / (time.perf_counter() - t)
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(full_episode, genomes[:2]))  # warm up both workers
        t = time.perf_counter()
        list(pool.map(full_episode, genomes * 2))
        two = 2 * N_GENOMES / (time.perf_counter() - t)
    print(f"episodes/s 1 process : {one:6.2f}  ({one * steps:.0f} control steps/s)")
    print(f"episodes/s 2 processes: {two:6.2f}  scaling {two / one:.2f}x (target >= 1.7x)")


if __name__ == "__main__":
    main()
