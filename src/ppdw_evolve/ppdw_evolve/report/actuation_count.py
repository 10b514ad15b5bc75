"""Actuated joint sets per generation (exp1, each joint set's type free): do lineages drop actuators?

The paper's best 9 exp1 walkers actuate 1-3 of the four joint types (Table 6's "Number of Actuated
DOFs": "numbers of contra-lateral set of actuated joints (i.e., four types - torso hip, knee, ankle
joints)"); a reduced-budget run's best walkers actuated more, which its discussion put down to too
few generations for lineages that drop actuators to win. This section counts, from the results
database alone, every committed genome's actuated joint sets and types per generation (the switch
genes as ppdw_sim's decoder reads them: genome.decode_parameters and families.actuation, one source
of truth; the types as Table 6 counts them: data.paper_types), beside the random prior and the seeds'
generation-best genomes. Nothing is re-simulated.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from ppdw_sim.description.families import actuation
from ppdw_sim.description.genome import BIPED_SETS, decode_parameters, gene_table

from ppdw_evolve.report import data, paper
from ppdw_evolve.report import figures as figs
from ppdw_evolve.report import markdown as md
from ppdw_evolve.store.results import ResultsStore

BODY = "biped"
"""The family whose joint sets each carry an ``<set>.actuated`` switch (exp1)."""
TYPES = ("torso", "hip", "knee", "ankle")
"""The paper's four joint types that Table 6's "Number of Actuated DOFs" counts (hip: upper or lower)."""


def paper_type_counts() -> list[int]:
    """Table 6's "Number of Actuated DOFs" (actuated types) of the paper's best 9 walkers."""
    return [int(row[paper.TABLE6_COLUMNS.index("actuated")]) for row in paper.TABLE6]


def actuated_sets_of(loci: list[float]) -> tuple[str, ...]:
    """The joint sets an exp1 genome makes oscillators (in BIPED_SETS order), as the decoder builds them."""
    act = actuation(BODY, decode_parameters(BODY, loci), BIPED_SETS)
    return tuple(s for s in BIPED_SETS if act[s])


def type_count(sets: tuple[str, ...]) -> int:
    """How many of the paper's four types these actuated sets make (upper and lower hip: one type)."""
    return len(data.paper_types(sets))


def random_prior() -> tuple[dict[str, float], np.ndarray]:
    """A uniform random genome (201 grid values per locus): each set's chance of being actuated and the
    distribution of its actuated types (0..4), exact, from the switch genes' own decoding."""
    table = {g.name: g for g in gene_table(BODY)}
    grid = [k / 100.0 for k in range(-100, 101)]
    on = {s: sum(bool(table[f"{s}.actuated"].decode(g)) for g in grid) / len(grid) for s in BIPED_SETS}
    dist = np.zeros(len(TYPES) + 1)
    for pattern in itertools.product((False, True), repeat=len(BIPED_SETS)):
        sets = tuple(s for s, a in zip(BIPED_SETS, pattern, strict=True) if a)
        dist[type_count(sets)] += math.prod(on[s] if s in sets else 1.0 - on[s] for s in BIPED_SETS)
    return on, dist


def mean_of(dist: np.ndarray) -> float:
    """The mean actuated types of a distribution over 0..4 types (e.g. :func:`random_prior`'s)."""
    return float((dist * np.arange(dist.size)).sum())


@dataclass
class ActuationCounts:
    """Per seed and generation: how many genomes actuate each set, and their actuated type counts."""

    seeds: list[int]
    genomes: np.ndarray
    """(seeds, generations): committed genomes (0: not committed)."""
    per_set: np.ndarray
    """(seeds, generations, BIPED_SETS): genomes with that set actuated."""
    types: np.ndarray
    """(seeds, generations, 5): genomes with 0..4 actuated types (Table 6's count)."""
    best_types: np.ndarray
    """(seeds, generations): actuated types of the generation's best genome (-1: not committed)."""
    best_fitness: np.ndarray
    """(seeds, generations): the generation best's fitness (m; NaN: not committed, -inf: no fitness)."""
    best_sets: dict[tuple[int, int], tuple[str, ...]] = field(default_factory=dict)
    """(seed row, generation) -> the generation best's actuated sets (BIPED_SETS order)."""
    fitness: dict[tuple[int, int], list[float]] = field(default_factory=dict)
    """(generation, actuated types) -> every such genome's fitness (m), pooled over seeds."""

    @property
    def generations(self) -> int:
        """Number of generation columns (the longest seed's committed generations)."""
        return int(self.genomes.shape[1])

    def seeds_at(self, g: int) -> int:
        """Seeds that committed generation g."""
        return int((self.genomes[:, g] > 0).sum())

    def first_partial(self) -> int | None:
        """The first generation some seed has not committed yet (a run in progress), else None."""
        partial = np.flatnonzero((self.genomes == 0).any(axis=0))
        return int(partial[0]) if partial.size else None

    def mean_types(self) -> np.ndarray:
        """(seeds, generations): mean actuated types of each seed's population; NaN where not committed."""
        k = np.arange(self.types.shape[2])
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.genomes > 0, (self.types * k).sum(axis=2) / self.genomes, np.nan)

    def set_share(self) -> np.ndarray:
        """(generations, BIPED_SETS): each set's actuated share, averaged over the seeds that committed."""
        with np.errstate(invalid="ignore", divide="ignore"):
            share = np.where(self.genomes[:, :, None] > 0, self.per_set / self.genomes[:, :, None], np.nan)
            return np.nanmean(share, axis=0)

    def count_share(self, g: int) -> np.ndarray:
        """(5,): pooled over seeds, the share of generation g's genomes with 0..4 actuated types."""
        n = self.types[:, g].sum()
        return self.types[:, g].sum(axis=0) / n if n else np.full(self.types.shape[2], np.nan)

    def best_mean(self, g: int) -> float:
        """Mean actuated types of the seeds' generation-g best genomes (NaN: none committed)."""
        b = self.best_types[:, g]
        return float(b[b >= 0].mean()) if (b >= 0).any() else math.nan


def read_actuation_counts(path: str | Path) -> ActuationCounts:
    """Count every committed individual of an exp1 database (one read transaction: a run may be
    committing generations meanwhile)."""
    with ResultsStore.open_readonly(path) as store, store.read_snapshot():
        body = store.run_info()["body"]
        if body != BODY:
            raise data.ReportError(
                f"{path}: body {body!r} has no actuation switch per joint set ({BODY} has)"
            )
        seeds = store.seeds()
        n_gen = max((len(store.generation_rows(s)) for s in seeds), default=0)
        shape = (len(seeds), n_gen)
        out = ActuationCounts(
            seeds, np.zeros(shape, np.int64), np.zeros((*shape, len(BIPED_SETS)), np.int64),
            np.zeros((*shape, len(TYPES) + 1), np.int64), np.full(shape, -1, np.int64), np.full(shape, np.nan),
        )  # fmt: skip
        row_of = {s: i for i, s in enumerate(seeds)}
        for seed, gen, _idx, loci, fitness in store.individual_columns(("loci", "fitness")):
            i, sets = row_of[seed], actuated_sets_of(json.loads(loci))
            n = type_count(sets)
            out.genomes[i, gen] += 1
            out.per_set[i, gen] += [s in sets for s in BIPED_SETS]
            out.types[i, gen, n] += 1
            f = -math.inf if fitness is None else float(fitness)
            out.fitness.setdefault((gen, n), []).append(f)
            if out.best_types[i, gen] < 0 or f > out.best_fitness[i, gen]:  # ties: the lowest index
                out.best_fitness[i, gen], out.best_types[i, gen], out.best_sets[i, gen] = f, n, sets
    return out


def write_csv(counts: ActuationCounts, path: Path) -> Path:
    """One row per (seed, generation): genomes, each set's actuated count, the 0..4 type counts and
    the generation best's."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["seed", "generation", "genomes", *(f"{s}_actuated" for s in BIPED_SETS),
                    *(f"types_{k}" for k in range(len(TYPES) + 1)), "best_types"])  # fmt: skip
        for i, seed in enumerate(counts.seeds):
            for g in np.flatnonzero(counts.genomes[i] > 0):
                w.writerow([seed, int(g), int(counts.genomes[i, g]), *map(int, counts.per_set[i, g]),
                            *map(int, counts.types[i, g]), int(counts.best_types[i, g])])  # fmt: skip
    return path


def _median_fitness(counts: ActuationCounts, g: int, n: int) -> str:
    values = counts.fitness.get((g, n), [])
    return f"{md.fmt(float(np.median(values)))} ({len(values)})" if values else "-"


def _partial_note(counts: ActuationCounts) -> str:
    note = md.partial_generations(counts.first_partial(), counts.generations)
    return note + ": their means are of fewer seeds." if note else ""


def section(run: data.RunData, out: Path) -> list[str]:
    """The report's section (nothing for a body other than exp1's)."""
    if run.body != BODY:
        return []
    head = ["## Actuated joint sets per generation", ""]
    counts = read_actuation_counts(run.path)
    if not counts.seeds:
        return head + ["No generation committed yet.", ""]
    figs.actuation_count_figure(counts, out / "actuation_count.png")
    write_csv(counts, out / "actuation_count.csv")
    on, prior = random_prior()
    mean, sets = counts.mean_types(), counts.set_share()
    gens = md.milestone_generations(counts.generations)
    ks = range(len(TYPES) + 1)
    rows = [[g, counts.seeds_at(g), md.fmt(float(np.nanmean(mean[:, g]))), md.fmt(counts.best_mean(g)),
             *(md.pct(sets[g, j]) for j in range(len(BIPED_SETS))), *(md.pct(x) for x in counts.count_share(g))]
            for g in gens]  # fmt: skip
    rows.append(["random genome (decoder, exact)", "-", md.fmt(mean_of(prior)), "-", *(md.pct(on[s]) for s in BIPED_SETS),
                 *(md.pct(x) for x in prior)])  # fmt: skip
    ref = paper_type_counts()
    ref_dist = [sum(k == c for c in ref) / len(ref) for k in ks]
    rows.append(["paper's best 9 (Table 6)", "-", "-", md.fmt(float(np.mean(ref))), "-", "-", "-", "-", "-",
                 *(md.pct(x) for x in ref_dist)])  # fmt: skip
    fit_rows = [[g, *(_median_fitness(counts, g, k) for k in ks)] for g in gens]
    return head + [
        "Every committed genome's actuated joint sets (its switch genes as the decoder reads them), per "
        "generation, each set on its own and counted as Table 6's \"Number of Actuated DOFs\" counts them: the "
        "paper's four types (\"torso hip, knee, ankle joints\"; upper or lower hip actuated: the hip type). "
        "Population means are over the seeds that committed the generation; \"generation bests\" is each "
        "seed's fittest genome of that generation. Per seed and generation: "
        "[actuation_count.csv](actuation_count.csv)." + _partial_note(counts), "",
        md.image("actuation_count.png", "actuated joint sets per generation"), "",
        md.table(["generation", "seeds", "actuated types: population mean", "generation bests' mean",
                  *(f"{s} actuated" for s in BIPED_SETS), *(f"{k} types" for k in ks)], rows), "",
        "Median fitness (m; worst world in a robust run) of the genomes with 0-4 actuated types, pooled "
        "over seeds (genomes in brackets). Selection favours a count whose median stays above the others'.", "",
        md.table(["generation", *(f"{k} types" for k in ks)], fit_rows), "",
    ]  # fmt: skip
