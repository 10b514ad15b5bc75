"""The engine interface: what the episode loop, the renderer, the rigs and the reports ask an engine.

An engine is a folder under ``engines/`` whose ``__init__.py`` holds an object satisfying
:class:`Engine`, registered by one line in ``engines/__init__.py``. Only engine folders import a
physics library. The loop (ppdw_sim.simulation) drives a :class:`Session` chunk by chunk:

1. ``engine.session(plan, stepwise)`` builds the world, fills trace row 0 and returns the session;
2. ``session.advance(fall_height_m)`` runs some steps (at most CHUNK_STEPS, or a chunk of
   :func:`chunk_length`; exactly one when stepwise) and fills their trace rows; it returns the last step whose row is complete. It may
   stop early after a step whose height is below ``fall_height_m`` or whose trunk touches the
   ground (the rules then find that step);
3. the loop applies the rules (ppdw_sim.episode.rules) to the completed rows, and ends the episode
   at the step they name; rows an engine ran beyond it are ignored;
4. ``session.com_m(k)`` gives the COG of the ending step for the distance, and ``close()`` frees
   the world.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.episode.plan import EpisodePlan
from ppdw_sim.episode.trace import Trace
from ppdw_sim.experiment.config import PhysicsConfig

CHUNK_STEPS = 25
"""Steps an engine may run before the rules look (a session stops earlier on a fall or a crawl)."""

LONG_CHUNK_STEPS = 250
"""At most this many steps in one chunk of a loop without Python per step (MuJoCo's C loop)."""


def chunk_length(a: int, steps: int, window: int, longest: int = LONG_CHUNK_STEPS) -> int:
    """Steps to run after step ``a`` of ``steps``: up to the end of the stuck window (of ``window``
    steps, episode.rules.stuck_window_steps) holding step a + 1, where the rules next look for a
    stuck walker, and at most ``longest``. Falls and crawls still stop a chunk early, so the rows run
    past an episode's end are at most those of the rarer endings (unstable, stuck mid-window: none)."""
    return max(1, min(window - a % window, longest, steps - a))


Pose = tuple[tuple[float, ...], tuple[float, ...]]
"""A frame's world pose: position xyz (m) and quaternion xyzw."""


@runtime_checkable
class World(Protocol):
    """A walker on its ground in one engine (what on_frame consumers read)."""

    spec: WalkerSpec
    link_index: dict[str, int]
    joint_index: dict[str, int]

    def com(self) -> np.ndarray:
        """Whole-body centre of gravity (m)."""

    def link_com_positions(self) -> np.ndarray:
        """World centre of mass of every link, root first, shape (n_links, 3) (m)."""

    def link_frame_poses(self) -> dict[str, Pose]:
        """World pose of every URDF link frame."""

    def joint_states(self, indices: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Angles (rad), velocities (rad/s) and controller torques (N m) of the given joints."""

    def effective_inertias(self, indices: list[int]) -> list[float]:
        """1 / (M^-1)_jj (kg m^2) of the given joints in the current pose."""

    def trunk_touches_ground(self) -> bool:
        """Whether a trunk link touches the ground now."""

    def step(self) -> None:
        """Advance one time step."""

    def close(self) -> None:
        """Release the world (idempotent)."""


class Session(Protocol):
    """One episode in one engine (module doc)."""

    world: World
    trace: Trace

    def advance(self, fall_height_m: float) -> int:
        """Run the next steps; the last step whose trace row is complete."""

    def frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q rad, dq rad/s, effort N m) of every movable joint now (effort: the torque each joint's
        controller applied during the last step)."""

    def com_m(self, step: int) -> np.ndarray:
        """The COG (m) after step k (k = 0: the start) of a completed row."""

    def close(self) -> None:
        """Release the world (idempotent)."""


@dataclass(frozen=True)
class JointResponse:
    """The compliant-joint rig (ppdw_sim.joint_response): one sample per step, t = 0 first."""

    t_s: list[float]
    angle_rad: list[float]
    velocity_rad_s: list[float]
    regime: str  # resolved / viscous / stiff (joint_model.JointRegime.label)
    inertia_kg_m2: float  # the effective inertia the joint model used (from the mass matrix)

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return dict(self.__dict__)


@dataclass(frozen=True)
class RigSetup:
    """The compliant-joint rig's inputs: one link on a hinge (axis y) from a fixed base, no gravity,
    no contact, a constant load torque about the hinge (validated by ppdw_sim.joint_response)."""

    elasticity: float  # N m / rad
    viscosity: float  # N m s / rad
    inertia_kg_m2: float
    angle0_rad: float
    duration_s: float
    load_nm: float
    velocity0_rad_s: float
    timestep_s: float
    solver_iterations: int


@dataclass(frozen=True)
class BodyRigSetup:
    """The body-driven damper rig: a heavy driver link swings on a fixed hinge (axis y) and drives a
    light link through a compliant hinge (the knee, axis y, at the driver's far end). Both links
    are uniform rods along +x, released from rest horizontal; gravity along -z; the driver's hinge
    may also get a square-wave torque (+hip_torque_nm for the first half of each hip_period_s, then
    minus, constant over each control step). Validated by the caller (tests, benchmarks)."""

    elasticity: float  # knee spring k (N m/rad)
    viscosity: float  # knee damper c (N m s/rad)
    timestep_s: float = 0.01
    duration_s: float = 1.0
    driver_mass_kg: float = 10.0
    driver_length_m: float = 0.5
    link_mass_kg: float = 2.0
    link_length_m: float = 0.5
    gravity_m_s2: float = 9.8
    hip_torque_nm: float = 0.0
    hip_period_s: float = 0.5
    solver_iterations: int = 50
    compliant_damper: str = "brake"  # pybullet's knee damper (physics.compliant_damper)
    substeps: int = 1  # MuJoCo: mj_steps of timestep_s / substeps per control step (a reference)

    def hip_torque(self, step: int) -> float:
        """The driver's hinge torque (N m) during control step `step` (0 first)."""
        if not self.hip_torque_nm:
            return 0.0
        phase = (step * self.timestep_s / self.hip_period_s) % 1.0
        return self.hip_torque_nm if phase < 0.5 else -self.hip_torque_nm

    def inertias(self) -> tuple[float, float]:
        """Each rod's moment of inertia about its centre (kg m^2): m L^2 / 12."""
        return (
            self.driver_mass_kg * self.driver_length_m**2 / 12.0,
            self.link_mass_kg * self.link_length_m**2 / 12.0,
        )


@dataclass(frozen=True)
class BodyRigResponse:
    """The body-driven rig, one sample per control step (t = 0 first): the driver's angle, the knee's
    angle and velocity, the knee's regime and the effective inertia its joint model used."""

    t_s: list[float]
    driver_angle_rad: list[float]
    knee_angle_rad: list[float]
    knee_velocity_rad_s: list[float]
    regime: str
    inertia_kg_m2: float


class Engine(Protocol):
    """A physics engine behind the one episode loop (module doc)."""

    name: str
    """The ``physics.engine`` value that selects it."""
    damper_is_capped_brake: bool
    """Its compliant joints' damper is a force-capped brake (the report's damper check applies)."""
    draws_pictures: bool
    """It can render a walker's poses offscreen (ppdw_sim.render uses the first that can)."""

    def world(self, spec: WalkerSpec, physics: PhysicsConfig) -> World:
        """A world holding the ground and the walker in its start pose (for posing and reading)."""

    def session(self, plan: EpisodePlan, stepwise: bool) -> Session:
        """An episode of the plan's walker (stepwise: one step per advance, for on_frame)."""

    def joint_rig(self, setup: RigSetup) -> JointResponse:
        """The compliant-joint rig through the walkers' own compliant-joint code path."""

    def body_rig(self, setup: BodyRigSetup) -> BodyRigResponse:
        """The body-driven damper rig through the walkers' own compliant-joint code path."""

    def render_poses(
        self,
        spec: WalkerSpec,
        physics: PhysicsConfig,
        poses: list[tuple[np.ndarray, Pose, dict[str, float]]],
        size: tuple[int, int],
    ) -> list[np.ndarray]:
        """RGB images (camera target = COG (m), root link frame pose, joint angles rad per frame);
        engines that do not draw raise NotImplementedError."""
