"""Cost per episode of candidate converged-physics settings (issue 22, docs/model.md "Converged
physics"): CPU ms per episode of the same random genomes, nominal (the terminations as configured:
what a GA's early generations cost) and full length (terminations relaxed: what an evolved,
walking population costs), for each config given, in its own engine and optionally in the other.

    python bench/bench_converged_cost.py CONFIG [CONFIG ...] [--episodes N] [--other-engine]

One process, CPU time (time.process_time), so a shared machine's load distorts it less than
wall time; episodes of each config run back to back on the same genomes.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from ppdw_sim.description.genome import random_loci
from ppdw_sim.engines import other_engine
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict, load_config


def full_length(config: dict) -> dict:
    """The config with terminations that never fire: every episode runs to its end."""
    d = config_from_dict(config).to_dict()
    d["termination"].update(fall_height_ratio=1e-6, crawl_contact=False, stuck_distance_m=0.0)
    return config_from_dict(d).to_dict()


def cpu_ms(config: dict, genomes: list[list[float]]) -> tuple[float, float]:
    """(CPU ms per episode, mean simulated seconds per episode) of these genomes under config."""
    parsed = config_from_dict(config)
    evaluate_loci(parsed, genomes[0])  # warm up (imports, model templates)
    start = time.process_time()
    sims = [float(evaluate_loci(parsed, g)["sim_time_s"]) for g in genomes]
    return 1e3 * (time.process_time() - start) / len(genomes), float(np.mean(sims))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("configs", nargs="+")
    ap.add_argument("--episodes", type=int, default=12)
    ap.add_argument("--other-engine", action="store_true")
    args = ap.parse_args()
    print(
        "| config | engine | dt (s) | ground C (N s/m) | ms/episode (terminations on, mean sim s) | ms/episode full length |"
    )
    print("|---|---|---|---|---|---|")
    for path in args.configs:
        base = load_config(path)
        rng = np.random.default_rng(2026)
        genomes = [random_loci(base.body, rng).tolist() for _ in range(args.episodes)]
        engines = [base.physics.engine] + ([other_engine(base.physics.engine)] if args.other_engine else [])
        for engine in engines:
            d = base.to_dict()
            d.pop("perturbations", None)
            d["ga"]["fitness"] = "nominal"
            d["physics"]["engine"] = engine
            on, sim = cpu_ms(config_from_dict(d).to_dict(), genomes)
            full, _ = cpu_ms(full_length(d), genomes)
            p = base.physics
            print(
                f"| {base.name} | {engine} | {p.timestep_s:g} | {p.contact_damping_n_s_m:g} | "
                f"{on:.0f} ({sim:.2f} s) | {full:.0f} |"
            )


if __name__ == "__main__":
    main()
