"""Share of each actuated type per generation (exp2): does a type die out early, and why?

From the results database alone: every committed individual's loci and termination are stored per
(seed, generation), so the single-actuator family's joint-type selector (Table 9, the
``actuated_set`` locus, decoded as :mod:`ppdw_sim.description.genome` does) gives each genome's
type, and the ``terminated`` column why its episode ended. Nothing is re-simulated.
"""

from __future__ import annotations

import csv
import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from ppdw_sim.description.genome import SELECTOR_LOCUS, SINGLE_ACTUATOR_CHOICES, gene_table

from ppdw_evolve.report import data
from ppdw_evolve.report import figures as figs
from ppdw_evolve.report import markdown as md
from ppdw_evolve.store.results import ResultsStore

TYPES = SINGLE_ACTUATOR_CHOICES  # torso / hip / knee / ankle, the decoder's names
ENDS = ("completed", "fell", "crawled", "stuck", "unstable")
"""Why an episode ended: ran to its end, or the termination rule (ppdw_sim.episode.rules.REASONS)."""
END_LABELS = {
    "completed": "completed",
    "fell": "fall",
    "crawled": "crawl",
    "stuck": "stuck",
    "unstable": "unstable",
}


@dataclass
class TypeShares:
    """Per seed, generation and actuated type: genome counts and how their episodes ended."""

    seeds: list[int]
    counts: np.ndarray
    """(seeds, generations, types): genomes of each type; zero where a generation is not committed."""
    ends: np.ndarray
    """(seeds, generations, types, ends): of those, how many ended each way (:data:`ENDS`)."""
    committed: np.ndarray
    """(seeds, generations) bool: the generation is committed for that seed."""
    best: np.ndarray
    """(seeds, generations, types): the best fitness (m) of that type's genomes; NaN where it had none."""

    @property
    def generations(self) -> int:
        """Number of generation columns (the longest seed's committed generations)."""
        return int(self.counts.shape[1])

    def share(self) -> np.ndarray:
        """(seeds, generations, types) share of each seed's population; NaN where not committed."""
        total = self.counts.sum(axis=2, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.committed[:, :, None], self.counts / total, np.nan)

    def first_partial(self) -> int | None:
        """The first generation some seed has not committed yet (a run in progress), None if every seed has
        committed every generation column."""
        partial = np.flatnonzero(~self.committed.all(axis=0))
        return int(partial[0]) if partial.size else None

    def mean_share(self) -> np.ndarray:
        """(generations, types): the share averaged over the seeds that committed the generation."""
        with np.errstate(invalid="ignore"):
            return np.nanmean(self.share(), axis=0) if self.seeds else np.zeros((0, len(TYPES)))

    def end_share(self) -> np.ndarray:
        """(generations, types, ends): pooled over seeds, the share of each type's episodes ending each way
        (NaN where no genome of the type existed)."""
        ends = self.ends.sum(axis=0)
        n = ends.sum(axis=2, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, ends / np.maximum(n, 1), np.nan)

    def median_best(self) -> tuple[np.ndarray, np.ndarray]:
        """(generations, types): the median over seeds of each type's best fitness (NaN: no seed had the
        type), and how many seeds had the type."""
        present = np.isfinite(self.best)
        with np.errstate(invalid="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns: NaN, as documented
            return np.nanmedian(self.best, axis=0), present.sum(axis=0)

    def first_absent(self, kind: str) -> dict[int, int | None]:
        """Per seed: the first committed generation with no genome of ``kind`` (None: always present)."""
        t = TYPES.index(kind)
        out: dict[int, int | None] = {}
        for i, seed in enumerate(self.seeds):
            gone = np.flatnonzero(self.committed[i] & (self.counts[i, :, t] == 0))
            out[seed] = int(gone[0]) if gone.size else None
        return out


def type_of_loci(loci: list[float], selector: int) -> str:
    """The actuated type a single-actuator genome decodes to."""
    gene = gene_table(data.SINGLE_ACTUATOR_BODY)[selector]
    return TYPES[int(gene.decode(float(loci[selector])))]


def read_type_shares(path: str | Path) -> TypeShares:
    """Count every committed individual of a single-actuator database by type and termination (one read
    transaction: a run may be committing generations meanwhile)."""
    selector = [g.name for g in gene_table(data.SINGLE_ACTUATOR_BODY)].index(SELECTOR_LOCUS)
    with ResultsStore.open_readonly(path) as store, store.read_snapshot():  # safe while a run writes
        body = store.run_info()["body"]
        if body != data.SINGLE_ACTUATOR_BODY:
            raise data.ReportError(
                f"{path}: body {body!r} has no joint-type selector ({data.SINGLE_ACTUATOR_BODY} has)"
            )
        seeds = store.seeds()
        n_gen = max((len(store.generation_rows(s)) for s in seeds), default=0)
        counts = np.zeros((len(seeds), n_gen, len(TYPES)), dtype=np.int64)
        ends = np.zeros((len(seeds), n_gen, len(TYPES), len(ENDS)), dtype=np.int64)
        committed = np.zeros((len(seeds), n_gen), dtype=bool)
        best = np.full((len(seeds), n_gen, len(TYPES)), np.nan)
        row_of = {s: i for i, s in enumerate(seeds)}
        for seed, gen, _idx, loci, terminated, fitness in store.individual_columns(
            ("loci", "terminated", "fitness")
        ):
            i, t = row_of[seed], TYPES.index(type_of_loci(json.loads(loci), selector))
            end = "completed" if terminated is None else str(terminated)
            if end not in ENDS:
                raise data.ReportError(f"{path}: seed {seed} generation {gen}: unknown termination {end!r}")
            counts[i, gen, t] += 1
            if fitness is not None and not best[i, gen, t] >= fitness:
                best[i, gen, t] = fitness
            ends[i, gen, t, ENDS.index(end)] += 1
            committed[i, gen] = True
    return TypeShares(seeds, counts, ends, committed, best)


def write_csv(shares: TypeShares, path: Path) -> Path:
    """One row per (seed, generation, type): genomes, share of the population and the ending counts."""
    path.parent.mkdir(parents=True, exist_ok=True)
    share = shares.share()
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["seed", "generation", "type", "genomes", "share", *ENDS])
        for i, seed in enumerate(shares.seeds):
            for g in np.flatnonzero(shares.committed[i]):
                for t, kind in enumerate(TYPES):
                    row = [seed, int(g), kind, int(shares.counts[i, g, t]), f"{share[i, g, t]:.4f}"]
                    w.writerow(row + [int(x) for x in shares.ends[i, g, t]])
    return path


def partial_note(shares: TypeShares) -> str:
    """For a run in progress, which generations' means are of fewer seeds (shaded in the figure), else ""."""
    note = md.partial_generations(shares.first_partial(), shares.generations)
    return (
        note + ": shaded in the figure, their means (dashed) are of fewer seeds (the table's seeds column)."
        if note
        else ""
    )


def section(run: data.RunData, out: Path) -> list[str]:
    """The report's section: figure, a table at milestone generations and when the torso type vanished."""
    head = ["## Share of each actuated type per generation", ""]
    if run.body != data.SINGLE_ACTUATOR_BODY:
        return []
    shares = read_type_shares(run.path)
    if not shares.seeds:
        return head + ["No generation committed yet.", ""]
    figs.type_share_figure(shares, out / "type_share.png")
    write_csv(shares, out / "type_share.csv")
    mean, ended = shares.mean_share(), shares.end_share()
    gens = md.milestone_generations(shares.generations)
    rows = []
    for g in gens:
        cells = [f"{md.pct(mean[g, t])} ({md.pct(ended[g, t, 0])})" for t in range(len(TYPES))]
        rows.append([g, int(shares.committed[:, g].sum()), *cells])
    med, present = shares.median_best()
    best_rows = [[g, *(f"{md.fmt(float(med[g, t])) if present[g, t] else '-'} ({int(present[g, t])})" for t in range(len(TYPES)))]
                 for g in gens]  # fmt: skip
    gone = shares.first_absent("torso")
    lost = sorted(g for g in gone.values() if g is not None)
    median = f"{np.median(lost):g}" if lost else "-"
    return head + [
        "Every committed genome counted by its actuated type (Table 9's selector as the decoder reads it) and by "
        "how its episode ended. Top: each type's share of the population per generation (thick: mean over seeds; "
        "thin: each seed). Below, one panel per type: of that type's episodes (pooled over seeds), the share that "
        "completed, fell, crawled (a trunk link on the ground) or got stuck. Per seed and generation: "
        "[type_share.csv](type_share.csv)." + partial_note(shares), "",
        md.image("type_share.png", "share of each actuated type per generation"), "",
        md.table(["generation", "seeds", *[f"{t}: share (completed)" for t in TYPES]], rows), "",
        f"Torso genomes vanish from the population (first generation without one) in {len(lost)} of "
        f"{len(shares.seeds)} seeds (median generation {median}); per seed: "
        + ", ".join(f"{s}: {'-' if g is None else g}" for s, g in gone.items()) + ".", "",
        "Each type's best genome per seed and generation, by the fitness the GA selected on (-1: none of the "
        "type's genomes completed; a robust run's fitness is its worst world): the median over the seeds that "
        "had the type (in brackets). A type whose median best stays below the others' is what selection removes.",
        "", md.table(["generation", *[f"{t}: median best fitness (m) (seeds)" for t in TYPES]], best_rows), "",
    ]  # fmt: skip
