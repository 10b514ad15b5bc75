"""Which walker a report shows (pure): the run's best, the best compliant-knee walker of Figs. 6-7,
the best active-only walker, the exploits. Non-exploits always come first."""

from __future__ import annotations

from collections.abc import Sequence

from ppdw_evolve.report.data import Walker

KNEE_SET = "knee"
"""The knee joint set's name (a compliant knee is what Figs. 6-7 read)."""


def _best(pool: Sequence[Walker]) -> Walker | None:
    """Highest fitness, non-exploits first (ties: lowest seed)."""
    return max(pool, key=lambda w: (not w.exploit, w.fitness, -w.seed)) if pool else None


def best_compliant(walkers: Sequence[Walker]) -> Walker | None:
    """The best (non-exploit first) walker with at least one compliant joint."""
    return _best([w for w in walkers if w.compliant_sets])


def best_compliant_knee(walkers: Sequence[Walker]) -> tuple[Walker | None, bool]:
    """Figs. 6-7's compliant walker: the best walker whose knee is compliant (one whose nominal episode
    completed and is no exploit, if there is one: a robust run's fitness is its worst world), and True;
    if none has a compliant knee, the best walker with any compliant joint, and False (its knee is an
    oscillator, so its knee spectrum says nothing about passive knee swing)."""
    knees = [w for w in walkers if KNEE_SET in w.compliant_sets]
    knee = _best([w for w in knees if w.plausible_walker] or knees)  # the figures re-run its nominal episode
    return (knee, True) if knee is not None else (best_compliant(walkers), False)


def best_active(walkers: Sequence[Walker]) -> Walker | None:
    """The best (non-exploit first) walker without compliant joints (the paper's actively controlled walker)."""
    return _best([w for w in walkers if not w.compliant_sets and w.spec.actuated_sets])


def best_overall(walkers: Sequence[Walker]) -> Walker | None:
    """The run's best walker: highest fitness among non-exploits (ties: lowest seed)."""
    return _best(walkers)


def exploits(walkers: Sequence[Walker]) -> list[Walker]:
    """Walkers flagged as simulator exploits, best first."""
    return sorted((w for w in walkers if w.exploit), key=lambda w: -w.fitness)
