"""`make stuck-window-<run>`: would another stuck window have ended the genomes selection favoured?

Re-runs the nominal episode of each seed's fittest genomes (optionally of one actuated type) at the
given generations with ``termination.stuck_window_s`` replaced, from the run's database (safe while
it writes) or its committed archive; prints ppdw_evolve.report.stuck_window's lines.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
from pathlib import Path

from ppdw_evolve.report.data import ReportError
from ppdw_evolve.report.stuck_window import lines, rejudge
from ppdw_evolve.report.type_share import TYPES
from ppdw_evolve.store.archive import database_or_restored
from ppdw_evolve.store.results import StoreError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--db", type=Path, help="the run's database (may be in progress)")
    source.add_argument("--archive", type=Path, help="the run's archive folder (results/archive/<run>)")
    parser.add_argument(
        "--generations", default="0,5,10,20,50,99", help="comma-separated (default %(default)s)"
    )
    parser.add_argument(
        "--top", type=int, default=5, help="each seed's fittest N genomes (default %(default)s)"
    )
    parser.add_argument(
        "--window-s", type=float, default=1.0, help="the stuck window (s; default %(default)s)"
    )
    parser.add_argument("--type", choices=TYPES, default=None, help="only genomes of this actuated type")
    args = parser.parse_args(argv)
    try:
        generations = [int(g) for g in args.generations.split(",")]
    except ValueError:
        parser.error(f"--generations: {args.generations!r} is not a comma-separated list of integers")
    try:
        with database_or_restored(args.db, args.archive) as db:
            rows = rejudge(db, generations, args.top, args.window_s, args.type)
    except (StoreError, ReportError, sqlite3.Error, ValueError) as exc:
        print(f"stuck_window_check: {exc}", file=sys.stderr)
        return 1
    print("\n".join(lines(rows, args.window_s, args.top)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
