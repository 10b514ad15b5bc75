"""``ros2 run ppdw_evolve report --db DB --out DIR``: the paper's tables and figures from a run.

Writes ``DIR/report.md`` (+ ``report.html``) with the PNGs it links: Fig. 4 (fitness per generation),
Tables 6-8 (best walkers, compliant joints and their classes), Figs. 6-7 (hip/knee angles and
spectra; ``--active-db`` adds the best walker of an ``exp1b_active_only`` run), Table 10 and Fig. 12
(single-actuator runs), the best walker's filmstrip, GIF and URDF, the robustness table and the
convergence summary (dt/2 and the other engine; with the dt/4, dt/10 sweep and its plot unless
``--no-convergence-sweep``), each beside the paper's values. Works on a run in progress. No ROS needed.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence

from ppdw_evolve.report.build import ReportOptions, build_report
from ppdw_evolve.store.results import StoreError


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad database or arguments)."""
    parser = argparse.ArgumentParser(prog="report", description=__doc__.splitlines()[0])
    parser.add_argument("--db", required=True, help="results database (SQLite) written by evolve")
    parser.add_argument("--out", required=True, help="output directory (report.md, report.html, PNGs)")
    parser.add_argument(
        "--active-db", default=None, help="an exp1b_active_only run for Figs. 6-7's active walker"
    )
    parser.add_argument("--top", type=int, default=9, help="walkers in Table 6 (default 9, as the paper)")
    parser.add_argument("--no-robustness", action="store_true", help="skip the robustness re-evaluations")
    parser.add_argument("--no-convergence-sweep", action="store_true",
                        help="convergence from the robustness episodes only (no dt/4, dt/10 runs, no plot)")  # fmt: skip
    parser.add_argument("--no-render", action="store_true", help="skip the filmstrip and GIF")
    parser.add_argument("--workers", type=int, default=1, help="processes for the robustness checks")
    parser.add_argument("--notes", default=None, help="a Markdown file inserted after the run's header")
    args = parser.parse_args(argv)
    if args.top < 1:
        parser.error("--top must be >= 1")
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    opts = ReportOptions(top=args.top, robustness=not args.no_robustness, render=not args.no_render,
                         workers=args.workers, notes=args.notes,
                         convergence_sweep=not args.no_convergence_sweep)  # fmt: skip
    try:
        path = build_report(args.db, args.out, args.active_db, opts)
    except StoreError as exc:
        print(f"report: {exc}", file=sys.stderr)
        return 2
    print(f"report: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
