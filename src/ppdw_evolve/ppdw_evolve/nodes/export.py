"""``ros2 run ppdw_evolve export --db DB --out DIR [--servo maestro|ssc32]``: the best genome of each seed.

Writes ``DIR/best_seed<N>.json`` per seed (format: :mod:`ppdw_evolve.store.export`); with
``--servo`` also ``DIR/best_seed<N>.servo_<protocol>.yaml``, the bridge params file of that walker
(:mod:`ppdw_evolve.store.servo_params`); for the bottle kit's bodies also
``DIR/best_seed<N>.plan.png``, the walker's build plan (:mod:`ppdw_evolve.report.build_plan`).
``DIR`` belongs to one run (``DIR/ppdw_export.json``): another run's folder is refused (exit 2),
and each exported seed's files are replaced as a whole (:mod:`ppdw_evolve.store.export_folder`).
No ROS needed.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_sim.description.walker import load_genome_file
from ppdw_sim.experiment.config import BOTTLE_BODIES

from ppdw_evolve.report.build_plan import draw_build_plan
from ppdw_evolve.store.export import export_run
from ppdw_evolve.store.results import StoreError
from ppdw_evolve.store.servo_params import PROTOCOLS, write_servo_params


def _build_plan(path: Path, doc: dict) -> Path:
    """Draw ``<genome stem>.plan.png`` beside a bottle walker's genome file."""
    try:
        genome = load_genome_file(path)
    except ValueError as exc:
        raise StoreError(str(exc)) from None
    plan = path.with_name(f"{path.stem}.plan.png")
    draw_build_plan(
        genome.spec(), genome.config, plan, f"{path.name} (seed {doc['seed']}, {doc['fitness']:.2f} m)"
    )
    return plan


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad database or arguments)."""
    parser = argparse.ArgumentParser(prog="export", description=__doc__.splitlines()[0])
    parser.add_argument("--db", required=True, help="results database (SQLite) written by evolve")
    parser.add_argument("--out", required=True, help="output directory for best_seed<N>.json")
    parser.add_argument("--seeds", type=int, nargs="*", default=None, help="only these seeds (default: all)")
    parser.add_argument(
        "--servo", choices=PROTOCOLS, help="also write each walker's bridge params file for this controller"
    )
    args = parser.parse_args(argv)

    def walker_files(path: Path, doc: dict) -> list[Path]:
        more = [write_servo_params(path, doc, args.servo)] if args.servo else []
        if doc["body"] in BOTTLE_BODIES:
            more.append(_build_plan(path, doc))
        return more

    try:
        extras = export_run(args.db, args.out, args.seeds, walker_files, option="--out DIR")
    except StoreError as exc:
        print(f"export: {exc}", file=sys.stderr)
        return 2
    paths = list(extras)
    for path in paths:
        doc = json.loads(path.read_text())
        print(f"{path}  seed {doc['seed']} gen {doc['generation']} fitness {doc['fitness']:.3f} m")
        for extra in extras[path]:
            print(f"  {extra}")
    if not paths:
        print(f"export: {args.db} has no committed generation yet", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
