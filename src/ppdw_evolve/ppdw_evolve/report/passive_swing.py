"""Section 3.3's question for every best walker with a compliant knee: does it swing without a motor?

The paper reads its compliant walker's knee as moved by the other joints' oscillators
(self-regulation: the knee swings at the walking frequency 1/T) and its 2 Hz component as ground
impact absorption (self-stabilization; with the paper's cycles of ~1 s, 2 Hz is also twice the
walking frequency, one knee flexion per foot impact). Per walker whose knee set is compliant, the
knee angle is re-simulated and its swing, dominant frequency and DFT amplitudes at 1/T, 2/T and
2 Hz are tabulated.

For single-actuator runs the same for the hips (section 4.1: the paper's torso walker turns its
torso's lateral sway into sagittal swing of highly compliant hips): each compliant hip set's swing,
dominant frequency and how sagittal its evolved axis is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ppdw_sim.description.control import Compliance

from ppdw_evolve.report import data, paper
from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.selection import KNEE_SET
from ppdw_evolve.report.sim import (
    amplitude_at,
    dominant_frequency_hz,
    joint_record,
    record_trajectory,
    settled_swing,
    spectrum,
)

HEAD = [
    "seed", "fitness (m)", "knee Ce (N m/rad)", "knee Cv (N m s/rad)", "class",
    "swing after 1 s (deg, half peak-to-peak)", "dominant frequency (Hz)", "1/T (Hz)",
    "dominant x T", "DFT at 1/T (deg)", "DFT at 2/T (deg)", "DFT at 2 Hz (deg)",
]  # fmt: skip


def knee_rows(run: data.RunData) -> list[list[str]]:
    """One row per best walker (plausible ones, by seed) whose knee set is compliant."""
    rows = []
    for w in sorted(run.walkers, key=lambda w: w.seed):
        knee = w.compliant_sets.get(KNEE_SET)
        if knee is None or not w.plausible_walker:
            continue
        t = record_trajectory(w.spec, run.config, f"seed {w.seed}")
        name = next((j for j in t.angles_rad if j.startswith(KNEE_SET)), None)
        if name is None:
            continue
        x = t.angles_rad[name]
        deg = np.degrees(x)
        f, a = spectrum(t.t_s, deg)
        walk_hz = 1.0 / t.cycle_s if t.cycle_s else None
        dom = dominant_frequency_hz(t.t_s, x)
        rows.append([
            str(w.seed), md.fmt(w.fitness), md.sci(knee.elasticity), md.sci(knee.viscosity),
            data.classify_compliance(knee.elasticity, knee.viscosity),
            md.fmt(settled_swing(t.t_s, deg)), md.fmt(dom),
            md.fmt(walk_hz), md.fmt(None if dom is None or walk_hz is None else dom / walk_hz),
            md.fmt(amplitude_at(f, a, walk_hz)), md.fmt(amplitude_at(f, a, None if walk_hz is None else 2 * walk_hz)),
            md.fmt(amplitude_at(f, a, paper.FIG7_KNEE_PEAK_HZ)),
        ])  # fmt: skip
    return rows


def section(run: data.RunData) -> list[str]:
    """The report section (Markdown lines)."""
    head = ["## Compliant knees: passive swing (section 3.3)", ""]
    if not run.walkers or not any(KNEE_SET in data.joint_sets(w.spec) for w in run.walkers):
        return head + [f"Not applicable: the `{run.body}` body has no knee.", ""]
    rows = knee_rows(run)
    intro = (
        "Every seed's best walker (completed, not an exploit) whose knee set is compliant, its left knee "
        "re-simulated: no motor drives it, so any swing is passive. 'dominant x T' = 1: the knee moves at the "
        "walking frequency (the paper's self-regulation); 2: once per foot impact (the paper's 2 Hz component "
        "with its ~1 s cycles, read as impact absorption)."
    )
    return _table_section(head, intro, HEAD, rows, "knee")


HIP_JOINTS = {"upper_hip": "upper_hip", "lower_hip": "lower_hip_l"}
"""The hip sets and the joint of each that is re-simulated (the centre joint; the left leg's)."""
HIP_HEAD = [
    "seed", "actuated", "fitness (m)", "hip set", "Ce (N m/rad)", "Cv (N m s/rad)", "class",
    "axis: sagittal share |a_y|", "swing after 1 s (deg)", "dominant frequency (Hz)", "dominant x T",
    "DFT at 1/T (deg)",
]  # fmt: skip


@dataclass(frozen=True)
class HipSwing:
    """One compliant hip set of a best walker, re-simulated (its centre or left joint)."""

    seed: int
    actuated: str
    fitness: float
    hip_set: str
    compliance: Compliance
    sagittal_share: float  # |a_y| of the hip's unit axis (1: pure pitch)
    swing_deg: float | None  # half peak-to-peak after 1 s
    dominant_hz: float | None
    walk_hz: float | None  # 1 / T
    dft_at_walk_deg: float | None

    @property
    def compliance_class(self) -> str:
        return data.classify_compliance(self.compliance.elasticity, self.compliance.viscosity)

    @property
    def dominant_x_t(self) -> float | None:
        if self.dominant_hz is None or self.walk_hz is None:
            return None
        return self.dominant_hz / self.walk_hz


def hip_swings(run: data.RunData) -> list[HipSwing]:
    """Every compliant hip set of each best walker (plausible ones, by seed)."""
    out = []
    for w in sorted(run.walkers, key=lambda w: w.seed):
        sets = {s: c for s, c in w.compliant_sets.items() if s in HIP_JOINTS}
        if not sets or not w.plausible_walker:
            continue
        rec = joint_record(w.spec, run.config)
        cycle = w.spec.gait.cycle_s
        walk_hz = 1.0 / cycle if cycle else None
        for s, c in sets.items():
            name = HIP_JOINTS[s]
            if name not in rec.names:
                continue
            joint = next(j for j in w.spec.movable_joints if j.name == name)
            x = rec.q_rad[:, rec.names.index(name)]
            deg = np.degrees(x)
            f, a = spectrum(rec.t_s, deg)
            out.append(HipSwing(
                w.seed, w.actuated_type, w.fitness, s, c, abs(float(joint.axis[1])), settled_swing(rec.t_s, deg),
                dominant_frequency_hz(rec.t_s, x), walk_hz, amplitude_at(f, a, walk_hz),
            ))  # fmt: skip
    return out


def hip_rows(swings: list[HipSwing]) -> list[list[str]]:
    """The hip table's rows."""
    return [
        [str(h.seed), h.actuated, md.fmt(h.fitness), h.hip_set, md.sci(h.compliance.elasticity),
         md.sci(h.compliance.viscosity), h.compliance_class, md.fmt(h.sagittal_share), md.fmt(h.swing_deg),
         md.fmt(h.dominant_hz), md.fmt(h.dominant_x_t), md.fmt(h.dft_at_walk_deg)]
        for h in swings
    ]  # fmt: skip


SAGITTAL_MIN_SHARE = 0.7
"""A hip axis is sagittal if |a_y| >= this (within ~45 deg of pure pitch)."""
SWING_MIN_DEG = 5.0
"""A hip swings if its half peak-to-peak after 1 s is at least this."""
WALK_BAND = (0.8, 1.25)
"""... at the walking frequency if its dominant frequency x T lies in this band."""
TORSO_PATTERN_HEAD = [
    "seed", "fitness (m)", "swinging sagittal compliant hip (free or suspension)", "knee class",
    "ankle class", "moves as the paper's torso walker",
]  # fmt: skip


def _paper_hip(h: HipSwing) -> bool:
    """High compliance for sagittal rotation, swinging at the walking frequency (module constants)."""
    k = h.dominant_x_t
    return (
        h.compliance_class in ("free", "suspension")
        and h.sagittal_share >= SAGITTAL_MIN_SHARE
        and h.swing_deg is not None
        and h.swing_deg >= SWING_MIN_DEG
        and k is not None
        and WALK_BAND[0] <= k <= WALK_BAND[1]
    )


def torso_pattern_rows(run: data.RunData, swings: list[HipSwing]) -> list[list[str]]:
    """Per torso-actuated best walker (plausible, by seed): does it have the paper's physical features
    (section 4.1, feature 3: high compliance at the hip for sagittal rotation, low at knee and ankle)?"""
    rows = []
    for w in sorted(run.walkers, key=lambda w: w.seed):
        if w.actuated_type != "torso" or not w.plausible_walker:
            continue
        hips = [h.hip_set for h in swings if h.seed == w.seed and _paper_hip(h)]
        classes = {
            s: data.classify_compliance(c.elasticity, c.viscosity)
            for s, c in w.compliant_sets.items()
            if s in ("knee", "ankle")
        }
        stiff = all(classes.get(s) == "fixed" for s in ("knee", "ankle"))
        rows.append([
            str(w.seed), md.fmt(w.fitness), ", ".join(hips) or "none", classes.get("knee", "-"),
            classes.get("ankle", "-"), "yes" if hips and stiff else "no",
        ])  # fmt: skip
    return rows


def hip_section(run: data.RunData) -> list[str]:
    """Passive hips of single-actuator walkers (the paper's torso walker: a compliant hip turns the torso's
    lateral sway into sagittal leg swing). Only for runs whose best walkers can have compliant hips."""
    if run.body != data.SINGLE_ACTUATOR_BODY:
        return []
    head = ["## Compliant hips: passive swing (section 4.1)", ""]
    swings = hip_swings(run)
    rows = hip_rows(swings)
    intro = (
        "Every seed's best walker (completed, not an exploit) whose hip sets are compliant (every type but "
        "hip), each compliant hip re-simulated. The paper's torso walker has a highly compliant hip for "
        "sagittal rotation and stiffer knee and ankle: its torso's lateral oscillation becomes sagittal hip "
        "swing. 'sagittal share' = |y component| of the hip's unit axis (1: pure pitch, sagittal); "
        "'dominant x T' = 1: the hip swings at the walking frequency."
    )
    lines = _table_section(head, intro, HIP_HEAD, rows, "hip")
    pattern = torso_pattern_rows(run, swings)
    if not pattern:
        return lines
    n = sum(r[-1] == "yes" for r in pattern)
    return lines + [
        "**The paper's torso walker, feature by feature** (section 4.1's feature 3: high compliance at the "
        "hip for sagittal rotation, low compliance at knee and ankle, so thigh and shin act as one link). "
        f"Per torso-actuated best walker: a hip set counts if it is free or suspension, its axis is sagittal "
        f"(|a_y| >= {SAGITTAL_MIN_SHARE:g}) and it swings at least {SWING_MIN_DEG:g} deg at the walking "
        f"frequency (dominant x T in [{WALK_BAND[0]:g}, {WALK_BAND[1]:g}]); knee and ankle count as low "
        f"compliance if fixed. **{n} of {len(pattern)}** torso walkers move that way.",
        "",
        md.table(TORSO_PATTERN_HEAD, pattern),
        "",
    ]


def _table_section(
    head: list[str], intro: str, columns: list[str], rows: list[list[str]], joint: str
) -> list[str]:
    """A section's lines: its heading, the intro, then the table or the line saying no walker has one."""
    if not rows:
        return head + [intro, "", f"None of this run's best walkers has a compliant {joint}.", ""]
    return head + [intro, "", md.table(columns, rows), ""]
