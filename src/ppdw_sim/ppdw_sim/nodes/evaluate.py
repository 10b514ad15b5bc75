"""`ros2 run ppdw_sim evaluate`: evaluate one genome without ROS and print its result."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import random_loci
from ppdw_sim.description.walker import load_genome_file
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import ENGINES, ConfigError, config_from_dict, load_config
from ppdw_sim.experiment.perturbation import Condition


def result_record(config, loci, result: dict) -> dict:
    """The `evaluate --json` object: every result key plus `loci` and `config` (the config path)."""
    return {**result, "loci": [float(x) for x in loci], "config": config.source_path or config.name}


def main(argv: list[str] | None = None) -> int:
    """CLI entry point; returns the exit status."""
    ap = argparse.ArgumentParser(prog="evaluate", description=__doc__)
    ap.add_argument("--config", help="experiment YAML (default: the genome file's config)")
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--genome", help="genome JSON file (with 'config' and 'loci')")
    src.add_argument("--random-seed", type=int, help="evaluate random loci drawn with this seed")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--gif", help="render the walk to this animated GIF")
    ap.add_argument("--png", help="render a filmstrip PNG of the walk")
    ap.add_argument("--engine", choices=ENGINES, help="physics engine (default: the config's physics.engine)")
    ap.add_argument(
        "--condition",
        help="one perturbed condition as JSON, e.g. '{\"mass_scale\": 1.1}' (a stored result's conditions[i].condition)",
    )
    args = ap.parse_args(argv)
    try:
        config = load_config(args.config) if args.config else None
        if args.genome:
            genome = load_genome_file(args.genome)
            config = config or genome.config
            loci = genome.loci
        else:
            if config is None:
                ap.error("--random-seed needs --config")
            loci = random_loci(config.body, np.random.default_rng(args.random_seed)).tolist()
        if args.engine:
            data = config.to_dict()
            data["physics"]["engine"] = args.engine
            config = config_from_dict(data)
        condition = None
        if args.condition:
            try:
                condition = Condition.from_dict(json.loads(args.condition))
            except json.JSONDecodeError as exc:
                raise ConfigError(f"--condition: not JSON: {exc}") from None
        if (args.gif or args.png) and condition is not None:
            raise ConfigError("--condition cannot be combined with --gif/--png")
        if args.gif or args.png:
            from ppdw_sim.render import render_walk

            result = render_walk(decode_for(config, loci), config, args.gif, args.png)
            result = result.to_dict()
        else:
            result = evaluate_loci(config, loci, condition)
    except (ConfigError, ValueError) as exc:
        print(f"evaluate: error: {exc}", file=sys.stderr)
        return 2
    record = result_record(config, loci, result)
    if args.json:
        print(json.dumps(record))
    else:
        for key, value in record.items():
            if key != "loci":
                print(f"{key:>26}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
