"""Re-judging a run's favoured genomes under another stuck window (section 2.2 (ii)(2)).

The paper ends an individual "if the position of the foot does not move more than 0.005 [m]" and
names no window. Read over the whole episode (``stuck_window_s`` = the episode), the rule accepts a
walker that lurches forward in its first seconds and then stands still; read per 1 s window, it
ends that walker when it stops. This re-runs the nominal episode of each seed's fittest genomes of
one generation (those selection favours), optionally of one actuated type, with another window, and
counts how they end and when. Only genomes whose stored nominal episode completed are re-judged: an
episode that already ended is not a question for the window.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from ppdw_sim.description.genome import SELECTOR_LOCUS, gene_table
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import config_from_dict

from ppdw_evolve.report import data
from ppdw_evolve.report.type_share import type_of_loci
from ppdw_evolve.store.results import ResultsStore

Evaluate = Callable[[object, Sequence[float]], dict]
"""(config, loci) -> episode result dict, as :func:`ppdw_sim.evaluate.evaluate_loci`."""


@dataclass
class Rejudged:
    """One generation's re-judged genomes: how each ended under the other window, with its stored
    fitness (m) and, for those that ended, the simulated time at the end (s)."""

    generation: int
    kind: str | None
    fitness_by_end: dict[str, list[float]] = field(default_factory=dict)
    end_s: list[float] = field(default_factory=list)

    @property
    def genomes(self) -> int:
        return sum(len(v) for v in self.fitness_by_end.values())


def _favoured(store: ResultsStore, generation: int, top: int, kind: str | None, selector: int | None):
    """(loci, result) of each seed's ``top`` fittest genomes of ``kind`` in ``generation``."""
    for seed in store.seeds():
        loci, results = store.population(seed, generation)
        keep = [
            i for i in range(len(results))
            if results[i].get("fitness") is not None
            and (kind is None or type_of_loci(list(loci[i]), selector) == kind)
        ]  # fmt: skip
        keep.sort(key=lambda i: -float(results[i]["fitness"]))
        for i in keep[:top]:
            yield list(loci[i]), results[i]


def rejudge(
    path: str | Path,
    generations: Sequence[int],
    top: int,
    window_s: float,
    kind: str | None = None,
    evaluate: Evaluate = evaluate_loci,
) -> list[Rejudged]:
    """Re-run the favoured genomes' nominal episodes of ``path`` with ``termination.stuck_window_s =
    window_s`` (s); ``kind`` (torso / hip / knee / ankle) needs a single-actuator run."""
    if top < 1 or not window_s > 0:
        raise ValueError(f"top must be >= 1 and window_s > 0 (got {top}, {window_s})")
    with ResultsStore.open_readonly(path) as store, store.read_snapshot():
        info = store.run_info()
        selector = None
        if kind is not None:
            if info["body"] != data.SINGLE_ACTUATOR_BODY:
                raise data.ReportError(f"{path}: body {info['body']!r} has no actuated type to select")
            selector = [g.name for g in gene_table(data.SINGLE_ACTUATOR_BODY)].index(SELECTOR_LOCUS)
        raw = copy.deepcopy({k: v for k, v in info["config"].items() if k != "source_path"})
        raw.setdefault("termination", {})["stuck_window_s"] = float(window_s)
        config = config_from_dict(raw)
        picked = {g: list(_favoured(store, g, top, kind, selector)) for g in generations}
    out = []
    for g in generations:
        row = Rejudged(g, kind)
        for loci, stored in picked[g]:
            if stored.get("terminated") is not None:
                continue
            result = evaluate(config, loci)
            end = result.get("terminated") or "completed"
            row.fitness_by_end.setdefault(end, []).append(float(stored["fitness"]))
            if end != "completed":
                row.end_s.append(float(result["sim_time_s"]))
        out.append(row)
    return out


def lines(rows: Sequence[Rejudged], window_s: float, top: int) -> list[str]:
    """One plain-text line per generation: how the re-judged genomes end under ``window_s``."""
    out = []
    for r in rows:
        what = f"{r.kind} " if r.kind else ""
        cells = [
            f"{end} {len(f)} (median fitness {np.median(f):.2f} m)"
            for end, f in sorted(r.fitness_by_end.items())
        ]
        when = (
            f"; ended at {min(r.end_s):.1f}-{max(r.end_s):.1f} s (median {np.median(r.end_s):.1f})"
            if r.end_s
            else ""
        )
        out.append(
            f"generation {r.generation}: {r.genomes} {what}genomes (each seed's top {top}, nominal completed) "
            f"under {window_s:g} s windows: " + ("; ".join(cells) or "none") + when
        )
    return out
