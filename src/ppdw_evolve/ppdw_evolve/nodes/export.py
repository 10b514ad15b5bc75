"""``ros2 run ppdw_evolve export --db DB --out DIR``: the best genome of each seed as a genome file.

Writes ``DIR/best_seed<N>.json`` per seed; the file format is described in
:mod:`ppdw_evolve.store.export`. No ROS needed.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from ppdw_evolve.store.export import export_best
from ppdw_evolve.store.results import StoreError


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad database or arguments)."""
    parser = argparse.ArgumentParser(prog="export", description=__doc__.splitlines()[0])
    parser.add_argument("--db", required=True, help="results database (SQLite) written by evolve")
    parser.add_argument("--out", required=True, help="output directory for best_seed<N>.json")
    parser.add_argument("--seeds", type=int, nargs="*", default=None, help="only these seeds (default: all)")
    args = parser.parse_args(argv)
    try:
        paths = export_best(args.db, args.out, args.seeds)
    except StoreError as exc:
        print(f"export: {exc}", file=sys.stderr)
        return 2
    for path in paths:
        doc = json.loads(path.read_text())
        print(f"{path}  seed {doc['seed']} gen {doc['generation']} fitness {doc['fitness']:.3f} m")
    if not paths:
        print(f"export: {args.db} has no committed generation yet", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
