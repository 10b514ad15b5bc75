"""The RC servo as the actuated joint (issue 11): a DC motor's torque-speed line and a position loop.

Per joint and step (h = physics.timestep_s), from the config's ``actuator:`` block and the limits
physics.oscillator_torque_limit_nm (stall torque tau_s) and oscillator_speed_limit_rad_s (no-load
speed w0) it defaults to:

- the command: the RC pulse carries a new target every pulse_period_s; between pulses the servo
  holds the last one (:meth:`ServoJoints.command_time_s`);
- the position loop: target speed v* = clip(error / response_time_s, -w0, w0), 0 inside the
  deadband (the servo holds);
- the motor: torque toward v* of at most the torque-speed line tau_s (1 - d w / w0) at the
  step's end speed w (d = +-1 the torque's direction; at most tau_s when braking). pybullet applies
  it as a velocity motor (target v*, force limit); the line is taken at the end-of-step speed,
  implicitly, w+ = w_free + h F / I, so F = tau_s (1 - d w_free / w0) / (1 + h tau_s / (I w0)),
  with w_free = w + h L / I the speed without the motor, L the load from everything else
  estimated from the previous step (as joint_model does: exact at steady state, I only shapes
  transients). An explicit line (F from w) oscillates once h tau_s / (I w0) > 2, which a 0.3 kg
  torso on an MG996R reaches at h = 0.01 s.

So under a steady load L the joint runs at w0 (1 - L / tau_s), and a load above tau_s back-drives
it. Pure Python: the episode and the tests call :meth:`ServoJoints.commands`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ppdw_sim.description.control import Oscillator
from ppdw_sim.experiment.config import ExperimentConfig


@dataclass(frozen=True)
class ServoLimits:
    """One servo's numbers (N m, rad/s, s, rad)."""

    stall_torque_nm: float
    no_load_speed_rad_s: float
    response_time_s: float
    deadband_rad: float
    pulse_period_s: float

    @classmethod
    def from_config(cls, config: ExperimentConfig) -> ServoLimits | None:
        """The configured servo, or None for the ideal motor (no actuator block)."""
        a, p = config.actuator, config.physics
        if not a.is_servo:
            return None
        return cls(
            p.oscillator_torque_limit_nm,
            p.oscillator_speed_limit_rad_s,
            a.response_time_s,
            a.deadband_rad,
            a.pulse_period_s,
        )

    def target_speed_rad_s(self, error_rad: float) -> float:
        """The position loop's target speed for a position error (rad/s)."""
        if abs(error_rad) <= self.deadband_rad:
            return 0.0
        w0 = self.no_load_speed_rad_s
        return min(w0, max(-w0, error_rad / self.response_time_s))

    def torque_line_nm(self, speed_rad_s: float, direction: float) -> float:
        """Torque (N m, >= 0) the motor gives in `direction` (+-1) at a joint speed: the DC line."""
        frac = 1.0 - direction * speed_rad_s / self.no_load_speed_rad_s
        return self.stall_torque_nm * min(1.0, max(0.0, frac))


class ServoJoints:
    """The servo-driven joints of one episode: per-step velocity-motor commands (module doc)."""

    def __init__(self, limits: ServoLimits, inertia_kg_m2: Sequence[float], dt_s: float) -> None:
        if not dt_s > 0.0:
            raise ValueError(f"time step must be > 0, got {dt_s}")
        for i in inertia_kg_m2:
            if not (i > 0.0 and math.isfinite(i)):
                raise ValueError(f"effective inertia must be a positive finite number, got {i}")
        self.limits = limits
        self.dt_s = float(dt_s)
        self.inertia = [float(i) for i in inertia_kg_m2]
        self._v_prev: list[float] | None = None

    def command_time_s(self, t_s: float) -> float:
        """Time of the last pulse at or before t_s: the target the servo is holding (s)."""
        period = self.limits.pulse_period_s
        return math.floor(t_s / period + 1e-9) * period

    def step_targets_rad(
        self, oscillators: Sequence[Oscillator], hold_rad: Sequence[float], step: int, latency_steps: int
    ) -> list[float]:
        """The targets (rad) the servos hold during step k (1-based): the oscillators' at the last
        pulse at or before (k - latency_steps) dt; ``hold_rad`` (their t = 0 targets) until the first
        delayed command arrives (k <= latency_steps)."""
        if step <= latency_steps:
            return list(hold_rad)
        t_cmd = self.command_time_s((step - latency_steps) * self.dt_s)
        return [o.target_rad(t_cmd) for o in oscillators]

    def commands(
        self, target_rad: Sequence[float], angle_rad: Sequence[float], velocity_rad_s: Sequence[float],
        motor_torque_nm: Sequence[float],
    ) -> tuple[list[float], list[float]]:  # fmt: skip
        """(motor target velocities rad/s, force limits N m) for this step.

        motor_torque_nm: the torque each servo's motor applied during the previous step (0 first).
        """
        lim, h = self.limits, self.dt_s
        w0, tau_s = lim.no_load_speed_rad_s, lim.stall_torque_nm
        v_prev = self._v_prev if self._v_prev is not None else velocity_rad_s
        speeds, forces = [], []
        for q_star, q, v, v0, tm, inertia in zip(
            target_rad, angle_rad, velocity_rad_s, v_prev, motor_torque_nm, self.inertia, strict=True
        ):
            load = inertia * (v - v0) / h - tm
            v_free = v + h * load / inertia
            v_star = lim.target_speed_rad_s(q_star - q)
            d = 1.0 if v_star >= v_free else -1.0
            line = tau_s * (1.0 - d * v_free / w0) / (1.0 + h * tau_s / (inertia * w0))
            speeds.append(v_star)
            forces.append(min(tau_s, max(0.0, line)))
        self._v_prev = list(velocity_rad_s)
        return speeds, forces
