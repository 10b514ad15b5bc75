"""The compliant-joint rigs in MuJoCo: the same hinges, stiffness and damping mapping as a walker's
compliant joint (engines/mujoco/world.compliant_damping for the inertia MuJoCo's mass matrix
reports, integrator implicitfast). :func:`joint_rig`: one link, the load is qfrc_applied.
:func:`body_rig`: the body-driven damper rig (engines/base.BodyRigSetup); with setup.substeps > 1
each control step is that many MuJoCo steps (the reference: the mapping then sees the fine step)."""

from __future__ import annotations

import mujoco

from ppdw_sim.actuation.joint_model import regime
from ppdw_sim.description.control import Compliance
from ppdw_sim.engines.base import BodyRigResponse, BodyRigSetup, JointResponse, RigSetup
from ppdw_sim.engines.mujoco.world import compliant_damping, inverse_mass_diagonal

_MJCF = """<mujoco model="joint_response">
  <option timestep="{h!r}" gravity="0 0 0" integrator="implicitfast"/>
  <worldbody>
    <body name="arm">
      <joint name="hinge" type="hinge" axis="0 1 0" stiffness="{k!r}" damping="0"/>
      <inertial pos="0 0 0" mass="1.0" diaginertia="{i!r} {i!r} {i!r}"/>
    </body>
  </worldbody>
</mujoco>
"""


def joint_rig(s: RigSetup) -> JointResponse:
    """Release the joint at s.angle0_rad with s.velocity0_rad_s and record it for s.duration_s."""
    h = s.timestep_s
    model = mujoco.MjModel.from_xml_string(
        _MJCF.format(h=float(h), k=float(s.elasticity), i=float(s.inertia_kg_m2))
    )
    data = mujoco.MjData(model)
    data.qpos[0], data.qvel[0] = s.angle0_rad, s.velocity0_rad_s
    mujoco.mj_forward(model, data)
    effective = 1.0 / inverse_mass_diagonal(model, data, [0])[0]
    joint = Compliance(s.elasticity, s.viscosity)
    model.dof_damping[0], _stiff = compliant_damping(joint, effective, h)
    data.qfrc_applied[0] = s.load_nm
    steps = int(round(s.duration_s / h))
    t, qs, vs = [0.0], [float(s.angle0_rad)], [float(s.velocity0_rad_s)]
    for n in range(1, steps + 1):
        mujoco.mj_step(model, data)
        t.append(round(n * h, 9))
        qs.append(float(data.qpos[0]))
        vs.append(float(data.qvel[0]))
    return JointResponse(t, qs, vs, regime(joint, effective, h).label, effective)


_BODY_MJCF = """<mujoco model="body_rig">
  <option timestep="{h!r}" gravity="0 0 {g!r}" integrator="implicitfast"/>
  <worldbody>
    <body name="driver">
      <joint name="hip" type="hinge" axis="0 1 0" damping="0"/>
      <inertial pos="{c1!r} 0 0" mass="{m1!r}" diaginertia="{i1!r} {i1!r} {i1!r}"/>
      <body name="link" pos="{l1!r} 0 0">
        <joint name="knee" type="hinge" axis="0 1 0" stiffness="{k!r}" damping="0"/>
        <inertial pos="{c2!r} 0 0" mass="{m2!r}" diaginertia="{i2!r} {i2!r} {i2!r}"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def body_rig(s: BodyRigSetup) -> BodyRigResponse:
    """Release the rig from rest and record it every control step for s.duration_s."""
    h = s.timestep_s / s.substeps
    i1, i2 = s.inertias()
    model = mujoco.MjModel.from_xml_string(
        _BODY_MJCF.format(
            h=float(h),
            g=-float(s.gravity_m_s2),
            c1=s.driver_length_m / 2,
            m1=s.driver_mass_kg,
            i1=i1,
            l1=s.driver_length_m,
            k=float(s.elasticity),
            c2=s.link_length_m / 2,
            m2=s.link_mass_kg,
            i2=i2,
        )  # fmt: skip
    )
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    effective = 1.0 / inverse_mass_diagonal(model, data, [1])[0]
    joint = Compliance(s.elasticity, s.viscosity)
    model.dof_damping[1], _stiff = compliant_damping(joint, effective, h)
    steps = int(round(s.duration_s / s.timestep_s))
    t, hips, qs, vs = [0.0], [0.0], [0.0], [0.0]
    for n in range(steps):
        data.qfrc_applied[0] = s.hip_torque(n)
        for _ in range(s.substeps):
            mujoco.mj_step(model, data)
        t.append(round((n + 1) * s.timestep_s, 9))
        hips.append(float(data.qpos[0]))
        qs.append(float(data.qpos[1]))
        vs.append(float(data.qvel[1]))
    return BodyRigResponse(t, hips, qs, vs, regime(joint, effective, h).label, effective)
