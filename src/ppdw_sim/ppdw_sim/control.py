"""Joint controllers of the paper (section 2.5): rhythmic oscillators and compliant joints.

An oscillator is angle-controlled: its target angle is ``amplitude * sin(2 pi t / cycle_s + phase)``.
Contralateral oscillators are in anti-phase (phase pi on the right side) and every oscillator of a
walker shares one cycle. A compliant joint is a spring-damper about angle 0 with ``elasticity``
(N m/rad; the paper writes N/m) and ``viscosity`` (N m s/rad; the paper writes Ns/m), applied as
a torque-limited velocity motor (:meth:`Compliance.motor_command`) so it stays stable from 1e-2
to 1e4 at dt = 0.01 s and still carries static loads.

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

    def motor_command(self, angle_rad: float, velocity_rad_s: float, dt_s: float) -> tuple[float, float]:
        """(target velocity rad/s, torque limit N m) for a velocity motor solved by the physics engine.

        The spring-damper torque F = -k q - c dq is applied through the constraint solver, which
        knows every other force on the body (gravity, contacts, other joints), so loads are met
        exactly up to |F| and a stiff joint holds its static deflection q = load / k. The motor
        drives toward a target it may not pass within one step, which keeps it stable at any k, c:
        when F opposes the motion the target is 0 (F may stop the joint, never reverse it within
        a step); otherwise the target is -q / dt (F may bring the joint back to 0, never past it).
        """
        force = self.force_nm(angle_rad, velocity_rad_s)
        target = 0.0 if force * velocity_rad_s < 0.0 else -angle_rad / dt_s
        return target, abs(force)


JointController = Oscillator | Compliance


def compliant_motor_commands(
    joints: list[Compliance], angle_rad: list[float], velocity_rad_s: list[float], dt_s: float
) -> tuple[list[float], list[float]]:
    """Target velocities (rad/s) and torque limits (N m) of several compliant joints
    (:meth:`Compliance.motor_command` for each)."""
    targets, limits = [], []
    for joint, q, dq in zip(joints, angle_rad, velocity_rad_s, strict=True):
        target, limit = joint.motor_command(q, dq, dt_s)
        targets.append(target)
        limits.append(limit)
    return targets, limits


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
