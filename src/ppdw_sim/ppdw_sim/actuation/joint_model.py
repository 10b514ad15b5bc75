"""The compliant joint as physics: F = -k q - c dq, integrated so a spring keeps its energy.

One :class:`CompliantJoints` object per episode holds the walker's compliant joints and, per step,
turns their angles and velocities into pybullet commands: an explicit joint torque plus a
velocity motor (target velocity, force limit) solved by the constraint solver together with
gravity, contacts and every other joint. Which form a joint gets depends on whether the time step
h resolves it, judged with its effective inertia I (kg m^2) in the walker (1 / (M^-1)_jj of the
mass matrix: the inertia the joint's own torque accelerates) and omega = sqrt(k / I):

- resolved spring (omega h <= STIFF_OMEGA_DT): the spring is an explicit torque -k q. pybullet
  updates velocity before position (symplectic Euler), so the undamped oscillator keeps its energy
  (its period is off by less than 1 % at omega h = 0.5);
- unresolved spring (omega h > STIFF_OMEGA_DT): *stiff*. The motor's target is the velocity of an
  implicit Euler step of the spring-damper, v+ = (I dq + h L - h k q) / (I + h c + h^2 k), and its
  force limit is the spring-damper force at that new state |k (q + h v+) + c v+|: deterministic,
  dissipative, and at rest it holds exactly q = L / k;
- the damper (both cases) is a pure brake: a motor with target 0 can only remove energy. Its force
  limit is the implicit damper force c |v_free| / (1 + c h / I), with v_free the velocity the joint
  would reach without it, so a free damper decays as (1 + c h / I)^-n ~ exp(-c t / I) and a loaded
  one creeps at L / c even where c h / I >> 1 (a viscous joint under body weight neither collapses
  nor freezes).

L is the load on the joint from everything else (gravity, contacts, other joints), estimated from
the previous step: L = I (dq_n - dq_{n-1}) / h - (torque applied by the joint model at n-1). At
steady state this estimate is exact whatever I is, so static deflections (q = L / k) and creep
speeds (L / c) are exact; I only shapes transients.

The probe damper (``physics.compliant_damper: probe``) replaces that previous-step estimate by a
measurement (the engine's probe steps, engines/pybullet/probe.py): each joint's free velocity
v_free at the end of a step with the dampers (and stiff springs) off and everything else as
usual, and the response S of the compliant joints' velocities to their torques over the step,
constraints included (h / I on the diagonal for free joints). :meth:`CompliantJoints.implicit_commands`
solves the spring-damper implicitly from them, tau = -(K' q + D v+) with v+ = v_free + S tau
(D = c, + h k where stiff; K' = k where stiff): a joint driven through the body (a swinging
thigh, a servo, the ground) gets c v+, not the cap of its own previous motion.

This module is pure Python and numpy (no pybullet): the episode loop and the ``joint_response``
tool both call :meth:`CompliantJoints.commands` (one code path), the probe damper and the body rig
:meth:`CompliantJoints.implicit_commands`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ppdw_sim.description.control import Compliance

STIFF_OMEGA_DT = 0.5  # omega h above this: the spring is treated as stiff (implicit), see module doc
PROBE_SHARE = 0.2  # probe damper: test torque / a free joint's implicit damper force (probe_torques)
MIN_PROBE_NM = 0.1  # ... and at least this (N m)


@dataclass(frozen=True)
class JointRegime:
    """How the step resolves one compliant joint (for reports and tests)."""

    omega_dt: float  # sqrt(k / I) * h
    damping_dt: float  # c h / I (>= 1: the damper alone would stop the joint within a step)
    stiff: bool  # spring unresolved: implicit stiff form

    @property
    def label(self) -> str:
        """'resolved', 'stiff' or 'viscous' (spring resolved, damper stops the joint within a step)."""
        if self.stiff:
            return "stiff"
        return "viscous" if self.damping_dt >= 1.0 else "resolved"


def regime(joint: Compliance, inertia_kg_m2: float, dt_s: float) -> JointRegime:
    """The regime of a compliant joint of effective inertia inertia_kg_m2 at time step dt_s."""
    if not (inertia_kg_m2 > 0.0 and math.isfinite(inertia_kg_m2)):
        raise ValueError(f"effective inertia must be a positive finite number, got {inertia_kg_m2}")
    omega_dt = math.sqrt(joint.elasticity / inertia_kg_m2) * dt_s
    return JointRegime(omega_dt, joint.viscosity * dt_s / inertia_kg_m2, omega_dt > STIFF_OMEGA_DT)


class CompliantJoints:
    """The compliant joints of one episode: per-step torques and motor commands.

    Call :meth:`commands` once per step with the state read after the previous step and the
    velocity-motor torque pybullet reports for it (joint state index 3); apply the returned
    explicit torques (TORQUE_CONTROL) and velocity motors (VELOCITY_CONTROL), then step.
    """

    def __init__(self, joints: Sequence[Compliance], inertia_kg_m2: Sequence[float], dt_s: float) -> None:
        if len(joints) != len(inertia_kg_m2):
            raise ValueError("one effective inertia per compliant joint is needed")
        if not dt_s > 0.0:
            raise ValueError(f"time step must be > 0, got {dt_s}")
        self.dt_s = float(dt_s)
        self.regimes = [regime(j, i, dt_s) for j, i in zip(joints, inertia_kg_m2, strict=True)]
        h = self.dt_s
        # Per joint: (k, c, I, stiff, 1 / (1 + c h / I), 1 / (I + h c + h^2 k))
        self._params = [
            (j.elasticity, j.viscosity, float(i), r.stiff, 1.0 / (1.0 + r.damping_dt),
             1.0 / (i + h * j.viscosity + h * h * j.elasticity))
            for j, i, r in zip(joints, inertia_kg_m2, self.regimes, strict=True)
        ]  # fmt: skip
        self.free_response = [h / float(i) for i in inertia_kg_m2]  # s of a free joint (rad/s per N m)
        self._v_prev: list[float] | None = None
        self._tau_prev = [0.0] * len(joints)  # explicit torque applied at the previous step (N m)

    def commands(
        self, angle_rad: Sequence[float], velocity_rad_s: Sequence[float], motor_torque_nm: Sequence[float]
    ) -> tuple[list[float], list[float], list[float]]:
        """(explicit torques N m, motor target velocities rad/s, motor force limits N m) for this step.

        motor_torque_nm: the torque each joint's velocity motor applied during the previous step
        (0 before the first step).
        """
        h = self.dt_s
        v_prev = self._v_prev if self._v_prev is not None else velocity_rad_s
        torques, targets, limits = [], [], []
        for p, q, v, v0, tau0, tm in zip(
            self._params, angle_rad, velocity_rad_s, v_prev, self._tau_prev, motor_torque_nm, strict=True
        ):
            k, c, inertia, stiff, brake, implicit = p
            load = inertia * (v - v0) / h - tau0 - tm
            if stiff:
                v_next = (inertia * v + h * load - h * k * q) * implicit
                torques.append(0.0)
                targets.append(v_next)
                limits.append(abs(k * (q + h * v_next) + c * v_next))
            else:
                tau = -k * q
                torques.append(tau)
                targets.append(0.0)
                limits.append(c * abs(v + h * (load + tau) / inertia) * brake)
        self._v_prev = list(velocity_rad_s)
        self._tau_prev = torques
        return torques, targets, limits

    def spring_torques(self, angle_rad: Sequence[float]) -> list[float]:
        """The explicit spring torques (N m) of a step: -k q where the step resolves the spring, 0 where
        it is stiff (the motor of :meth:`implicit_commands` carries a stiff spring)."""
        return [0.0 if p[3] else -p[0] * q for p, q in zip(self._params, angle_rad, strict=True)]

    def probe_torques(self, angle_rad: Sequence[float], free_velocity_rad_s: Sequence[float]) -> list[float]:
        """Test torques (N m) for measuring the joints' response: PROBE_SHARE of the force
        :meth:`implicit_commands` gives a free joint (I from the mass matrix), at least MIN_PROBE_NM,
        opposing v_free: small, so that the contacts and servos keep their state."""
        limits = self.implicit_commands(angle_rad, free_velocity_rad_s)[2]
        return [
            -math.copysign(max(PROBE_SHARE * f, MIN_PROBE_NM), v)
            for f, v in zip(limits, free_velocity_rad_s, strict=True)
        ]

    def implicit_commands(
        self,
        angle_rad: Sequence[float],
        free_velocity_rad_s: Sequence[float],
        response: np.ndarray | None = None,
    ) -> tuple[list[float], list[float], list[float]]:
        """(explicit torques N m, motor target velocities rad/s, motor force limits N m) of the probe damper.

        free_velocity_rad_s: each joint's velocity at the end of a step with every damper off and
        every stiff spring off (the resolved springs' :meth:`spring_torques` and every other force
        on); response: S, S[i, j] the velocity change of joint i (rad/s) per N m of torque on joint
        j over the step, as measured in the walker (default: diagonal h / I, free joints). Solves
        tau = -(K' q + D v+), v+ = v_free + S tau: v+ = (1 + S D)^-1 (v_free - S K' q), D = c
        (+ h k where stiff), K' = k where stiff (else 0). A resolved joint gets its explicit spring
        and a brake (target 0) limited to |tau|; a stiff joint a motor toward v+ limited to |tau|.
        """
        h, n = self.dt_s, len(self._params)
        k = np.array([p[0] for p in self._params])
        stiff = np.array([p[3] for p in self._params], dtype=bool)
        d = np.array([p[1] for p in self._params]) + np.where(stiff, h * k, 0.0)
        k_stiff = np.where(stiff, k, 0.0)
        q = np.asarray(angle_rad, dtype=float)
        s = np.diag(self.free_response) if response is None else np.asarray(response, dtype=float)
        v_next = np.linalg.solve(
            np.eye(n) + s * d, np.asarray(free_velocity_rad_s, dtype=float) - s @ (k_stiff * q)
        )
        tau = -(k_stiff * q + d * v_next)
        torques = [0.0 if st else float(-kj * qj) for st, kj, qj in zip(stiff, k, q, strict=True)]
        targets = [float(v) if st else 0.0 for st, v in zip(stiff, v_next, strict=True)]
        return torques, targets, [float(x) for x in np.abs(tau)]
