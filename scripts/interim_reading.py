"""`make interim-<run>`: the interim reading of a run still in progress (exp2's single-actuator runs, exp1).

Reads the run's database (in one read transaction: safe while the run writes) or, with --archive,
the committed archive rebuilt into a temporary database (so any clone can reproduce the replication
README's interim numbers), and prints ppdw_evolve.report.interim's lines.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
from pathlib import Path

from ppdw_evolve.report.actuation_count import BODY as EXP1_BODY
from ppdw_evolve.report.actuation_count import read_actuation_counts
from ppdw_evolve.report.data import ReportError
from ppdw_evolve.report.interim import exp1_lines, interim_lines
from ppdw_evolve.report.type_share import read_type_shares
from ppdw_evolve.store.archive import database_or_restored
from ppdw_evolve.store.results import ResultsStore, StoreError


def reading(db: Path) -> list[str]:
    """The interim lines for the run's body: exp1's actuated joint sets, else exp2's actuated types."""
    with ResultsStore.open_readonly(db) as store:
        body = store.run_info()["body"]
    if body == EXP1_BODY:
        return exp1_lines(read_actuation_counts(db))
    return interim_lines(read_type_shares(db))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--db", type=Path, help="the run's database (may be in progress)")
    source.add_argument("--archive", type=Path, help="the run's archive folder (results/archive/<run>)")
    args = parser.parse_args(argv)
    try:
        with database_or_restored(args.db, args.archive) as db:
            lines = reading(db)
    except (StoreError, ReportError, sqlite3.Error) as exc:
        print(f"interim_reading: {exc}", file=sys.stderr)
        return 1
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
