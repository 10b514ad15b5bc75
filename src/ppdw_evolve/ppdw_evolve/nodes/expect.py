"""``ros2 run ppdw_evolve expect``: what to expect when you build a kit gait (issue 22, point 5).

``expect --genome FILE`` prints the table of one genome file (:mod:`ppdw_evolve.report.expectation`:
nominal, dt/2, other engine, friction x0.8 / x1.2 at the config's episode length) and its verdict.
``expect --db DB --pick OUT`` checks candidates of a run (each seed's best over all generations and
the ``--top`` fittest of each seed's last generation), prints every table and writes the candidate
that passes with the longest nominal walk (none passes: the one passing the most checks, then the
closest, and exit status 1) as a genome
file OUT, the table under ``"expectation"``. ``--genome FILE --out DIR`` also writes what a builder
needs into DIR: the genome file with its table, ``<stem>.expect.md``, with ``--servo`` the bridge
params file and, for the bottle kit, the build plan PNG. Exit status: 0 passes, 1 does not pass,
2 bad input. No ROS needed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_sim.description.walker import load_genome_file
from ppdw_sim.experiment.config import BOTTLE_BODIES, ConfigError, config_from_dict

from ppdw_evolve.report.build_plan import draw_build_plan
from ppdw_evolve.report.expectation import Check, expect, expect_many, markdown, passes, score
from ppdw_evolve.store.export import genome_document
from ppdw_evolve.store.results import ResultsStore, StoreError
from ppdw_evolve.store.servo_params import PROTOCOLS, write_servo_params


def candidates(db: str, top: int) -> tuple[dict, list[dict]]:
    """(run info, candidate individuals as best_individual dicts), duplicates of a genome dropped."""
    with ResultsStore.open_readonly(db) as store:
        info = store.run_info()
        out, seen = [], set()
        for s in store.seeds():
            picks = [store.best_individual(s)]
            g = store.last_generation(s)
            loci, results = store.population(s, g)
            order = sorted(range(len(results)), key=lambda i: -float(results[i]["fitness"]))[:top]
            picks += [{"seed": s, "generation": g, "index": i, "loci": loci[i].tolist(), "result": results[i]}
                      for i in order]  # fmt: skip
            for p in picks:
                key = tuple(float(x) for x in p["loci"])
                if key not in seen:
                    seen.add(key)
                    out.append(p)
    return info, out


def _pick(args) -> int:
    info, cands = candidates(args.db, args.top)
    config = config_from_dict({k: v for k, v in info["config"].items() if k != "source_path"})
    if args.duration_s:
        config = config.with_overrides(duration_s=args.duration_s)
    tables = expect_many([(config, c["loci"]) for c in cands], args.workers)
    for c, table in zip(cands, tables, strict=True):
        print(
            f"\nseed {c['seed']} generation {c['generation']} #{c['index']} (fitness {float(c['result']['fitness']):+.3f})"
        )
        print(markdown(table))
    ok = [i for i, t in enumerate(tables) if passes(t)]
    best = (
        max(ok, key=lambda i: tables[i][0].distance_m)
        if ok
        else max(range(len(cands)), key=lambda i: (sum(c.passed for c in tables[i]), score(tables[i])))
    )  # passing: the longest nominal walk; else the most checks passed, then the closest
    doc = genome_document(info, cands[best])
    doc["config_data"] = config.to_dict()
    doc.pop("source_path", None)
    doc["expectation"] = [dataclasses.asdict(c) for c in tables[best]]
    out = Path(args.pick)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=1) + "\n")
    c = cands[best]
    print(f"\n{len(ok)} of {len(cands)} candidates pass; wrote seed {c['seed']} generation {c['generation']} "
          f"#{c['index']} to {out}")  # fmt: skip
    return 0 if ok else 1


def write_kit(genome_path: Path, out: Path, table: list[Check], protocol: str | None) -> list[Path]:
    """The builder's files of one genome in ``out`` (module doc); returns their paths."""
    doc = json.loads(genome_path.read_text())
    doc["expectation"] = [dataclasses.asdict(c) for c in table]
    out.mkdir(parents=True, exist_ok=True)
    target = out / genome_path.name
    target.write_text(json.dumps(doc, indent=1) + "\n")
    md = out / f"{genome_path.stem}.expect.md"
    md.write_text(f"# What to expect when you build it: {genome_path.name}\n\n{markdown(table)}")
    paths = [target, md]
    if protocol:
        paths.append(write_servo_params(target, doc, protocol))
    genome = load_genome_file(target)
    if genome.spec().family in BOTTLE_BODIES:
        plan = out / f"{genome_path.stem}.plan.png"
        draw_build_plan(
            genome.spec(),
            genome.config,
            plan,
            f"{genome_path.name} (expect: {'passes' if passes(table) else 'check NO rows'})",
        )
        paths.append(plan)
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 passes, 1 does not pass, 2 bad input)."""
    parser = argparse.ArgumentParser(prog="expect", description=__doc__.splitlines()[0])
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--genome", help="a genome file (export's best_seed<N>.json, the committed kit gait)")
    src.add_argument("--db", help="a results database: pick a gait (with --pick)")
    parser.add_argument("--pick", help="with --db: write the chosen candidate's genome file here")
    parser.add_argument(
        "--top", type=int, default=5, help="with --db: fittest of each seed's last generation"
    )
    parser.add_argument(
        "--duration-s", type=float, default=None, help="episode length (default: the config's)"
    )
    parser.add_argument("--workers", type=int, default=1, help="evaluation processes (default 1)")
    parser.add_argument(
        "--out", help="with --genome: write the builder's files (genome, table, params, plan) here"
    )
    parser.add_argument(
        "--servo", choices=PROTOCOLS, help="with --out: also the bridge params file for this controller"
    )
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    if args.db and not args.pick:
        print("expect: --db needs --pick OUT (where to write the chosen gait)", file=sys.stderr)
        return 2
    if (args.out or args.servo) and not args.genome or (args.servo and not args.out):
        print("expect: --out goes with --genome, --servo with --out", file=sys.stderr)
        return 2
    if args.workers < 1 or args.top < 0 or (args.duration_s is not None and not 0 < args.duration_s <= 600):
        print("expect: --workers must be >= 1, --top >= 0, --duration-s in (0, 600]", file=sys.stderr)
        return 2
    try:
        if args.db:
            return _pick(args)
        genome = load_genome_file(args.genome)
        config = (
            genome.config.with_overrides(duration_s=args.duration_s) if args.duration_s else genome.config
        )
        table = expect(config, genome.loci, args.workers)
    except (ValueError, ConfigError, StoreError) as exc:
        print(f"expect: {exc}", file=sys.stderr)
        return 2
    print(
        f"What to expect when you build it: {args.genome} ({config.name}, {config.duration_s:g} s episodes)"
    )
    print(markdown(table))
    if args.out:
        try:
            for path in write_kit(Path(args.genome), Path(args.out), table, args.servo):
                print(f"  {path}")
        except (ValueError, StoreError, OSError) as exc:
            print(f"expect: {exc}", file=sys.stderr)
            return 2
    return 0 if passes(table) else 1


if __name__ == "__main__":
    sys.exit(main())
