"""Section 3.3's question for every best walker with a compliant knee: does it swing without a motor?

The paper reads its compliant walker's knee as moved by the other joints' oscillators
(self-regulation: the knee swings at the walking frequency 1/T) and its 2 Hz component as ground
impact absorption (self-stabilization; with the paper's cycles of ~1 s, 2 Hz is also twice the
walking frequency, one knee flexion per foot impact). Per walker whose knee set is compliant, the
knee angle is re-simulated and its swing, dominant frequency and DFT amplitudes at 1/T, 2/T and
2 Hz are tabulated.
"""

from __future__ import annotations

import numpy as np

from ppdw_evolve.report import data, paper
from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.sim import (
    amplitude_at,
    dominant_frequency_hz,
    record_trajectory,
    settled_swing,
    spectrum,
)

KNEE_SET = "knee"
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
    if not rows:
        return head + [intro, "", "None of this run's best walkers has a compliant knee.", ""]
    return head + [intro, "", md.table(HEAD, rows), ""]
