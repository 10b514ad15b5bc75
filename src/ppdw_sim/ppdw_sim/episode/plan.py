"""The episode plan: what is commanded when, decided before the first step (engine-neutral).

Per step k = 1 .. steps (t = k dt is the step's end):

- command latency (a perturbed condition's ``latency_steps`` n): step k plays Gait time (k - n) dt;
  for k <= n the actuated joints hold the target of t = 0 at zero target velocity;
- the RC servo (an ``actuator:`` block): the target of the last pulse at or before the delayed
  command time (:meth:`ppdw_sim.actuation.servo_model.ServoJoints.step_targets_rad`);
- a push (step k, impulse J N s): the force J / dt on the root link's centre of mass during step k.

Each engine turns the plan into its own commands (pybullet's motors, MuJoCo's servo constraint).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ppdw_sim.actuation.servo_model import ServoLimits
from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.control import Compliance, Oscillator
from ppdw_sim.experiment.config import ExperimentConfig


@dataclass
class EpisodePlan:
    """One episode's steps, time step, latency, push, and its walker's controllers in joint order."""

    spec: WalkerSpec
    config: ExperimentConfig
    latency_steps: int = 0
    push: tuple[int, np.ndarray] | None = None
    steps: int = field(init=False)
    dt_s: float = field(init=False)

    def __post_init__(self) -> None:
        if int(self.latency_steps) != self.latency_steps or self.latency_steps < 0:
            raise ValueError(f"latency_steps must be an integer >= 0, got {self.latency_steps!r}")
        self.latency_steps = int(self.latency_steps)
        self.dt_s = self.config.physics.timestep_s
        self.steps = int(round(self.config.duration_s / self.dt_s))

    @property
    def oscillator_positions(self) -> list[int]:
        """Indices (in spec.movable_joints order) of the actuated joints."""
        return [k for k, j in enumerate(self.spec.movable_joints) if isinstance(j.controller, Oscillator)]

    @property
    def compliant_positions(self) -> list[int]:
        """Indices (in spec.movable_joints order) of the compliant joints."""
        return [k for k, j in enumerate(self.spec.movable_joints) if isinstance(j.controller, Compliance)]

    @property
    def oscillators(self) -> list[Oscillator]:
        """The actuated joints' oscillators, in joint order."""
        joints = self.spec.movable_joints
        return [joints[k].controller for k in self.oscillator_positions]

    @property
    def hold_rad(self) -> list[float]:
        """The targets held while the first delayed command has not arrived (their t = 0 targets)."""
        return [o.target_rad(0.0) for o in self.oscillators]

    @property
    def servo_limits(self) -> ServoLimits | None:
        """The configured RC servo, or None for the ideal position servo."""
        return ServoLimits.from_config(self.config)

    def is_held(self, step: int) -> bool:
        """Whether step k still holds the first target (k <= latency_steps)."""
        return step <= self.latency_steps

    def command_time_s(self, step: int) -> float:
        """Gait time (s) step k commands: (k - latency_steps) dt (the step's end without latency)."""
        return (step - self.latency_steps) * self.dt_s

    def command_times_s(self) -> np.ndarray:
        """command_time_s of every step 1 .. steps, as one array (s)."""
        return (np.arange(1, self.steps + 1) - self.latency_steps) * self.dt_s

    @property
    def push_step(self) -> int:
        """The step whose integration gets the push (-1: none)."""
        return -1 if self.push is None else int(self.push[0])

    @property
    def push_force_n(self) -> np.ndarray | None:
        """The push's force (N, world frame) during its step: impulse / dt; None without a push."""
        return None if self.push is None else np.asarray(self.push[1], dtype=float) / self.dt_s
