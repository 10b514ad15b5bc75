"""Benchmark the two physics engines on the same random genomes of the exp2 config (6 s episodes):
episodes/s of pybullet and MuJoCo with 1 and 2 worker processes, the ratio (issue 10's goal:
MuJoCo >= 4x), and the projected wall time of the paper-scale exp2 (1,000,000 episodes) on 2 cores.
Random genomes mostly fall within a second (what a GA's early generations are made of); a second
table runs the same genomes with the terminations relaxed so every episode lasts its 6 s (what an
evolved population costs): the per-step speed of the two engines. Workers get the parsed config
once, as the local backend's pool does.

    python bench/bench_engines.py [--episodes N] [--rounds R] [--config configs/exp2_single_actuator.yaml]

Wall-clock rates on a shared (virtual) machine drift by 10-20 % from one minute to the next, so
each worker count runs R rounds with the engines alternating and reports the median per-round
ratio and its range.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from ppdw_sim.description.genome import random_loci
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict, load_config

REPO = Path(__file__).resolve().parents[1]
PAPER_EXP2_EPISODES = 1_000_000  # 30 seeds x 200 generations x ... (issue 10: 1e6 episodes of 6 s)


def _batch(args: tuple[dict, list[list[float]]]) -> tuple[list[str | None], float]:
    """(terminations, CPU seconds this worker spent on them)."""
    config, genomes = args
    start = time.process_time()
    parsed = config_from_dict(config)  # once per batch, as LocalEvaluator's workers hold it
    ends = [evaluate_loci(parsed, loci)["terminated"] for loci in genomes]
    return ends, time.process_time() - start


def full_length(config: dict) -> dict:
    """The config with terminations that never fire in a 6 s episode of a random genome (the
    fall and stuck rules at their limits, no crawl rule): every episode runs to its end."""
    d = config_from_dict(config).to_dict()
    d["termination"].update(fall_height_ratio=1e-6, crawl_contact=False, stuck_distance_m=0.0)
    return config_from_dict(d).to_dict()


def rates(
    configs: dict[str, dict], genomes: list[list[float]], workers: int, rounds: int
) -> tuple[dict[str, list[float]], dict[str, float]]:
    """Episodes per second of each config, ``rounds`` times, in one pool of that many processes
    (started and warmed up with both engines first), and the workers' CPU ms per episode over all
    rounds. The engines alternate, and which goes first alternates by round, so a slow spell of the
    machine hits both alike; the per-round ratio is what to read, not one long run per engine."""
    parts = [genomes[i::workers] for i in range(workers)]
    out: dict[str, list[float]] = {e: [] for e in configs}
    cpu = dict.fromkeys(configs, 0.0)
    with ProcessPoolExecutor(workers) as pool:
        for c in configs.values():  # warm up (imports, first world, model templates)
            list(pool.map(_batch, [(c, p[:2]) for p in parts]))
        for r in range(rounds):
            order = list(configs) if r % 2 == 0 else list(reversed(configs))
            for e in order:
                start = time.perf_counter()
                done = list(pool.map(_batch, [(configs[e], p) for p in parts]))
                out[e].append(len(genomes) / (time.perf_counter() - start))
                cpu[e] += sum(t for _, t in done)
    return out, {e: 1e3 * t / (rounds * len(genomes)) for e, t in cpu.items()}


def table(configs: dict[str, dict], genomes: list[list[float]], rounds: int, goal: str) -> dict[int, dict]:
    """Print workers, median episodes/s per engine, the median per-round ratio (with its range) and
    the ratio of the workers' CPU time per episode."""
    print(
        f"{'workers':>7} {'pybullet ep/s':>14} {'mujoco ep/s':>12} "
        f"{'ratio (median, min-max of ' + str(rounds) + ' rounds)':>40}  CPU ms/episode (pybullet / mujoco)"
    )
    medians = {}
    for workers in (1, 2):
        r, cpu = rates(configs, genomes, workers, rounds)
        ratios = [m / p for m, p in zip(r["mujoco"], r["pybullet"], strict=True)]
        medians[workers] = {e: float(np.median(v)) for e, v in r.items()}
        print(
            f"{workers:7d} {medians[workers]['pybullet']:14.2f} {medians[workers]['mujoco']:12.2f} "
            f"{np.median(ratios):10.2f}x ({min(ratios):.2f}-{max(ratios):.2f}){goal}  "
            f"{cpu['pybullet']:.1f} / {cpu['mujoco']:.1f} = {cpu['pybullet'] / cpu['mujoco']:.2f}x"
        )
    return medians


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--episodes", type=int, default=120)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--config", default=str(REPO / "configs" / "exp2_single_actuator.yaml"))
    args = ap.parse_args()
    base = load_config(args.config)
    rng = np.random.default_rng(2026)
    genomes = [random_loci(base.body, rng).tolist() for _ in range(args.episodes)]
    configs = {}
    for engine in ("pybullet", "mujoco"):
        d = base.to_dict()
        d["physics"]["engine"] = engine
        configs[engine] = config_from_dict(d).to_dict()
    for e, c in configs.items():
        ends, _ = _batch((c, genomes))
        completed = sum(x is None for x in ends)
        print(
            f"{base.name}, {e}: {completed}/{len(ends)} random genomes complete the {base.duration_s:g} s episode"
        )
    rate = table(configs, genomes, args.rounds, " (goal >= 4x)")
    for e in configs:
        hours = PAPER_EXP2_EPISODES / rate[2][e] / 3600.0
        print(f"paper-scale exp2 ({PAPER_EXP2_EPISODES:,} episodes) on 2 cores with {e}: {hours:.1f} h")
    full = {e: full_length(c) for e, c in configs.items()}
    some = genomes[: max(4, len(genomes) // 8)]
    print(f"full-length {base.duration_s:g} s episodes ({len(some)} of the genomes, terminations relaxed):")
    table(full, some, max(3, args.rounds // 2), "")


if __name__ == "__main__":
    main()
