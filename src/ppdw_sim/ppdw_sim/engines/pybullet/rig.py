"""The compliant-joint rigs in pybullet, through the walkers' own code path.

:class:`ppdw_sim.actuation.joint_model.CompliantJoints` with the inertia pybullet's mass matrix
reports, :func:`ppdw_sim.engines.pybullet.world.apply_compliant`, and an episode's solver settings.
:func:`joint_rig`: one link on a hinge, the load an external torque about the hinge.
:func:`body_rig`: the body-driven damper rig (engines/base.BodyRigSetup), the knee's damper as
``setup.compliant_damper`` says (brake, or probe: engines/pybullet/probe.py).
"""

from __future__ import annotations

import pybullet as pb

from ppdw_sim.actuation.joint_model import CompliantJoints
from ppdw_sim.description.control import Compliance
from ppdw_sim.engines.base import BodyRigResponse, BodyRigSetup, JointResponse, RigSetup
from ppdw_sim.engines.pybullet.probe import ProbeDamper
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


_BODY_URDF = """<?xml version="1.0"?>
<robot name="body_rig">
  <link name="base"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="driver"><inertial><origin xyz="{c1!r} 0 0"/><mass value="{m1!r}"/>
    <inertia ixx="{i1!r}" iyy="{i1!r}" izz="{i1!r}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link"><inertial><origin xyz="{c2!r} 0 0"/><mass value="{m2!r}"/>
    <inertia ixx="{i2!r}" iyy="{i2!r}" izz="{i2!r}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hip" type="continuous"><parent link="base"/><child link="driver"/><axis xyz="0 1 0"/></joint>
  <joint name="knee" type="continuous"><parent link="driver"/><child link="link"/>
    <origin xyz="{l1!r} 0 0"/><axis xyz="0 1 0"/></joint>
</robot>
"""


def body_urdf(s: BodyRigSetup) -> str:
    """The rig's URDF (base fixed at the origin, hip and knee revolute about y)."""
    i1, i2 = s.inertias()
    return _BODY_URDF.format(
        c1=s.driver_length_m / 2, m1=s.driver_mass_kg, i1=i1, c2=s.link_length_m / 2, m2=s.link_mass_kg, i2=i2,
        l1=s.driver_length_m,
    )  # fmt: skip


def body_rig(s: BodyRigSetup) -> BodyRigResponse:
    """Release the rig from rest and record it every control step for s.duration_s."""
    client = pb.connect(pb.DIRECT)
    try:
        configure_engine(client, s.timestep_s, s.solver_iterations, s.gravity_m_s2)
        body = load_urdf_text(client, body_urdf(s), useFixedBase=True)
        for j in (0, 1):
            pb.changeDynamics(
                body, j, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                maxJointVelocity=MAX_JOINT_VELOCITY_RAD_S, physicsClientId=client,
            )  # fmt: skip
        pb.setJointMotorControlArray(
            body, [0, 1], pb.VELOCITY_CONTROL, forces=[0.0, 0.0], physicsClientId=client
        )
        inertia = effective_inertias(client, body, [1])
        joints = CompliantJoints([Compliance(s.elasticity, s.viscosity)], inertia, s.timestep_s)
        probe = ProbeDamper(client, body, [0, 1], [1], joints) if s.compliant_damper == "probe" else None
        steps = int(round(s.duration_s / s.timestep_s))
        t, hips, qs, vs = [0.0], [0.0], [0.0], [0.0]
        q, v, tm = 0.0, 0.0, 0.0
        for n in range(steps):
            tau_hip = s.hip_torque(n)

            def drive(tau_hip: float = tau_hip) -> None:
                pb.setJointMotorControl2(body, 0, pb.TORQUE_CONTROL, force=tau_hip, physicsClientId=client)

            if probe is None:
                commands = joints.commands([q], [v], [tm])
            else:
                commands = probe.commands([q], drive)
            apply_compliant(client, body, [1], *commands)
            drive()
            pb.stepSimulation(physicsClientId=client)
            hip, knee = pb.getJointStates(body, [0, 1], physicsClientId=client)
            q, v, tm = knee[0], knee[1], knee[3]
            t.append(round((n + 1) * s.timestep_s, 9))
            hips.append(hip[0])
            qs.append(q)
            vs.append(v)
        return BodyRigResponse(t, hips, qs, vs, joints.regimes[0].label, inertia[0])
    finally:
        pb.disconnect(physicsClientId=client)
