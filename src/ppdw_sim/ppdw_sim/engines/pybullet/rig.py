"""The compliant-joint rig in pybullet: one link on a hinge, through the walkers' own code path.

:class:`ppdw_sim.actuation.joint_model.CompliantJoints` with the inertia pybullet's mass matrix
reports, :func:`ppdw_sim.engines.pybullet.world.apply_compliant`, and an episode's solver settings;
the load is an external torque about the hinge.
"""

from __future__ import annotations

import pybullet as pb

from ppdw_sim.actuation.joint_model import CompliantJoints
from ppdw_sim.description.control import Compliance
from ppdw_sim.engines.base import JointResponse, RigSetup
from ppdw_sim.engines.pybullet.world import (
    MAX_JOINT_VELOCITY_RAD_S,
    apply_compliant,
    configure_engine,
    effective_inertias,
    load_urdf_text,
)

_URDF = """<?xml version="1.0"?>
<robot name="joint_response">
  <link name="base"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/>
      <inertia ixx="{i!r}" iyy="{i!r}" izz="{i!r}" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
  </joint>
</robot>
"""


def joint_rig(s: RigSetup) -> JointResponse:
    """Release the joint at s.angle0_rad with s.velocity0_rad_s and record it for s.duration_s."""
    client = pb.connect(pb.DIRECT)
    try:
        configure_engine(client, s.timestep_s, s.solver_iterations, 0.0)
        body = load_urdf_text(client, _URDF.format(i=float(s.inertia_kg_m2)), useFixedBase=True)
        pb.changeDynamics(
            body, 0, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
            maxJointVelocity=MAX_JOINT_VELOCITY_RAD_S, physicsClientId=client,
        )  # fmt: skip
        pb.setJointMotorControl2(body, 0, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=client)
        pb.resetJointState(body, 0, s.angle0_rad, s.velocity0_rad_s, physicsClientId=client)
        inertia = effective_inertias(client, body, [0])
        joints = CompliantJoints([Compliance(s.elasticity, s.viscosity)], inertia, s.timestep_s)
        steps = int(round(s.duration_s / s.timestep_s))
        t, qs, vs = [0.0], [float(s.angle0_rad)], [float(s.velocity0_rad_s)]
        q, v, tm = float(s.angle0_rad), float(s.velocity0_rad_s), 0.0
        for n in range(1, steps + 1):
            torques, targets, limits = joints.commands([q], [v], [tm])
            apply_compliant(client, body, [0], torques, targets, limits)
            if s.load_nm:
                pb.applyExternalTorque(body, 0, [0.0, s.load_nm, 0.0], pb.WORLD_FRAME, physicsClientId=client)
            pb.stepSimulation(physicsClientId=client)
            q, v, _, tm = pb.getJointState(body, 0, physicsClientId=client)
            t.append(round(n * s.timestep_s, 9))
            qs.append(q)
            vs.append(v)
        return JointResponse(t, qs, vs, joints.regimes[0].label, inertia[0])
    finally:
        pb.disconnect(physicsClientId=client)
