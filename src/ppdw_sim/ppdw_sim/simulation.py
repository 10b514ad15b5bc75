"""One evaluation of a walker (sections 2.2 and 2.6): the one episode loop, for every engine.

The flow: walker description (description/) -> episode plan (episode/plan.py) -> engine session
(engines/, chosen by physics.engine from the registry) -> trace (episode/trace.py) -> termination
rules (episode/rules.py) -> result (episode/outcome.py). The engine runs steps in chunks and fills
the trace; the rules end the episode at the first step that ends it (rows an engine ran beyond it
are ignored), so the result is that of checking after every step.

What each engine commands per step: engines/pybullet/session.py, engines/mujoco/session.py.

Energy (over the N actuated joints only; compliant joints are passive):
- mechanical_energy_j = sum_i integral |tau_i dq_i| dt over the episode;
- energy_paper_j (equation 2, as printed): (sum_i integral_0^T |2 pi tau_i dq_i| dt) * T, with T the
  walking cycle (the shared oscillator cycle); the integral over one cycle is the episode integral
  divided by the number of cycles in the episode, n = sim_time_s / T;
- efficiency_paper_j_per_m (equation 3): energy_paper_j / Dis, Dis = distance per cycle = distance_m / n;
- energy_paper_25nm_j / efficiency_paper_25nm_j_per_m: equations 2 and 3 with the measured joint
  speeds and tau = energy.paper_average_torque_nm (25 N m: "calculated with average torque 25 Nm",
  Table 6), i.e. 2 pi tau (sum_i integral |dq_i| dt per cycle) T, and that divided by Dis;
- cost_of_transport = mechanical_energy_j / (m g distance_m).
Ratios with distance <= 0 (or without oscillators) are null.

Disturbances of a perturbed condition (experiment/perturbation.Condition; episode/plan.py): ``latency_steps`` n delays the
oscillator targets, step k commands Gait time (k - n) dt, and for k <= n the servo holds the target
of t = 0 at zero target velocity; ``push`` (step k, impulse J N s) applies the force J / dt at the
root link's centre of mass during step k. On a slope (physics.slope_rad != 0) the fall test uses the
COG height above the inclined ground, n . c with n = (-sin s, 0, cos s).

Terminations (fitness -1.0; episode/rules.py): "unstable", "fell", "crawled" and "stuck".
Otherwise fitness = distance_m = forward (x) displacement of the COG over duration_s.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.engines import get_engine
from ppdw_sim.engines.base import World
from ppdw_sim.episode.outcome import EpisodeResult, episode_result
from ppdw_sim.episode.plan import EpisodePlan
from ppdw_sim.episode.rules import Rules
from ppdw_sim.episode.trace import servo_integrals
from ppdw_sim.experiment.config import ExperimentConfig

FrameCallback = Callable[[float, World, np.ndarray, np.ndarray, np.ndarray], None]
"""on_frame(t_s, world, q rad, dq rad/s, effort N m): effort is the torque each joint's controller
applied during the last step (motor torque, plus the explicit spring torque of compliant joints)."""


class Episode:
    """A walker in a fresh world for one configured episode."""

    def __init__(
        self,
        spec: WalkerSpec,
        config: ExperimentConfig,
        latency_steps: int = 0,
        push: tuple[int, np.ndarray] | None = None,
    ) -> None:
        """``latency_steps`` (steps) and ``push`` ((step, impulse N s)) as in the module docstring."""
        self.spec = spec
        self.config = config
        self.plan = EpisodePlan(spec, config, latency_steps, push)

    def run(self, on_frame: FrameCallback | None = None, frame_every: int = 1) -> EpisodeResult:
        """Simulate; on_frame(t_s, world, q, dq, tau) is called every `frame_every` steps (and at t=0)."""
        engine = get_engine(self.config.physics.engine)
        session = engine.session(self.plan, stepwise=on_frame is not None)
        try:
            return self._run(session, on_frame, max(1, frame_every))
        finally:
            session.close()

    def _run(self, session, on_frame: FrameCallback | None, frame_every: int) -> EpisodeResult:
        plan, trace = self.plan, session.trace
        rules = Rules(self.config, trace)
        fall = rules.fall_height_m
        if on_frame:
            on_frame(0.0, session.world, *session.frame())
        k, terminated, checked = 0, None, 0
        while checked < plan.steps:
            done = session.advance(fall)
            if done <= checked:
                continue
            k, terminated = rules.first(checked + 1, done)
            if on_frame and terminated != "unstable" and k % frame_every == 0:
                on_frame(k * plan.dt_s, session.world, *session.frame())  # stepwise: k = done
            if terminated is not None:
                break
            checked = done
        work, travel = servo_integrals(trace, k, plan.dt_s)
        return episode_result(
            self.spec, self.config, session.com_m(0), session.com_m(k), k * plan.dt_s, work, travel,
            len(plan.oscillator_positions), self.spec.gait.cycle_s, terminated,
        )  # fmt: skip
