"""Which walker a report shows (pure): the run's best, the best compliant-knee walker of Figs. 6-7,
the best active-only walker, the exploits. Non-exploits always come first."""

from __future__ import annotations

from collections.abc import Sequence

from ppdw_evolve.report.data import Walker, classify_compliance

KNEE_SET = "knee"
"""The knee joint set's name (a compliant knee is what Figs. 6-7 read)."""


def _best(pool: Sequence[Walker]) -> Walker | None:
    """Highest fitness, non-exploits first (ties: lowest seed)."""
    return max(pool, key=lambda w: (not w.exploit, w.fitness, -w.seed)) if pool else None


def best_compliant(walkers: Sequence[Walker]) -> Walker | None:
    """The best (non-exploit first) walker with at least one compliant joint."""
    return _best([w for w in walkers if w.compliant_sets])


def knee_class(walker: Walker) -> str | None:
    """Table 8's class of the walker's compliant knee ('free', 'suspension', 'fixed'), or None if the knee
    is an oscillator."""
    knee = walker.compliant_sets.get(KNEE_SET)
    return None if knee is None else classify_compliance(knee.elasticity, knee.viscosity)


def best_compliant_knee(walkers: Sequence[Walker]) -> tuple[Walker | None, bool]:
    """Figs. 6-7's compliant walker: the best walker whose knee is compliant, and True; if none has a
    compliant knee, the best walker with any compliant joint, and False (its knee is an oscillator, so
    its knee spectrum says nothing about passive knee swing).

    Among compliant knees, in this order: a walker whose nominal episode completed and is no exploit
    (the figures re-run that episode; a robust run's fitness is its worst world) and whose knee is free
    or suspension (a "fixed" knee, Ce > 100 or Cv >= 10, is stiff or heavily damped);
    a plausible walker with a fixed knee; any free or suspension knee; any compliant knee."""
    knees = [w for w in walkers if KNEE_SET in w.compliant_sets]
    moving = [w for w in knees if knee_class(w) != "fixed"]
    for pool in (
        [w for w in moving if w.plausible_walker],
        [w for w in knees if w.plausible_walker],
        moving,
        knees,
    ):
        if pool:
            return _best(pool), True
    return best_compliant(walkers), False


def best_active(walkers: Sequence[Walker]) -> Walker | None:
    """The best (non-exploit first) walker without compliant joints (the paper's actively controlled walker)."""
    return _best([w for w in walkers if not w.compliant_sets and w.spec.actuated_sets])


def best_overall(walkers: Sequence[Walker]) -> Walker | None:
    """The run's best walker: highest fitness among non-exploits (ties: lowest seed)."""
    return _best(walkers)


def exploits(walkers: Sequence[Walker]) -> list[Walker]:
    """Walkers flagged as simulator exploits, best first."""
    return sorted((w for w in walkers if w.exploit), key=lambda w: -w.fitness)
