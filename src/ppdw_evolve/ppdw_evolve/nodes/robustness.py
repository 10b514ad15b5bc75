"""``ros2 run ppdw_evolve robustness --db DB``: distance each seed's best walker keeps under perturbed physics.

Usage: ``robustness --db DB [--out FILE] [--seeds ...] [--workers N]``. Perturbations: a halved time
step, friction x0.8/x1.2, ground stiffness x0.5/x2 and a 2-degree slope up and down (see
:mod:`ppdw_evolve.report.robustness`). Prints the table; ``--out`` writes it as Markdown (``.md``) or JSON
(``.json``). No ROS needed.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_evolve.report.data import ReportError, load_run
from ppdw_evolve.report.robustness import ROBUST_MIN_KEPT, markdown_table, run_robustness
from ppdw_evolve.store.results import ResultsStore, StoreError


def robustness_for_db(db: str, seeds: Sequence[int] | None = None, workers: int = 1):
    """Run the robustness checks on a database's best walkers (all seeds, or the given ones)."""
    run = load_run(db, with_walkers=False)
    with ResultsStore.open_readonly(db) as store:
        stored = store.seeds()
        wanted = stored if seeds is None else [int(s) for s in seeds]
        missing = [s for s in wanted if s not in stored]
        if missing:
            raise ReportError(f"{db} has no committed generation for seeds {missing} (it has {stored})")
        bests = [store.best_individual(s) for s in wanted]
    return run_robustness(run.config, bests, run.info["config_name"], workers=workers)


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad database or arguments)."""
    parser = argparse.ArgumentParser(prog="robustness", description=__doc__.splitlines()[0])
    parser.add_argument("--db", required=True, help="results database (SQLite) written by evolve")
    parser.add_argument("--out", default=None, help="write the table to FILE (.md Markdown, .json JSON)")
    parser.add_argument("--seeds", type=int, nargs="*", default=None, help="only these seeds (default: all)")
    parser.add_argument("--workers", type=int, default=1, help="evaluation processes (default 1)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        rep = robustness_for_db(args.db, args.seeds, args.workers)
    except StoreError as exc:
        print(f"robustness: {exc}", file=sys.stderr)
        return 2
    table = markdown_table(rep)
    print(f"Robustness of the best walkers of '{rep.run_name}' ({args.db}): distance kept (x nominal)")
    print(table)
    robust = [r.seed for r in rep.rows if r.robust]
    print(f"\nrobust (no fall, >= {ROBUST_MIN_KEPT:.0%} kept under every perturbation): seeds {robust}")
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        if out.suffix == ".json":
            out.write_text(json.dumps(rep.to_dict(), indent=1) + "\n")
        else:
            out.write_text(f"# Robustness: {rep.run_name}\n\n{table}\n")
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
