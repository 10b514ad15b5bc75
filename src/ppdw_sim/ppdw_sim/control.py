"""Joint controllers of the paper (section 2.5): rhythmic oscillators and compliant joints.

An oscillator is angle-controlled: its target angle is ``amplitude * sin(2 pi t / cycle_s + phase)``.
Contralateral oscillators are in anti-phase (phase pi on the right side) and every oscillator of a
walker shares one cycle. A compliant joint is a spring-damper about angle 0 with ``elasticity``
(N m/rad; the paper writes N/m) and ``viscosity`` (N m s/rad; the paper writes Ns/m).

This module is the one source of truth for the gait: the simulator and the servo gait player both
call :meth:`Gait.targets_rad`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Oscillator:
    """Angle-controlled joint: target(t) = amplitude_rad * sin(2 pi t / cycle_s + phase_rad)."""

    amplitude_rad: float
    cycle_s: float
    phase_rad: float = 0.0

    def target_rad(self, t_s: float) -> float:
        """Target angle at time t_s (rad)."""
        return self.amplitude_rad * math.sin(2.0 * math.pi * t_s / self.cycle_s + self.phase_rad)

    def target_velocity_rad_s(self, t_s: float) -> float:
        """Time derivative of the target angle at t_s (rad/s)."""
        omega = 2.0 * math.pi / self.cycle_s
        return self.amplitude_rad * omega * math.cos(omega * t_s + self.phase_rad)


@dataclass(frozen=True)
class Compliance:
    """Passive spring-damper joint about angle 0."""

    elasticity: float  # N m / rad
    viscosity: float  # N m s / rad

    def torque_nm(self, angle_rad: float, velocity_rad_s: float, inertia_kg_m2: float, dt_s: float) -> float:
        """Spring-damper torque evaluated at the next state ("stable PD", Tan, Liu & Turk 2011).

        tau = -(k (q + h dq) + c dq) / (1 + h c / I + h^2 k / I), with h = dt_s and I the joint's
        effective inertia. It equals the explicit -k q - c dq when h -> 0 and stays bounded for
        stiff k, c where the explicit form diverges at dt = 0.01 s.
        """
        k, c, h, i = self.elasticity, self.viscosity, dt_s, inertia_kg_m2
        return -(k * (angle_rad + h * velocity_rad_s) + c * velocity_rad_s) / (
            1.0 + h * c / i + h * h * k / i
        )


JointController = Oscillator | Compliance


@dataclass(frozen=True)
class Gait:
    """The oscillators of one walker, by joint name; the trajectory every consumer plays."""

    oscillators: dict[str, Oscillator]

    @property
    def joint_names(self) -> list[str]:
        """Names of the actuated joints, in a stable order."""
        return list(self.oscillators)

    @property
    def cycle_s(self) -> float | None:
        """The shared walking cycle (s), or None for a walker without oscillators."""
        cycles = {o.cycle_s for o in self.oscillators.values()}
        return cycles.pop() if len(cycles) == 1 else (min(cycles) if cycles else None)

    def targets_rad(self, t_s: float, amplitude_scale: float = 1.0) -> dict[str, float]:
        """Target angle (rad) of every actuated joint at time t_s, amplitudes scaled."""
        return {n: amplitude_scale * o.target_rad(t_s) for n, o in self.oscillators.items()}

    @classmethod
    def from_controllers(cls, controllers: dict[str, JointController]) -> Gait:
        """The gait of a walker given all its joint controllers (compliant ones are dropped)."""
        return cls({n: c for n, c in controllers.items() if isinstance(c, Oscillator)})


class CompliantSet:
    """All compliant joints of a walker, solved together at the next state (implicit Euler).

    Solves tau = -K (q + h dq') - C dq' with dq' = dq + h A tau, where A is the compliant-joint block
    of the inverse joint-space mass matrix (it couples the joints through the body): the matrix
    form of :meth:`Compliance.torque_nm` (A = 1/I for one joint). Unconditionally stable for any
    K, C >= 0, at the cost of numerical damping when h sqrt(K/I) is large.
    """

    def __init__(self, joints: list[Compliance], dt_s: float) -> None:
        self.dt_s = dt_s
        self.k = np.diag([j.elasticity for j in joints])
        self.b = dt_s * self.k + np.diag([j.viscosity for j in joints])
        self.eye = np.eye(len(joints))

    def torques_nm(
        self, angle_rad: np.ndarray, velocity_rad_s: np.ndarray, inv_mass_block: np.ndarray
    ) -> np.ndarray:
        """Joint torques (N m) for angles, velocities and the inverse-mass block A (1/(kg m^2))."""
        lhs = self.eye + self.dt_s * self.b @ inv_mass_block
        return np.linalg.solve(lhs, -self.k @ angle_rad - self.b @ velocity_rad_s)


def compliant_torques_nm(
    elasticity: np.ndarray,
    viscosity: np.ndarray,
    angle_rad: np.ndarray,
    velocity_rad_s: np.ndarray,
    inv_mass_block: np.ndarray,
    dt_s: float,
) -> np.ndarray:
    """One-shot form of :class:`CompliantSet` (N m)."""
    joints = [Compliance(float(k), float(c)) for k, c in zip(elasticity, viscosity, strict=True)]
    return CompliantSet(joints, dt_s).torques_nm(
        np.asarray(angle_rad), np.asarray(velocity_rad_s), inv_mass_block
    )
