"""Do the compliant joints' dampers deliver c v? The cross-engine check's finding, per best walker.

A spring-damper joint applies tau = -(k q + c v) (implicit Euler: at the step's end state). In
pybullet the damper is a velocity motor braking toward 0 whose force is capped at the implicit
damper force of the joint's own motion and load (docs/model.md, joint_model.py); when the body
drives the joint harder than that estimate the brake slips at its cap and delivers less than c v.
Per seed's best walker, every compliant joint is re-simulated and the steps where it moves (|v| >=
MOVING_RAD_S and c |v| >= MIN_DAMPER_NM) are counted, with those where the applied torque minus
the spring part is below WEAK_SHARE of c |v|. MuJoCo damps implicitly in the full mass matrix (no
cap), and its per-step torque output is the explicit -c v, so the check applies to pybullet runs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ppdw_sim.description.control import Compliance
from ppdw_sim.engines import get_engine

from ppdw_evolve.report import data
from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.sim import joint_record

MOVING_RAD_S = 0.5  # a joint this fast is moving
MIN_DAMPER_NM = 5.0  # ... and its damper should push with at least this much
WEAK_SHARE = 0.5  # "slips": the applied damper torque is below this share of c |v|
HEAD = ["seed", "fitness (m)", "compliant joints (Ce N m/rad, Cv N m s/rad)", "moving steps",
        "damper below half of c v (% of moving steps)", "median applied / (c v)"]  # fmt: skip


@dataclass(frozen=True)
class Shortfall:
    """Moving steps of a joint, how many had a weak damper, and the median applied / (c |v|)."""

    moving: int
    weak: int
    median_ratio: float | None


def damper_shortfall(
    q_rad: np.ndarray, v_rad_s: np.ndarray, tau_nm: np.ndarray, elasticity: float, viscosity: float
) -> Shortfall:
    """Per step (end state): the damper's applied torque |tau + k q| against c |v| where moving."""
    q, v, tau = (np.asarray(x, dtype=float) for x in (q_rad, v_rad_s, tau_nm))
    want = viscosity * np.abs(v)
    moving = (np.abs(v) >= MOVING_RAD_S) & (want >= MIN_DAMPER_NM)
    if not moving.any():
        return Shortfall(0, 0, None)
    ratio = np.abs(tau[moving] + elasticity * q[moving]) / want[moving]
    return Shortfall(int(moving.sum()), int((ratio < WEAK_SHARE).sum()), float(np.median(ratio)))


def walker_shortfall(w: data.Walker, run: data.RunData) -> tuple[list[str], Shortfall]:
    """Re-simulate one walker; its compliant joints (label) and their pooled shortfall."""
    joints = [(i, j) for i, j in enumerate(w.spec.movable_joints) if isinstance(j.controller, Compliance)]
    rec = joint_record(w.spec, run.config)  # the walk the other sections re-simulated
    q, v, tau = rec.q_rad[1:], rec.v_rad_s[1:], rec.tau_nm[1:]
    moving = weak = 0
    ratios: list[float] = []
    for i, j in joints:
        s = damper_shortfall(q[:, i], v[:, i], tau[:, i], j.controller.elasticity, j.controller.viscosity)
        moving, weak = moving + s.moving, weak + s.weak
        if s.median_ratio is not None:
            ratios.append(s.median_ratio)
    labels = [
        f"{j.name} ({md.sci(j.controller.elasticity)}, {md.sci(j.controller.viscosity)})" for _, j in joints
    ]
    return labels, Shortfall(moving, weak, float(np.median(ratios)) if ratios else None)


def section(run: data.RunData) -> list[str]:
    """The report section (Markdown lines)."""
    head = ["## Compliant joints: do the dampers deliver c v?", ""]
    if not get_engine(run.config.physics.engine).damper_is_capped_brake:
        return head + [
            f"Not measured in {run.config.physics.engine}: it damps joints implicitly in the full mass "
            "matrix (no force cap), and its per-step torque output is the explicit -c v.",
            "",
        ]
    rows, moving, weak = [], 0, 0
    for w in sorted(run.walkers, key=lambda w: w.seed):
        if not any(isinstance(j.controller, Compliance) for j in w.spec.movable_joints):
            continue
        labels, s = walker_shortfall(w, run)
        moving, weak = moving + s.moving, weak + s.weak
        share = None if not s.moving else 100.0 * s.weak / s.moving
        rows.append([str(w.seed), md.fmt(w.fitness), ", ".join(labels), str(s.moving), md.fmt(share),
                     md.fmt(s.median_ratio)])  # fmt: skip
    intro = (
        "Every seed's best walker with compliant joints, re-simulated: the steps where a compliant joint moves "
        f"(|v| >= {MOVING_RAD_S:g} rad/s and c|v| >= {MIN_DAMPER_NM:g} N m) and how often its damper applied "
        f"less than {WEAK_SHARE:.0%} of the c|v| a spring-damper would (pybullet's damper is a brake whose force "
        "is capped at the implicit damper force of the joint's own motion and load; driven through the body, "
        "it slips at that cap). A walker whose dampers slip often moves its 'viscous' joints more freely than "
        "its genes say, which another engine does not reproduce (robustness: other engine). For a stiff spring "
        "(one the time step does not resolve) the implicit form adds h k v, so the ratio can exceed 1."
    )
    if not rows:
        return head + [intro, "", "None of this run's best walkers has a compliant joint.", ""]
    total = f"All: {weak} of {moving} moving steps ({100.0 * weak / max(moving, 1):.0f} %) got less than half of c|v|."
    return head + [intro, "", md.table(HEAD, rows), "", total, ""]
