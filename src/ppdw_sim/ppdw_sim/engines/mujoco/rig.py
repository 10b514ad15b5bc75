"""The compliant-joint rig in MuJoCo: the same hinge, stiffness and damping mapping as a walker's
compliant joint (engines/mujoco/world.compliant_damping for the inertia MuJoCo's mass matrix
reports, integrator implicitfast); the load is qfrc_applied."""

from __future__ import annotations

import mujoco

from ppdw_sim.actuation.joint_model import regime
from ppdw_sim.description.control import Compliance
from ppdw_sim.engines.base import JointResponse, RigSetup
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
