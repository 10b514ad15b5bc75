"""``ros2 run ppdw_evolve replication_table --readme README --runs RUN [RUN ...]``: the paper against
each paper-budget run, with issue 24's goals judged, written into the README between its marker lines
(report/replication_table.py). Each run's row comes from ``<README's folder>/<RUN>/summary.json``,
which ``report`` writes. No ROS needed.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_evolve.atomic_file import write_text_atomic
from ppdw_evolve.report import replication_table


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad README, summary or arguments)."""
    parser = argparse.ArgumentParser(prog="replication_table", description=__doc__.splitlines()[0])
    parser.add_argument("--readme", required=True, help="the Markdown file holding the table's marker lines")
    parser.add_argument(
        "--runs", nargs="+", required=True, help="run folders beside the README, in row order"
    )
    args = parser.parse_args(argv)
    readme = Path(args.readme)
    try:
        text = readme.read_text()
        lines = replication_table.table(readme.parent, args.runs)
        new = replication_table.splice(text, lines)
    except (OSError, ValueError) as exc:
        print(f"replication_table: {exc}", file=sys.stderr)
        return 2
    write_text_atomic(readme, new)
    print(f"replication_table: {readme} ({len(args.runs)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
