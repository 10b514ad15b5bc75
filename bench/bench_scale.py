"""Benchmark the scale-out of the evolve job (issue 12) and project the paper-scale runs:

1. per-task overhead of the Dask backend (embedded LocalCluster, 2 workers) next to the local
   process pool, with empty tasks and with real demo episodes;
2. the gain of ``concurrent_seeds`` (every seed's generation in flight) over one seed at a time,
   2 workers, short generations (4 seeds x 3 generations x 6 genomes of the demo walker);
3. CPU per episode of the exp1 and exp2 configs with each physics engine (random genomes, one
   process) and the projected wall time of the paper's runs (exp1 1.2 M episodes, exp2 1 M) on 2,
   64 and 512 cores: episodes x (CPU per episode + Dask overhead per task) / usable cores, where
   usable cores = min(cores, genomes in flight) (population with one seed at a time, seeds x
   population with all seeds in flight); the Dask overhead is load-normalised (the Dask / pool
   time ratio on the same real episodes, minus 1, times the CPU of one episode), and the task rate
   the scheduler must sustain at 512 cores is printed beside the empty-task rate measured here.
   Generation barriers (the slowest genome of a generation) and the longer episodes of evolved
   walkers (random genomes fall early) are not in the projection.

    python bench/bench_scale.py [--episodes N]

Times are wall clock on a machine that may be shared: the ratios within one run are what to read.
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from ppdw_evolve.evaluation.backends import DaskEvaluator, LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.genome import genome_length, random_loci
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict, load_config

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from scale_tasks import empty_eval  # noqa: E402

PAPER = {
    "exp1": ("configs/exp1_biped.yaml", 1_200_000),
    "exp2": ("configs/exp2_single_actuator.yaml", 1_000_000),
}
CORES = (2, 64, 512)


def per_task_s(evaluator, genomes: np.ndarray, repeats: int = 2) -> float:
    """Best wall time per genome of ``evaluator.evaluate`` over ``repeats`` runs (s)."""
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        evaluator.evaluate(genomes)
        best = min(best, (time.perf_counter() - start) / len(genomes))
    return best


def overheads(demo, n_empty: int, n_real: int) -> dict:
    """Per-task wall time (s) of local pool and Dask, 2 workers, empty and real tasks."""
    rng = np.random.default_rng(12)
    empty = np.zeros((n_empty, genome_length(demo.body)))
    real = np.array([random_loci(demo.body, rng) for _ in range(n_real)])
    start = time.process_time()
    for row in real:
        evaluate_loci(demo, row.tolist())
    direct = (time.process_time() - start) / n_real
    out = {"direct_cpu_s": direct}
    for name, make in (("local", LocalEvaluator), ("dask", DaskEvaluator)):
        with make(demo, empty_eval, workers=2) as ev:
            ev.warm_up()
            out[f"{name}_empty_s"] = per_task_s(ev, empty)
        with make(demo, None, workers=2) as ev:
            ev.warm_up()
            ev.evaluate(real[:4])  # first-use imports on the workers
            out[f"{name}_real_s"] = per_task_s(ev, real, repeats=1)
    return out


def concurrent_gain(demo) -> dict:
    """Wall time of 4 seeds x 3 generations x 6 genomes, one seed at a time vs all in flight."""
    config = demo.with_overrides(seeds=4, generations=3, population=6)
    out = {}
    for backend, make in (("local", LocalEvaluator), ("dask", DaskEvaluator)):
        with make(config, None, workers=2) as ev, tempfile.TemporaryDirectory() as tmp:
            ev.warm_up()
            for concurrent in (1, 0):
                with ResultsStore.create(Path(tmp) / f"{concurrent}.sqlite", config) as store:
                    start = time.perf_counter()
                    run_evolution(
                        config, ev, store, range(4), progress=lambda p: None, concurrent_seeds=concurrent
                    )
                    out[backend, concurrent] = time.perf_counter() - start
    return out


def episode_cpu_s(path: str, engine: str, n: int) -> float:
    """CPU seconds per episode of random genomes of a config with ``engine`` (one process)."""
    d = load_config(REPO / path).to_dict()
    d["physics"]["engine"] = engine
    config = config_from_dict(d)
    rng = np.random.default_rng(2026)
    genomes = [random_loci(config.body, rng).tolist() for _ in range(n)]
    evaluate_loci(config, genomes[0])  # first-use imports and templates
    start = time.process_time()
    for g in genomes:
        evaluate_loci(config, g)
    return (time.process_time() - start) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=24, help="random genomes per config and engine")
    ap.add_argument("--projection-only", type=float, metavar="DASK_OVERHEAD_MS",
                    help="skip sections 1-2; project with this Dask overhead per task (from an earlier run)")  # fmt: skip
    args = ap.parse_args()
    if args.projection_only is not None:
        projection(args.projection_only / 1e3, args.episodes, None)
        return
    logging.getLogger("distributed").setLevel(logging.ERROR)
    demo = load_config(REPO / "configs" / "demo.yaml")
    o = overheads(demo, n_empty=400, n_real=40)
    print("1. per-task wall time, 2 workers (s per genome; real = random demo genomes)")
    print(f"   in-process CPU per demo episode: {o['direct_cpu_s'] * 1e3:.1f} ms")
    for b in ("local", "dask"):
        over = 2 * o[f"{b}_real_s"] - o["direct_cpu_s"]
        print(f"   {b:5s} empty {o[f'{b}_empty_s'] * 1e3:6.2f} ms ({1 / o[f'{b}_empty_s']:7.0f} tasks/s)   "
              f"real {o[f'{b}_real_s'] * 1e3:6.1f} ms -> overhead per episode x2 workers - CPU = {over * 1e3:+.1f} ms")  # fmt: skip
    g = concurrent_gain(demo)
    print("2. concurrent seeds, 2 workers, 4 seeds x 3 generations x 6 genomes (wall s)")
    for b in ("local", "dask"):
        print(f"   {b:5s} one seed at a time {g[b, 1]:6.2f} s   all seeds in flight {g[b, 0]:6.2f} s   "
              f"gain {g[b, 1] / g[b, 0]:.2f}x")  # fmt: skip
    # Dask's extra cost per task, load-normalised: the Dask/pool time ratio on the same real episodes
    # (both inflated alike when other jobs share the cores) times the CPU of one episode.
    dask_over = max(0.0, o["dask_real_s"] / o["local_real_s"] - 1.0) * o["direct_cpu_s"]
    projection(dask_over, args.episodes, 2 / o["dask_empty_s"])


def projection(dask_over_s: float, n: int, empty_rate: float | None) -> None:
    """Section 3: CPU per episode per config and engine, and the projected paper-scale wall time."""
    print(f"3. projected wall time at paper scale (h), one seed at a time / all seeds in flight: "
          f"episodes x (CPU per episode + {dask_over_s * 1e3:.1f} ms Dask overhead) / min(cores, in flight)")  # fmt: skip
    print(
        f"   {'experiment':10s} {'engine':8s} {'CPU/ep':>7s} "
        + " ".join(f"{c:>4d} cores seq/all" for c in CORES)
    )
    for name, (path, episodes) in PAPER.items():
        cfg = load_config(REPO / path)
        for engine in ("pybullet", "mujoco"):
            cpu = episode_cpu_s(path, engine, n)
            cells = []
            for cores in CORES:
                hours = [episodes * (cpu + dask_over_s) / min(cores, f) / 3600
                         for f in (cfg.ga.population, cfg.ga.population * cfg.ga.seeds)]  # fmt: skip
                cells.append(f"{hours[0]:8.2f}/{hours[1]:<7.2f}")
            print(f"   {name:10s} {engine:8s} {cpu * 1e3:5.0f}ms " + " ".join(cells))
            need = episodes / (episodes * (cpu + dask_over_s) / min(512, cfg.ga.population * cfg.ga.seeds))
            rate = f"; measured here with 2 workers: {empty_rate:.0f} empty tasks/s" if empty_rate else ""
            print(f"   {'':10s} {'':8s} 512 cores need the scheduler to hand out {need:.0f} tasks/s{rate}")


if __name__ == "__main__":
    main()
