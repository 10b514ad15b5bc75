"""The termination rules of section 2.6, written once, as functions of the trace (engine-neutral).

Per step k, in this order (the first that holds ends the episode at step k, fitness -1.0):

1. "unstable": any state number is non-finite (``trace.finite[k]`` false);
2. "fell": the COG height is below fall_height_ratio times its start height (on a slope, the height
   along the ground's normal, n . c with n = (-sin s, 0, cos s));
3. "crawled" (only with termination.crawl_contact): a trunk link touches the ground;
4. "stuck": at the end of each window of stuck_window_s (consecutive windows from t = 0), no foot
   moved farther than stuck_distance_m from where it was at the window's start.

:meth:`Rules.first` looks at a range of completed rows at once, so an engine may run several steps
before the rules look; the episode still ends at the step where the rules end it, with that
step's state.
"""

from __future__ import annotations

import numpy as np

from ppdw_sim.episode.trace import Trace
from ppdw_sim.experiment.config import ExperimentConfig

REASONS = ("unstable", "fell", "crawled", "stuck")
"""Every termination, in the order the rules test them within a step."""


def stuck_window_steps(config: ExperimentConfig) -> int:
    """The stuck rule's window (steps): stuck_window_s at the configured time step, at least 1."""
    return max(1, int(round(config.termination.stuck_window_s / config.physics.timestep_s)))


class Rules:
    """The termination rules of one episode on its trace (module doc)."""

    def __init__(self, config: ExperimentConfig, trace: Trace) -> None:
        """trace.height_m[0] (the start height) must be filled."""
        term = config.termination
        self.trace = trace
        self.crawl = term.crawl_contact
        start = float(trace.height_m[0])
        if not np.isfinite(start):
            raise ValueError("the trace's start height (row 0) must be filled before the rules")
        self.fall_height_m = term.fall_height_ratio * start
        self.stuck2 = term.stuck_distance_m**2
        self.window = stuck_window_steps(config)

    def first(self, k1: int, k2: int) -> tuple[int, str | None]:
        """The first step k in [k1, k2] (1 <= k1 <= k2) that ends the episode and why, else (k2, None)."""
        t = self.trace
        unstable = ~t.finite[k1 : k2 + 1]
        with np.errstate(invalid="ignore"):
            fell = t.height_m[k1 : k2 + 1] < self.fall_height_m
        ends = unstable | fell
        if self.crawl:
            ends = ends | t.trunk_contact[k1 : k2 + 1]
        first_k = k1 + int(ends.argmax()) if ends.any() else k2 + 1
        w = self.window
        for k in range(-(-k1 // w) * w, min(first_k, k2 + 1), w):  # window ends before first_k
            if self.stuck(k):
                return k, "stuck"
        if first_k > k2:
            return k2, None
        i = first_k - k1
        return first_k, "unstable" if unstable[i] else "fell" if fell[i] else "crawled"

    def stuck(self, k: int) -> bool:
        """Whether no foot moved farther than stuck_distance_m in the window ending at step k."""
        feet = self.trace.feet_m
        start = k - self.window
        d = feet[start + 1 : k + 1] - feet[start]
        moved2 = 0.0
        for f in range(feet.shape[1]):
            df = d[:, f, :]
            moved2 = max(moved2, float((df * df).sum(axis=1).max()))
        return moved2 <= self.stuck2
