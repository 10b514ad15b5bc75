"""The paper's own numbers (Matsushita & Yokoi, "Pseudo Passive Dynamic Walkers"), typed in once.

Everything the report prints "beside ours" comes from here; values are copied from the paper's text
(sections 3.2-3.3 and 4.1-4.2). Units as printed in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Scale:
    """GA scale of one of the paper's experiments."""

    seeds: int
    generations: int
    population: int
    duration_s: float


EXP1_SCALE = Scale(seeds=30, generations=200, population=200, duration_s=10.0)
"""Fig. 4 caption "30seeds, 200generation, 200population"; Table 6 distances are "for 10 [sec]"."""
EXP2_SCALE = Scale(seeds=100, generations=100, population=100, duration_s=6.0)
"""Section 4: "100 different random seeds, ... 100 generations, ... 100 individuals"; 6 s (Table 10)."""

TABLE6_COLUMNS = ("seed", "distance_m", "cycle_s", "angular_velocity_rad_s", "efficiency_j_per_m", "actuated")
TABLE6 = (
    ("09", 13.0, 1.02, 0.50, 6.0, 2),
    ("11", 7.3, 1.05, 0.32, 7.0, 1),
    ("02", 7.7, 1.17, 0.38, 7.7, 2),
    ("00", 10.6, 1.05, 0.55, 8.2, 3),
    ("14", 7.0, 1.01, 0.45, 10.0, 2),
    ("22", 11.9, 1.06, 0.99, 13.1, 3),
    ("08", 9.2, 1.04, 0.81, 13.8, 3),
    ("21", 7.1, 1.08, 0.69, 15.2, 3),
    ("17", 7.2, 1.04, 0.88, 19.1, 3),
)
"""Table 6: best 9 of 30 seeds (those walking > 7 m in 10 s), ordered by energy efficiency.
The paper's caption adds "calculated with average torque 25 [Nm]"."""

TABLE7 = {"torso": None, "upper_hip": 4, "lower_hip": 1, "knee": 7, "ankle": 2}
"""Table 7: compliant joints among the best 9 (the paper has no torso column). Its total matches
Table 6's count of actuated types: 9 walkers x 4 types - 22 actuated (Table 6) = 14 = 4 + 1 + 7 + 2,
though Table 7 lists the hip as upper and lower sets."""

TABLE8 = {"free": 3, "suspension": 5, "fixed": 6}
"""Table 8. The text prints no number for free joints; 3 = 14 compliant joints (Table 7) - 5 - 6."""
TABLE8_FREE_INFERRED = True

FREE_MAX_CE = 10.0
"""Table 8 thresholds (the paper's units N/m and Ns/m; ours N m/rad and N m s/rad, same numbers)."""
SUSPENSION_MAX_CE = 100.0
FIXED_MIN_CV = 10.0

TABLE10_TYPES = ("hip", "knee", "ankle", "torso")
TABLE10 = {
    "hip": {"seeds": 56, "distance_m": 3.04, "fell": False, "energy_kj": 120.0, "efficiency_kj_per_m": 39.4},
    "knee": {"seeds": 3, "distance_m": 0.48, "fell": True, "energy_kj": None, "efficiency_kj_per_m": None},
    "ankle": {"seeds": 12, "distance_m": 1.62, "fell": False, "energy_kj": 25.0, "efficiency_kj_per_m": 15.4},
    "torso": {"seeds": 29, "distance_m": 3.42, "fell": False, "energy_kj": 45.0, "efficiency_kj_per_m": 13.1},
}
"""Table 10 (totals over 100 seeds; distance and energy "for 6 seconds"). Section 4.1's text says 55
hip seeds; the table says 56 (and 56 + 3 + 12 + 29 = 100)."""

FIG7_KNEE_PEAK_HZ = 2.0
"""Section 3.3: "amplitude at 2 [Hz] in Fig. 7(a)" (the compliant walker's knee: impact absorption)."""

FIG12_REGIONS = {
    "hip": "around the centre",
    "knee": "around zero",
    "ankle": "left bottom",
    "torso": "bottom",
}
"""Section 4.2: where each type's best walkers lie in Fig. 12 (energy up, distance right)."""
