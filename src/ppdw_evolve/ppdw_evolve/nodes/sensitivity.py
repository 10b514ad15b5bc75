"""``ros2 run ppdw_evolve sensitivity --db A.sqlite [--db B.sqlite ...] --out FILE.md``: the
model-choice study's tables (random-genome completion by actuated type, best types, best
distances, Table 8 classes) from one single-actuator results database per setting. No ROS needed.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from ppdw_sim.lifeline import watch_parent

from ppdw_evolve.report.data import SINGLE_ACTUATOR_BODY, load_run
from ppdw_evolve.report.sensitivity import markdown_tables, random_completion, summarize
from ppdw_evolve.store.results import StoreError


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad database or arguments)."""
    parser = argparse.ArgumentParser(prog="sensitivity", description=__doc__.splitlines()[0])
    parser.add_argument("--db", action="append", required=True, help="one results database per setting")
    parser.add_argument("--out", required=True, help="Markdown file to write the tables to")
    parser.add_argument("--random", type=int, default=240, help="random genomes per setting (default 240)")
    parser.add_argument("--random-seed", type=int, default=7, help="seed of the random genomes (default 7)")
    parser.add_argument("--workers", type=int, default=1, help="processes for the random genomes")
    args = parser.parse_args(argv)
    if args.random < 0 or args.workers < 1:
        parser.error("--random must be >= 0 and --workers >= 1")
    try:
        runs = [load_run(db) for db in args.db]
    except StoreError as exc:
        print(f"sensitivity: {exc}", file=sys.stderr)
        return 2
    for run in runs:
        if run.body != SINGLE_ACTUATOR_BODY:
            print(
                f"sensitivity: {run.path}: body {run.body!r} is not {SINGLE_ACTUATOR_BODY}", file=sys.stderr
            )
            return 2
    summaries = [summarize(r) for r in runs]
    randoms = {}
    if args.random:
        with ProcessPoolExecutor(args.workers, initializer=watch_parent, initargs=(os.getpid(),)) as pool:
            futures = {
                r.config.name: pool.submit(random_completion, r.config, args.random, args.random_seed)
                for r in runs
            }
            randoms = {name: f.result() for name, f in futures.items()}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(markdown_tables(summaries, randoms, args.random))
    print(f"sensitivity: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
