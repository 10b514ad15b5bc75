"""MuJoCo's speed, side by side in one run (issue 23): end to end through the installed ``evolve``
executable (exp2 config, local backend), MuJoCo against pybullet in walker-seconds simulated per wall
second; MuJoCo's episode cost per step against the ``mj_step`` calls inside the same episodes (and, as
before, against a bare ``mj_step`` loop from each walker's start pose); and
MuJoCo's scaling from 1 to 2 workers.

    python bench/bench_mujoco_speed.py [--population 150] [--generations 4] [--config configs/exp2_single_actuator.yaml]

Rates come from the database: per generation, the sum of the episodes' simulated time over the
generation's wall time (which excludes start-up: the sim processes are warmed up before the first
one). Generation 0 is random genomes (most fall within a second); the later generations are what
an evolving population costs (longer episodes). Goals: MuJoCo >= 7x pybullet; episode cost <= 1.5x
a bare mj_step loop; 2 workers within 20 % of 2x one worker.
"""

from __future__ import annotations

import argparse
import os
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

import mujoco
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines.mujoco import c_loop
from ppdw_sim.engines.mujoco.world import World
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import load_config

REPO = Path(__file__).resolve().parents[1]
EXE = REPO / "ros_ws" / "install" / "ppdw_evolve" / "lib" / "ppdw_evolve" / "evolve"


def evolve_rates(
    config: str, engine: str, workers: int, population: int, generations: int, db: Path
) -> list[tuple[float, float]]:
    """(walker-seconds per wall second, mean episode length s) of each generation of one evolve run."""
    cmd = [str(EXE), "--ros-args", "-p", f"config:={config}", "-p", f"engine:={engine}", "-p", "backend:=local",
           "-p", f"workers:={workers}", "-p", f"db:={db}", "-p", f"export_dir:={db.parent / (db.stem + '_best')}",
           "-p", "seeds:=1", "-p", f"generations:={generations}", "-p", f"population:={population}"]  # fmt: skip
    out = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=3600)
    if out.returncode != 0:
        sys.exit(f"evolve {engine}/{workers} failed:\n{out.stderr[-2000:]}")
    with sqlite3.connect(db) as con:
        walls = dict(con.execute("SELECT generation, wall_time_s FROM generation WHERE seed = 0"))
        sims = {g: (total, n) for g, total, n in con.execute(
            "SELECT generation, SUM(sim_time_s), COUNT(*) FROM individual WHERE seed = 0 GROUP BY generation")}  # fmt: skip
    return [(sims[g][0] / walls[g], sims[g][0] / sims[g][1]) for g in sorted(walls)]


def _genomes(db: Path, episodes: int) -> list[list[float]]:
    """The loci of the run's last generation (which lives longest), at most ``episodes`` of them."""
    with sqlite3.connect(db) as con:
        last = con.execute("SELECT MAX(generation) FROM generation").fetchone()[0]
        rows = con.execute(
            "SELECT loci FROM individual WHERE seed = 0 AND generation = ? ORDER BY idx", (last,)
        )
        return [[float(x) for x in r[0].strip("[]").split(",")] for r in rows][:episodes]


def step_costs(config_path: str, db: Path, episodes: int) -> tuple[float, float, float, int]:
    """MuJoCo's episodes against the mj_step calls inside them, on the same walkers:
    (episode us per step, mj_step us per step, episode time / mj_step time, steps).

    The episodes run as evolve runs them (the C loop). The mj_step time is measured on the same
    trajectories: the same episodes again through the Python loop (bit-identical to the C loop,
    tests/sim/test_mujoco_c_loop.py; checked here result by result) with every ``mj_step`` call
    timed alone (the timer's own cost, calibrated on an empty call, subtracted)."""
    config = load_config(REPO / config_path).with_overrides(engine="mujoco")
    genomes = _genomes(db, episodes)
    for g in genomes[:3]:  # warm up (templates, the C loop)
        evaluate_loci(config, g)
    t0 = time.perf_counter()
    fast = [evaluate_loci(config, g) for g in genomes]
    episode_s = time.perf_counter() - t0
    step, clock = mujoco.mj_step, time.perf_counter
    spent = [0.0, 0]

    def timed(m, d):
        t = clock()
        step(m, d)
        spent[0] += clock() - t
        spent[1] += 1

    def empty(m, d):
        t = clock()
        spent[0] += clock() - t

    spent[:] = [0.0, 0]
    for _ in range(100_000):
        empty(None, None)
    overhead_s = spent[0] / 100_000
    spent[:] = [0.0, 0]
    with mock.patch.object(c_loop, "library", lambda: None), mock.patch.object(mujoco, "mj_step", timed):
        slow = [evaluate_loci(config, g) for g in genomes]
    if slow != fast:
        sys.exit("the Python loop's results differ from the C loop's: the comparison is void")
    steps = spent[1]
    bare_s = spent[0] - steps * overhead_s
    return 1e6 * episode_s / steps, 1e6 * bare_s / steps, episode_s / bare_s, steps


def rest_step_cost(config_path: str, db: Path, episodes: int) -> float:
    """us per bare mj_step from each walker's start pose without its servo (the walker falls and
    lies still: cheaper steps than the episodes' own; docs/benchmarks.md's earlier measure)."""
    config = load_config(REPO / config_path).with_overrides(engine="mujoco")
    dt = config.physics.timestep_s
    bare_s, steps = 0.0, 0
    for g in _genomes(db, episodes):
        n = max(1, round(evaluate_loci(config, g)["sim_time_s"] / dt))
        world = World(decode_for(config, g), config.physics)
        try:
            m, d = world.model, world.data
            t0 = time.perf_counter()
            for _ in range(n):
                mujoco.mj_step(m, d)
            bare_s += time.perf_counter() - t0
        finally:
            world.close()
        steps += n
    return 1e6 * bare_s / steps


def main() -> None:
    if os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE") != "LOCALHOST":
        sys.exit("set ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (run through `make bench`)")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="configs/exp2_single_actuator.yaml")
    ap.add_argument("--population", type=int, default=150)
    ap.add_argument("--generations", type=int, default=4)
    ap.add_argument("--episodes", type=int, default=60, help="walkers for the per-step comparison")
    args = ap.parse_args()
    print(f"MuJoCo {mujoco.__version__}; chunk loop in C: {c_loop.unavailable_reason() or 'yes'}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        runs = {}
        for engine, workers in (("pybullet", 2), ("mujoco", 2), ("mujoco", 1)):
            db = Path(tmp) / f"{engine}_{workers}.sqlite"
            runs[engine, workers] = evolve_rates(
                args.config, engine, workers, args.population, args.generations, db
            )
            rates = ", ".join(f"{r:.0f} ({s:.2f} s)" for r, s in runs[engine, workers])
            print(f"{engine:8s} {workers} worker(s): walker-s per wall s (mean episode) by generation: {rates}",
                  flush=True)  # fmt: skip
        pb, mj, mj1 = ([r for r, _ in runs[k]] for k in (("pybullet", 2), ("mujoco", 2), ("mujoco", 1)))
        later = slice(1, None)
        print(f"MuJoCo / pybullet, 2 workers: random genomes (generation 0) {mj[0] / pb[0]:.2f}x; "
              f"evolving (generations 1+, median) {statistics.median(mj[later]) / statistics.median(pb[later]):.2f}x "
              "(goal >= 7x)")  # fmt: skip
        scaling = [b / a for a, b in zip(mj1, mj, strict=True)]
        print(f"MuJoCo 2 workers / 1 worker by generation: {', '.join(f'{s:.2f}x' for s in scaling)} "
              "(goal: within 20 % of 2x, >= 1.6x)")  # fmt: skip
        db1 = Path(tmp) / "mujoco_1.sqlite"
        ep, bare, ratio, steps = step_costs(args.config, db1, args.episodes)
        print(f"MuJoCo episode {ep:.1f} us/step vs its own mj_step calls {bare:.1f} us/step, same walkers "
              f"and trajectories ({steps} steps): {ratio:.2f}x (goal <= 1.5x)")  # fmt: skip
        rest = rest_step_cost(args.config, db1, args.episodes)
        print(f"  bare mj_step from the start pose without the servo (the walker falls and lies still): "
              f"{rest:.1f} us/step; the episode is {ep / rest:.2f}x that")  # fmt: skip
        evolving = statistics.median(mj[later])
        length = runs["mujoco", 2][-1][1]
        print(
            f"paper-scale exp2 (1,000,000 episodes) at the evolving rate on 2 workers: "
            f"{1e6 * length / evolving / 3600:.1f} h at this run's last mean episode ({length:.2f} s), "
            f"{1e6 * 6.0 / evolving / 3600:.1f} h if every episode ran its 6 s; at half the time step x2"
        )


if __name__ == "__main__":
    main()
