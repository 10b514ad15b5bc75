"""The trace of one episode: what an engine measured at every step, as arrays (engine-neutral).

Row k is the state after step k (row 0: the start). The termination rules (rules.py) and the
integrals read only these arrays, so they are written once for every engine. An engine fills a row
when the row is complete; the episode loop applies the rules to completed rows only.

- ``finite[k]``: every number of the state (and of the step's servo work) is finite;
- ``height_m[k]``: the COG height above the ground, along the ground's normal on a slope (row 0 is
  the start height the fall rule compares with);
- ``trunk_contact[k]``: a trunk link (WalkerSpec.trunk_links) touches the ground (only measured with
  termination.crawl_contact; False otherwise);
- ``feet_m[k, f]``: the centre of mass of foot f (m, world frame);
- ``servo_torque_nm[k - 1, i]`` and ``servo_speed_rad_s[k - 1, i]``: the torque actuated joint i's
  motor applied during step k and its velocity after it (for the energy integrals).
"""

from __future__ import annotations

import numpy as np


class Trace:
    """Preallocated arrays for steps 0 .. steps of one episode (NaN / False until filled)."""

    def __init__(self, steps: int, feet: int, actuated: int) -> None:
        self.steps = int(steps)
        n = self.steps + 1
        self.finite = np.zeros(n, dtype=bool)
        self.height_m = np.full(n, np.nan)
        self.trunk_contact = np.zeros(n, dtype=bool)
        self.feet_m = np.full((n, feet, 3), np.nan)
        self.servo_torque_nm = np.full((self.steps, actuated), np.nan)
        self.servo_speed_rad_s = np.full((self.steps, actuated), np.nan)


def servo_integrals(trace: Trace, k: int, dt_s: float) -> tuple[float, float]:
    """(sum over actuated joints and steps 1..k of |tau dq| dt (J), of |dq| dt (rad)).

    Summed step by step, joint by joint, in that order (a Python float sum, not numpy's pairwise
    one), so the result is the running sum an episode loop would keep."""
    if k == 0 or trace.servo_torque_nm.shape[1] == 0:
        return 0.0, 0.0
    v = trace.servo_speed_rad_s[:k]
    work = sum((np.abs(trace.servo_torque_nm[:k] * v) * dt_s).ravel().tolist())
    travel = sum((np.abs(v) * dt_s).ravel().tolist())
    return work, travel
