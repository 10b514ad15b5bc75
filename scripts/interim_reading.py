"""`make interim-<run>`: the interim reading of a single-actuator run still in progress.

Reads the run's database (in one read transaction: safe while the run writes) or, with --archive,
the committed archive rebuilt into a temporary database (so any clone can reproduce the replication
README's interim numbers), and prints ppdw_evolve.report.interim's lines.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
import tempfile
from pathlib import Path

from ppdw_evolve.report.data import ReportError
from ppdw_evolve.report.interim import interim_lines
from ppdw_evolve.report.type_share import read_type_shares
from ppdw_evolve.store.archive import restore
from ppdw_evolve.store.results import StoreError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--db", type=Path, help="the run's database (may be in progress)")
    source.add_argument("--archive", type=Path, help="the run's archive folder (results/archive/<run>)")
    args = parser.parse_args(argv)
    try:
        if args.db is not None:
            if not args.db.is_file():
                raise StoreError(f"{args.db}: no such database")
            lines = interim_lines(read_type_shares(args.db))
        else:
            with tempfile.TemporaryDirectory() as tmp:
                copy = Path(tmp) / "restored.sqlite"
                restore(args.archive, copy)
                lines = interim_lines(read_type_shares(copy))
    except (StoreError, ReportError, sqlite3.Error) as exc:
        print(f"interim_reading: {exc}", file=sys.stderr)
        return 1
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
