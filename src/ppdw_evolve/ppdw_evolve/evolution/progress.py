"""Per-generation progress record and its one-line text form.

Example line::

    seed 0 gen 3/5 best 1.234 m mean 0.456 m | 12.3 evals/s | ETA 00:42

``gen`` counts from 1 (``gen 5/5`` is the last generation); fitness is distance in metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class GenerationProgress:
    """What the run loop reports after committing one generation."""

    seed: int
    generation: int
    """0-based index of the generation just committed."""
    generations: int
    """Generations per seed (the config's ``ga.generations``)."""
    best: float
    """Best fitness of this generation (m)."""
    mean: float
    """Mean fitness of this generation (m)."""
    worst: float
    """Worst fitness of this generation (m)."""
    best_so_far: float
    """Best fitness of this seed over all its generations so far (m)."""
    evals: int
    """Evaluations actually run for this generation."""
    evals_per_s: float
    """Evaluation throughput of this session so far (evaluations per wall-clock second)."""
    eta_s: float | None
    """Estimated wall-clock seconds until every requested seed is finished (None: unknown)."""
    seed_index: int = 0
    """Position of ``seed`` in the requested seed list (0-based)."""
    n_seeds: int = 1
    """Number of requested seeds."""


def format_duration(seconds: float | None) -> str:
    """``MM:SS`` below an hour, ``H:MM:SS`` above, ``--:--`` when unknown."""
    if seconds is None or not math.isfinite(seconds) or seconds < 0:
        return "--:--"
    total = int(round(seconds))
    hours, rest = divmod(total, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes:02d}:{secs:02d}"


def format_progress(p: GenerationProgress) -> str:
    """One line, e.g. ``seed 0 gen 3/5 best 1.234 m mean 0.456 m | 12.3 evals/s | ETA 00:42``."""
    return (
        f"seed {p.seed} gen {p.generation + 1}/{p.generations} best {p.best:.3f} m mean {p.mean:.3f} m"
        f" | {p.evals_per_s:.1f} evals/s | ETA {format_duration(p.eta_s)}"
    )
