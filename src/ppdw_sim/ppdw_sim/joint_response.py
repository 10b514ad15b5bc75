"""One compliant joint on its own: the validation rig behind ``joint_response``.

A single link hangs on a hinge (axis y) from a fixed base, its moment of inertia about the hinge
is ``inertia_kg_m2``; no gravity, no contact, an optional constant load torque about the hinge.
The joint runs through exactly the walkers' code path of the chosen engine. pybullet:
:class:`ppdw_sim.joint_model.CompliantJoints` with the inertia pybullet's mass matrix reports,
:func:`ppdw_sim.physics.apply_compliant`, and the same solver settings as an episode. MuJoCo: a
hinge with joint stiffness k and the damping of :func:`ppdw_sim.mujoco_world.compliant_damping`
(c, or c + h k when stiff) for the inertia MuJoCo's mass matrix reports, integrator implicitfast,
as mjcf.py / mujoco_world.py build a walker's compliant joint; the load is qfrc_applied.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as pb

from ppdw_sim.config import ENGINES, PhysicsConfig
from ppdw_sim.control import Compliance
from ppdw_sim.joint_model import CompliantJoints, regime
from ppdw_sim.physics import (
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


@dataclass(frozen=True)
class JointResponse:
    """Samples of one run, one per step (t = 0 first)."""

    t_s: list[float]
    angle_rad: list[float]
    velocity_rad_s: list[float]
    regime: str  # resolved / viscous / stiff (joint_model.JointRegime.label)
    inertia_kg_m2: float  # the effective inertia the joint model used (from the mass matrix)

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return dict(self.__dict__)


def _check(name: str, value: float, low: float, high: float | None = None, open_low: bool = True) -> None:
    ok = math.isfinite(value) and (value > low if open_low else value >= low)
    if high is not None:
        ok = ok and value <= high
    if not ok:
        bound = f"{'>' if open_low else '>='} {low}" + (f" and <= {high}" if high is not None else "")
        raise ValueError(f"{name} must be a finite number {bound}, got {value}")


def simulate_joint(
    elasticity: float,
    viscosity: float,
    inertia_kg_m2: float,
    angle0_rad: float,
    duration_s: float,
    load_nm: float = 0.0,
    velocity0_rad_s: float = 0.0,
    timestep_s: float = 0.01,
    physics: PhysicsConfig | None = None,
    engine: str = "pybullet",
) -> JointResponse:
    """Release the joint at angle0_rad with velocity0_rad_s and record it for duration_s.

    engine: "pybullet" or "mujoco". Raises ValueError naming the argument on bad input.
    """
    _check("elasticity", elasticity, 0.0, open_low=False)
    _check("viscosity", viscosity, 0.0, open_low=False)
    _check("inertia", inertia_kg_m2, 0.0, 1e6)
    _check("angle0", angle0_rad, -math.pi, math.pi, open_low=False)
    _check("duration", duration_s, 0.0, 600.0)
    _check("timestep", timestep_s, 0.0, 0.05)
    _check("load", load_nm, -1e6, 1e6, open_low=False)
    _check("velocity0", velocity0_rad_s, -1e3, 1e3, open_low=False)
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {list(ENGINES)}, got {engine!r}")
    if engine == "mujoco":
        return _simulate_mujoco(
            elasticity, viscosity, inertia_kg_m2, angle0_rad, duration_s, load_nm, velocity0_rad_s, timestep_s
        )
    solver = (physics or PhysicsConfig()).solver_iterations
    client = pb.connect(pb.DIRECT)
    try:
        configure_engine(client, timestep_s, solver, 0.0)
        body = load_urdf_text(client, _URDF.format(i=float(inertia_kg_m2)), useFixedBase=True)
        pb.changeDynamics(
            body, 0, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
            maxJointVelocity=MAX_JOINT_VELOCITY_RAD_S, physicsClientId=client,
        )  # fmt: skip
        pb.setJointMotorControl2(body, 0, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=client)
        pb.resetJointState(body, 0, angle0_rad, velocity0_rad_s, physicsClientId=client)
        inertia = effective_inertias(client, body, [0])
        joints = CompliantJoints([Compliance(elasticity, viscosity)], inertia, timestep_s)
        steps = int(round(duration_s / timestep_s))
        t, qs, vs = [0.0], [float(angle0_rad)], [float(velocity0_rad_s)]
        q, v, tm = float(angle0_rad), float(velocity0_rad_s), 0.0
        for n in range(1, steps + 1):
            torques, targets, limits = joints.commands([q], [v], [tm])
            apply_compliant(client, body, [0], torques, targets, limits)
            if load_nm:
                pb.applyExternalTorque(body, 0, [0.0, load_nm, 0.0], pb.WORLD_FRAME, physicsClientId=client)
            pb.stepSimulation(physicsClientId=client)
            q, v, _, tm = pb.getJointState(body, 0, physicsClientId=client)
            t.append(round(n * timestep_s, 9))
            qs.append(q)
            vs.append(v)
        return JointResponse(t, qs, vs, joints.regimes[0].label, inertia[0])
    finally:
        pb.disconnect(physicsClientId=client)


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


def _simulate_mujoco(
    k: float, c: float, inertia: float, q0: float, duration_s: float, load_nm: float, v0: float, h: float
) -> JointResponse:
    """The MuJoCo rig: the same hinge, stiffness and damping mapping as a walker's compliant joint."""
    import mujoco

    from ppdw_sim.mujoco_world import compliant_damping, inverse_mass_diagonal

    model = mujoco.MjModel.from_xml_string(_MJCF.format(h=float(h), k=float(k), i=float(inertia)))
    data = mujoco.MjData(model)
    data.qpos[0], data.qvel[0] = q0, v0
    mujoco.mj_forward(model, data)
    effective = 1.0 / inverse_mass_diagonal(model, data, [0])[0]
    joint = Compliance(k, c)
    model.dof_damping[0], _stiff = compliant_damping(joint, effective, h)
    data.qfrc_applied[0] = load_nm
    steps = int(round(duration_s / h))
    t, qs, vs = [0.0], [float(q0)], [float(v0)]
    for n in range(1, steps + 1):
        mujoco.mj_step(model, data)
        t.append(round(n * h, 9))
        qs.append(float(data.qpos[0]))
        vs.append(float(data.qvel[0]))
    return JointResponse(t, qs, vs, regime(joint, effective, h).label, effective)
