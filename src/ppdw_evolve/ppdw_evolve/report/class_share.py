"""Table 8's classes over the whole population per generation: does selection move the compliant
joints away from what a random genome has?

The report's Table 8 counts the best walkers' compliant joints; this section counts every committed
genome's compliant joint sets (decoded by ppdw_sim's decoder, one source of truth) at milestone
generations, beside the random prior (tables.random_class_shares). A share that falls from the prior
says the run selects against that class; one that stays says the best walkers' classes are what the
population has anyway. Nothing is re-simulated.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path

from ppdw_sim.description.families import decode_for
from ppdw_sim.experiment.config import ExperimentConfig

from ppdw_evolve.report import data, tables
from ppdw_evolve.report import markdown as md
from ppdw_evolve.store.results import ResultsStore


def class_counts(config: ExperimentConfig, genomes: Iterable[Sequence[float]]) -> Counter:
    """Table 8 classes of every compliant joint set (one per contralateral pair) of these genomes,
    decoded as the run did (decode_for: a kit body needs its config's kit and actuator blocks)."""
    out: Counter = Counter()
    for loci in genomes:
        for c in data.compliant_sets(decode_for(config, list(loci))).values():
            out[data.classify_compliance(c.elasticity, c.viscosity)] += 1
    return out


def read_class_counts(path: str | Path, config: ExperimentConfig) -> dict[int, tuple[int, Counter]]:
    """Generation -> (genomes, class counts) at the milestone generations up to the last one any seed
    committed, and at that last one (a generation counts the seeds that committed it)."""
    with ResultsStore.open_readonly(path) as store:
        last = max((len(store.generation_rows(s)) - 1 for s in store.seeds()), default=-1)
        wanted = set(md.milestone_generations(last + 1))
        genomes: dict[int, list[list[float]]] = {g: [] for g in sorted(wanted)}
        for _seed, gen, _idx, loci in store.individual_columns(("loci",), generations=wanted):
            genomes[gen].append(json.loads(loci))
    return {g: (len(gs), class_counts(config, gs)) for g, gs in genomes.items()}


def _share(counts: Counter, *classes: str) -> float | None:
    n = sum(counts.values())
    return sum(counts[c] for c in classes) / n if n else None


def section(run: data.RunData) -> list[str]:
    """The report's section (nothing for a body without compliant joint genes)."""
    try:
        prior = tables.random_class_shares(run.body)
    except ValueError:
        return []
    head = ["## Table 8's classes over the whole population per generation", ""]
    counts = read_class_counts(run.path, run.config)
    if not counts:
        return head + ["No generation committed yet.", ""]
    rows = []
    for g, (n, c) in counts.items():
        rows.append([g, n, sum(c.values()), *(c[k] for k in data.CLASSES),
                     md.pct(_share(c, "free")), md.pct(_share(c, "free", "suspension"))])  # fmt: skip
    prior_fs = prior["free"] + prior["suspension"]
    rows.append(["random genome (decoder, exact)", "-", "-", *(md.pct(prior[k]) for k in data.CLASSES),
                 md.pct(prior["free"]), md.pct(prior_fs)])  # fmt: skip
    return head + [
        "Every committed genome's compliant joint sets (one per contralateral pair) in Table 8's classes, at "
        "milestone generations, beside what a random genome's compliant joint is. Table 8 above counts only the "
        "best walkers; a share falling from the random prior here means this run selects against that class.", "",
        md.table(["generation", "genomes", "compliant sets", *data.CLASSES, "free share", "free + suspension"], rows),
        "",
    ]  # fmt: skip
