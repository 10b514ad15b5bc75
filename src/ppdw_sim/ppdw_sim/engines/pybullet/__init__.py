"""The pybullet engine (the design's engine, DIRECT mode): world, episode session, joint rig, renderer.

May import pybullet and the layers below the engines (description, experiment, actuation, episode).
"""

from __future__ import annotations

from ppdw_sim.engines.base import BodyRigResponse, BodyRigSetup, JointResponse, RigSetup
from ppdw_sim.engines.pybullet import render, rig
from ppdw_sim.engines.pybullet.session import PybulletSession
from ppdw_sim.engines.pybullet.world import World


class PybulletEngine:
    """engines/base.Engine for pybullet."""

    name = "pybullet"
    damper_is_capped_brake = (
        True  # joint_model: the damper is a velocity motor capped at c|v_free|/(1 + c h/I)
    )
    draws_pictures = True

    def world(self, spec, physics) -> World:
        """A pybullet world of the walker on its ground."""
        return World(spec, physics)

    def session(self, plan, stepwise: bool) -> PybulletSession:
        """An episode of the plan in a fresh pybullet world."""
        return PybulletSession(plan, stepwise)

    def joint_rig(self, setup: RigSetup) -> JointResponse:
        """engines/pybullet/rig.py."""
        return rig.joint_rig(setup)

    def body_rig(self, setup: BodyRigSetup) -> BodyRigResponse:
        """engines/pybullet/rig.py."""
        return rig.body_rig(setup)

    def render_poses(self, spec, physics, poses, size):
        """engines/pybullet/render.py."""
        return render.render_poses(spec, physics, poses, size)


ENGINE = PybulletEngine()
