"""Figs. 6 and 7 (section 3.3): hip and knee angles and their spectra of the compliant walker and the
active-only walker, with a table of each joint's swing, dominant frequency and 2 Hz amplitude.

The compliant walker is the best one whose knee is compliant (the paper's is), free or suspension
before fixed (selection.best_compliant_knee); when no walker has a compliant knee the best walker
with any compliant joint is shown and the caption says its knee is an oscillator, so its knee
spectrum cannot show passive knee swing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from ppdw_sim.description.control import Oscillator

from ppdw_evolve.report import data, paper, selection
from ppdw_evolve.report import figures as figs
from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.sim import (
    amplitude_at,
    dominant_frequency_hz,
    plotted_joints,
    record_trajectory,
    settled_swing,
    spectrum,
)


def section(run: data.RunData, active_run: data.RunData | None, out: Path) -> list[str]:
    """The Figs. 6-7 section (re-simulates the two walkers; writes fig6_angles.png and fig7_spectra.png)."""
    head = ["## Figs. 6 and 7: hip and knee angles and their spectra", ""]
    if not run.walkers or not plotted_joints(run.walkers[0].spec):
        return head + [f"Not applicable: the `{run.body}` body has no hip/knee joint.", ""]
    compliant, knee_compliant = selection.best_compliant_knee(run.walkers)
    pairs = [("compliant walker", compliant, run)]
    active_src = active_run if active_run is not None else run
    pairs.append(("active-only walker", selection.best_active(active_src.walkers), active_src))
    trajs, used, notes = [], [], []
    for label, w, src in pairs:
        if w is None:
            hint = "" if active_run is not None else " (give an `exp1b_active_only` run with `--active-db`)"
            notes.append(f"- {label}: none in this run{hint}.")
            continue
        name = f"{label} (seed {w.seed}, {w.actuated_type} actuated, fitness {w.fitness:.2f} m)"
        trajs.append(record_trajectory(w.spec, src.config, name))
        used.append(w)
        unfinished = "" if src.complete else " That run is still in progress: this is its best walker so far."
        notes.append(f"- {label}: seed {w.seed} of `{src.info['config_name']}` ({src.config.duration_s:g} s "
                     f"episodes), {w.status}, fitness {w.fitness:.2f} m.{unfinished}")  # fmt: skip
    if not trajs:
        return head + notes + [""]
    figs.fig6_angles(trajs, out / "fig6_angles.png")
    figs.fig7_spectra(trajs, out / "fig7_spectra.png")
    rows = []
    for t, w in zip(trajs, used, strict=True):
        controllers = w.spec.controllers
        for joint, x in t.angles_rad.items():
            f, a = spectrum(t.t_s, np.degrees(x))
            at2 = md.fmt(amplitude_at(f, a, paper.FIG7_KNEE_PEAK_HZ))
            osc = None if not t.cycle_s else 1.0 / t.cycle_s
            swing = md.fmt(settled_swing(t.t_s, np.degrees(x)))
            kind = "oscillator" if isinstance(controllers.get(joint), Oscillator) else "compliant"
            rows.append([t.label.split(" (")[0], joint, kind, swing, md.fmt(dominant_frequency_hz(t.t_s, x)),
                         md.fmt(osc), at2])  # fmt: skip
    head6 = [
        "walker",
        "joint",
        "joint is",
        "swing after 1 s (deg, half peak-to-peak)",
        "dominant frequency (Hz)",
        "oscillator frequency 1/T (Hz)",
        "DFT amplitude at 2 Hz (deg)",
    ]
    if compliant is None:
        caption = "No walker of this run has a compliant joint."
    elif knee_compliant:
        knee, cls = compliant.compliant_sets[selection.KNEE_SET], selection.knee_class(compliant)
        caption = (
            f"The compliant walker (seed {compliant.seed}) is the best walker whose knee is compliant, as "
            f"the paper's is, so its knee moves only as the body and ground move it. Its knee is {cls} "
            f"(Table 8: Ce {knee.elasticity:.3g} N m/rad, Cv {knee.viscosity:.3g} N m s/rad)"
            + (
                "; no walker of this run has a free or suspension knee that completed its nominal episode. "
                "A fixed knee is stiff (Ce > 100) or heavily damped (Cv >= 10), so it swings less than a free "
                "knee would."
                if cls == "fixed"
                else "; a free or suspension knee is preferred to a fixed one, which is stiff or heavily damped."
            )
        )
    else:
        caption = (
            f"**No walker of this run has a compliant knee**: the compliant walker shown (seed "
            f"{compliant.seed}) drives its knee with an oscillator, so its knee spectrum (and any 2 Hz "
            "component in it) is not the paper's passive knee."
        )
    return head + notes + [
        "", md.image("fig6_angles.png", "Fig. 6"), "", md.image("fig7_spectra.png", "Fig. 7"), "", caption, "",
        md.table(head6, rows), "",
        "The paper (section 3.3) reads the compliant walker's knee as driven by the other joints' "
        "oscillators (self-regulation) and its 2 Hz component as impact absorption (self-stabilization).", "",
    ]  # fmt: skip
