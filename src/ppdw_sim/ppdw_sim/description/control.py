"""Joint controllers of the paper (section 2.5): rhythmic oscillators and compliant joints.

An oscillator is angle-controlled: its target angle is ``amplitude * sin(2 pi t / cycle_s + phase)``.
Contralateral oscillators are in anti-phase (phase pi on the right side) and every oscillator of a
walker shares one cycle. A compliant joint is a spring-damper about angle 0 with ``elasticity``
(N m/rad; the paper writes N/m) and ``viscosity`` (N m s/rad; the paper writes Ns/m); how the
physics engine integrates it lives in :mod:`ppdw_sim.actuation.joint_model`.

This module is the one source of truth for the gait: the simulator and the servo gait player both
call :meth:`Gait.targets_rad`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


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

    def force_nm(self, angle_rad: float, velocity_rad_s: float) -> float:
        """The spring-damper torque -elasticity * angle - viscosity * velocity (N m)."""
        return -self.elasticity * angle_rad - self.viscosity * velocity_rad_s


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
