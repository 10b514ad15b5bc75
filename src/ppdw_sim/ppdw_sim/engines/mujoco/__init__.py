"""The MuJoCo engine: MJCF from the same walker description, the compiled model, world, session, rig.

May import mujoco and the layers below the engines (description, experiment, actuation, episode).
"""

from __future__ import annotations

from ppdw_sim.engines.base import BodyRigResponse, BodyRigSetup, JointResponse, RigSetup
from ppdw_sim.engines.mujoco import rig
from ppdw_sim.engines.mujoco.session import MujocoSession
from ppdw_sim.engines.mujoco.world import World


class MujocoEngine:
    """engines/base.Engine for MuJoCo."""

    name = "mujoco"
    damper_is_capped_brake = False  # joint damping is implicit in the full mass matrix, no force cap
    draws_pictures = False  # no offscreen GL here: its poses are drawn by an engine that draws

    def world(self, spec, physics) -> World:
        """A MuJoCo world of the walker on its ground (forward kinematics done)."""
        return World(spec, physics)

    def session(self, plan, stepwise: bool) -> MujocoSession:
        """An episode of the plan in a MuJoCo world."""
        return MujocoSession(plan, stepwise)

    def joint_rig(self, setup: RigSetup) -> JointResponse:
        """engines/mujoco/rig.py."""
        return rig.joint_rig(setup)

    def body_rig(self, setup: BodyRigSetup) -> BodyRigResponse:
        """engines/mujoco/rig.py."""
        return rig.body_rig(setup)

    def render_poses(self, spec, physics, poses, size):
        """Not available: MuJoCo's renderer needs an OpenGL context."""
        raise NotImplementedError("the mujoco engine does not draw pictures here")


ENGINE = MujocoEngine()
