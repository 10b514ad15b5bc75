"""``ros2 run ppdw_evolve convergence``: each best walker's distance at dt, dt/2, dt/4, dt/10 in every engine.

Usage: ``convergence (--genome FILE... | --db DB) [--factors 1,0.5,0.25,0.1] [--engines pybullet,mujoco]
[--workers N] [--out DIR]``. Walkers: genome files (as ``export`` writes them), or each seed's best of a
results database. Prints the table of every episode (distance, mean speed, termination), the compact
verdict table and "converged: N of M best walkers" (the definition: :mod:`ppdw_evolve.report.convergence`);
``--out DIR`` writes ``convergence.md``, ``convergence.json`` and ``convergence.png``. Exit 2 on bad
input (missing file, unknown engine, bad factor). No ROS needed.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_sim.description.walker import load_genome_file
from ppdw_sim.engines import ENGINE_NAMES

from ppdw_evolve.report import convergence as conv
from ppdw_evolve.report.data import ReportError, load_run
from ppdw_evolve.store.results import ResultsStore, StoreError


def walkers_from_genomes(paths: Sequence[str]) -> list[conv.StudyWalker]:
    """One walker per genome file, named by the file's name; ValueError naming a bad file."""
    out = []
    for p in paths:
        g = load_genome_file(p)
        d = g.config.to_dict()
        d.pop("source_path", None)
        out.append(conv.StudyWalker(Path(p).name, d, tuple(g.loci)))
    names = [w.name for w in out]
    if len(set(names)) < len(names):  # same file name in two folders: use the paths
        out = [conv.StudyWalker(str(p), w.config, w.loci) for p, w in zip(paths, out, strict=True)]
    return out


def walkers_from_db(db: str) -> tuple[list[conv.StudyWalker], str]:
    """Each seed's best (ResultsStore.best_individual) as 'seed N', and the run's name."""
    run = load_run(db, with_walkers=False)
    d = run.config.to_dict()
    d.pop("source_path", None)
    with ResultsStore.open_readonly(db) as store:
        bests = [b for s in store.seeds() if (b := store.best_individual(s)) is not None]
    if not bests:
        raise ReportError(f"{db} has no committed generation yet")
    return [conv.StudyWalker(f"seed {b['seed']}", d, tuple(b["loci"])) for b in bests], run.info[
        "config_name"
    ]


def _floats(text: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise ValueError(f"--factors: not a comma-separated list of numbers: {text!r}") from None


def _names(text: str) -> list[str]:
    return [x.strip() for x in text.split(",") if x.strip()]


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad input)."""
    parser = argparse.ArgumentParser(prog="convergence", description=__doc__.splitlines()[0])
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--genome", nargs="+", metavar="FILE", help="genome files (export's best_seed*.json)")
    src.add_argument("--db", help="results database (SQLite): each seed's best walker")
    parser.add_argument("--factors", default=",".join(f"{f:g}" for f in conv.DT_FACTORS),
                        help="time-step factors in (0, 1], comma-separated (default 1,0.5,0.25,0.1; "
                             "1 and 0.5 are always run)")  # fmt: skip
    parser.add_argument("--engines", type=_names, default=list(ENGINE_NAMES),
                        help=f"engines of the sweep (default {','.join(ENGINE_NAMES)}; the definition's "
                             "other-engine episode always runs)")  # fmt: skip
    parser.add_argument("--workers", type=int, default=1, help="simulation processes (default 1)")
    parser.add_argument("--out", default=None, help="write convergence.md, .json and .png into DIR")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        if args.workers < 1:
            raise ValueError(f"--workers must be >= 1, got {args.workers}")
        factors = _floats(args.factors)
        conv.study_factors(factors)  # validate before loading anything
        source = f"{len(args.genome)} genome file(s)" if args.genome else args.db
        if args.genome:
            walkers = walkers_from_genomes(args.genome)
        else:
            walkers, name = walkers_from_db(args.db)
            source = f"'{name}' ({args.db})"
        results = conv.run_study(walkers, factors, args.engines, args.workers)
    except (ValueError, StoreError) as exc:
        print(f"convergence: {exc}", file=sys.stderr)
        return 2
    summary, sweep = conv.summary_table(results), conv.sweep_table(results)
    line = conv.summary_line(results)
    print(f"Convergence of {len(results)} walker(s) from {source}\n\n{sweep}\n\n{summary}\n\n{line}")
    for wc in results:
        if wc.note:
            print(f"{wc.walker.name}: {wc.note}")
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        notes = "".join(f"\n- {wc.walker.name}: {wc.note}" for wc in results if wc.note)
        (out / "convergence.md").write_text(
            f"# Convergence: {source}\n\n{conv.definition_text()}\n\n{summary}\n\n{line}\n{notes}\n\n"
            f"![convergence](convergence.png)\n\nEvery episode:\n\n{sweep}\n"
        )
        doc = {"source": source, "kept_min": conv.KEPT_MIN, "kept_max": conv.KEPT_MAX,
               "factors": list(conv.study_factors(factors)), "summary": line,
               "walkers": [wc.to_dict() for wc in results]}  # fmt: skip
        (out / "convergence.json").write_text(json.dumps(doc, indent=1) + "\n")
        conv.write_plot(results, out / "convergence.png")
        print(f"wrote {out / 'convergence.md'}, convergence.json, convergence.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
