"""Robust fitness (issue 11 section 2): its cost, and whether worst-case evolution keeps more distance.

1. Cost: wall time per genome of a nominal and a robust evaluation (1 + conditions episodes) of the
   same random genomes, and their ratio, measured in this run.
2. Comparison: a short evolution of the config with ``ga.fitness: nominal`` (the conditions are
   recorded but the GA selects on the nominal episode) and one with ``worst_case``; then every
   seed's best walker of each run is evaluated under held-out conditions (drawn from seed
   HELD_OUT_SEED + seed, not seen in evolution) and the distances are printed side by side.

    python bench/bench_robust.py [--config configs/ppdw_biped_robust.yaml] [--seeds 2]
        [--generations 5] [--population 12] [--held-out 16] [--workers 2] [--out results/bench_robust]
        [--cost-genomes 10] [--cost-only]

The defaults keep `make bench` to a few minutes; docs/benchmarks.md's comparison ran
``--seeds 3 --generations 10 --population 20`` (~40 min on the shared 2-core machine). Each run
replaces the dbs this bench wrote in --out.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.genome import random_loci
from ppdw_sim.evaluate import evaluate_loci, evaluate_robust
from ppdw_sim.experiment.config import config_from_dict, load_config
from ppdw_sim.experiment.perturbation import Perturbations, draw_conditions

REPO = Path(__file__).resolve().parents[1]
HELD_OUT_SEED = 10_000


def cost(config, n: int) -> None:
    """Seconds per genome, nominal vs robust, over n random genomes (one process)."""
    rng = np.random.default_rng(0)
    genomes = [random_loci(config.body, rng).tolist() for _ in range(n)]
    conditions = draw_conditions(config.perturbations, 0, 0)
    evaluate_loci(config, genomes[0])  # warm up
    t0 = time.perf_counter()
    sim_nominal = sum(evaluate_loci(config, g)["sim_time_s"] for g in genomes)
    t1 = time.perf_counter()
    robust_results = [evaluate_robust(config, g, conditions) for g in genomes]
    t2 = time.perf_counter()
    sim_robust = sum(r["sim_time_s"] + sum(c["sim_time_s"] for c in r["conditions"]) for r in robust_results)
    nominal, robust = (t1 - t0) / n, (t2 - t1) / n
    print(f"cost: {1 + len(conditions)} episodes per genome; nominal {nominal * 1e3:.0f} ms/genome, "
          f"robust {robust * 1e3:.0f} ms/genome, wall ratio {robust / nominal:.2f}; simulated time "
          f"ratio {sim_robust / sim_nominal:.2f} (episodes end at different times)")  # fmt: skip


def evolve(config, db: Path, seeds: list[int], workers: int) -> dict[int, dict]:
    """Run the evolution into a fresh db (an old one of this bench is replaced); each seed's best."""
    for old in (db, db.with_name(db.name + "-wal"), db.with_name(db.name + "-shm")):
        old.unlink(missing_ok=True)
    with ResultsStore.create(db, config) as store:
        with LocalEvaluator(config, workers=workers) as ev:
            return run_evolution(config, ev, store, seeds, progress=lambda p: None).best


def held_out(config, loci: list[float], seed: int, n: int) -> list[dict]:
    """The walker under n held-out conditions (the config's ranges, seed HELD_OUT_SEED + seed)."""
    spec = Perturbations(n, config.perturbations.ranges)
    return [evaluate_loci(config, loci, condition=c) for c in draw_conditions(spec, HELD_OUT_SEED + seed, 0)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--config", default=str(REPO / "configs/ppdw_biped_robust.yaml"))
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--generations", type=int, default=5)
    ap.add_argument("--population", type=int, default=12)
    ap.add_argument("--held-out", type=int, default=16)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cost-genomes", type=int, default=10)
    ap.add_argument("--out", default=str(REPO / "results/bench_robust"))
    ap.add_argument("--cost-only", action="store_true", help="measure the cost only (no evolution)")
    args = ap.parse_args()
    base = load_config(args.config).with_overrides(generations=args.generations, population=args.population)
    cost(base, args.cost_genomes)
    if args.cost_only:
        return
    out = Path(args.out)
    seeds = list(range(args.seeds))
    rows = {}
    for mode in ("nominal", "worst_case"):
        d = base.to_dict()
        d["ga"]["fitness"] = mode
        d["name"] = f"{base.name}_{mode}"
        config = config_from_dict(d)
        t0 = time.perf_counter()
        best = evolve(config, out / f"{mode}.sqlite", seeds, args.workers)
        print(f"{mode}: evolved {args.seeds} seeds x {args.generations} x {args.population} "
              f"in {time.perf_counter() - t0:.0f} s")  # fmt: skip
        for s in seeds:
            b = best[s]
            tests = held_out(config, b["loci"], s, args.held_out)
            dist = [r["distance_m"] if r["distance_m"] is not None else math.nan for r in tests]
            done = sum(r["terminated"] is None for r in tests)
            rows[(mode, s)] = (b["result"]["nominal_fitness"], b["result"]["worst_case_fitness"],
                               float(np.mean(dist)), float(np.min(dist)), done)  # fmt: skip
    print(f"\nheld-out: {args.held_out} conditions per walker (seed {HELD_OUT_SEED} + seed)")
    print("| evolved with | seed | nominal fitness m | worst-case fitness m (evolution's conditions) "
          "| held-out mean distance m | held-out min distance m | held-out episodes completed |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for (mode, s), (nom, worst, mean, low, done) in rows.items():
        print(f"| {mode} | {s} | {nom:.3f} | {worst:.3f} | {mean:.3f} | {low:.3f} | {done}/{args.held_out} |")
    for mode in ("nominal", "worst_case"):
        r = [v for (m, _), v in rows.items() if m == mode]
        print(f"{mode}: mean over seeds: nominal {np.mean([x[0] for x in r]):.3f} m, held-out mean distance "
              f"{np.mean([x[2] for x in r]):.3f} m, completed {sum(x[4] for x in r)}/{len(r) * args.held_out}")  # fmt: skip


if __name__ == "__main__":
    main()
