"""WalkerSpec -> MJCF text: the same walker as urdf.py, for the MuJoCo engine.

The same masses, principal inertias and inertial frames, box/cylinder geometry and joint axes as
the URDF (urdf.py): body frames are world-aligned in the zero pose and sit at the parent joint, so
each body position is a pure translation and each hinge axis is the world axis. The root link gets
a free joint; fixed joints (controller None) are bodies without a joint (welded). Compliant joints
are hinges with ``stiffness`` k (spring about angle 0); their damping is set on the compiled model
by :mod:`ppdw_sim.engines.mujoco.world` (it depends on the effective inertia, see docs/model.md).
Oscillator joints get pybullet's POSITION_CONTROL servo as a MuJoCo constraint: a world-attached
*rotor* hinge (``rotor_<joint>``, armature SERVO_ROTOR_ARMATURE, so the servo's force does not move
it) and a fixed tendon ``servo_<joint>`` = joint - rotor with frictionloss =
oscillator_torque_limit_nm. Friction loss is a velocity constraint toward 0 with a bounded force,
solved with the contacts: it drives the joint's velocity to the rotor's within a step
(solreffriction (-1e-12, -1/h): damping 1/h, no spring, near-hard impedance SERVO_IMPEDANCE) with at most the torque limit.
The episode sets the rotor's velocity to the servo's target velocity before every step
(mujoco_world.World.set_servo).

Only walker-ground contacts exist (no self-collision, as pybullet's URDF loading): walker geoms
have contype 1 / conaffinity 0, the ground contype 0 / conaffinity 1. Sensors (read every step of
an episode): the whole-body centre of mass (subtreecom of the root), every foot's centre of mass
(framepos of the inertial frame), and per trunk link whether it touches the ground (contact found).
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from ppdw_sim.description.body import LinkSpec, WalkerSpec
from ppdw_sim.description.control import Oscillator
from ppdw_sim.description.placement import LinkPlacement, hinge_stiffness, link_placement, quaternion_wxyz
from ppdw_sim.description.placement import exact as _f
from ppdw_sim.description.placement import exact_vec as _vec
from ppdw_sim.experiment.config import PhysicsConfig

GROUND = "ground"
ROTOR = "rotor_"  # + joint name: the servo rotor hinge of an oscillator joint
SERVO = "servo_"  # + joint name: the servo tendon (joint - rotor) of an oscillator joint
SERVO_ROTOR_ARMATURE = 1e6  # kg m^2: the torque limit moves the rotor by < 1e-6 rad/s per step
SERVO_IMPEDANCE = 0.9999  # solimpfriction d: the velocity constraint is met within 1e-4


def _geom(link: LinkSpec, placement: str) -> str:
    size = _vec(LinkPlacement.half_size_m(link))
    return f'<geom name={quoteattr(link.name)} type="{link.shape}" size="{size}" {placement}/>'


def _body_xml(spec: WalkerSpec, link: LinkSpec, parent_frame: np.ndarray | None, indent: str) -> list[str]:
    at = link_placement(spec, link, parent_frame)
    frame, pos, inertia = at.frame_m, at.offset_m, at.inertia_diag
    placement = f'pos="{_vec(at.centre_m)}" quat="{_vec(at.quaternion_wxyz)}"'
    lines = [f'{indent}<body name={quoteattr(link.name)} pos="{_vec(pos)}">']
    inner = indent + "  "
    if parent_frame is None:
        lines.append(f'{inner}<freejoint name="root"/>')
    else:
        joint = next(j for j in spec.joints if j.child == link.name)
        if joint.controller is not None:
            stiffness = hinge_stiffness(joint)
            lines.append(
                f'{inner}<joint name={quoteattr(joint.name)} type="hinge" axis="{_vec(joint.axis)}" '
                f'range="{_f(-math.pi)} {_f(math.pi)}" stiffness="{_f(stiffness)}" damping="0"/>'
            )
    lines.append(f'{inner}<inertial {placement} mass="{_f(at.mass_kg)}" diaginertia="{_vec(inertia)}"/>')
    lines.append(f"{inner}{_geom(link, placement)}")
    for j in spec.joints:
        if j.parent == link.name:
            lines.extend(_body_xml(spec, spec.link(j.child), frame, inner))
    lines.append(f"{indent}</body>")
    return lines


def servo_rotor_xml(joint: str) -> str:
    """The world-attached rotor body + hinge (``rotor_<joint>``) of one servo (module doc)."""
    return (
        f'<body name={quoteattr(ROTOR + joint)}><joint name={quoteattr(ROTOR + joint)} type="hinge" '
        f'armature="{_f(SERVO_ROTOR_ARMATURE)}"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body>'
    )


def servo_tendon_xml(joint: str, torque_limit_nm: float, timestep_s: float) -> str:
    """The fixed tendon ``servo_<joint>`` = joint - rotor whose friction loss is the servo (module doc)."""
    imp = _f(SERVO_IMPEDANCE)
    return (
        f'<fixed name={quoteattr(SERVO + joint)} frictionloss="{_f(torque_limit_nm)}" '
        f'solreffriction="-1e-12 {_f(-1.0 / timestep_s)}" solimpfriction="{imp} {imp} 0.001 0.5 2">'
        f'<joint joint={quoteattr(joint)} coef="1"/><joint joint={quoteattr(ROTOR + joint)} coef="-1"/>'
        "</fixed>"
    )


def to_mjcf(spec: WalkerSpec, physics: PhysicsConfig, model_name: str | None = None) -> str:
    """MJCF XML text of a walker on the configured ground (slope, gravity, time step, friction)."""
    name = model_name or f"ppdw_{spec.family}"
    mu = _f(physics.friction)
    slope = quaternion_wxyz(np.array([[math.cos(-physics.slope_rad), 0, math.sin(-physics.slope_rad)],
                                      [0, 1, 0],
                                      [-math.sin(-physics.slope_rad), 0, math.cos(-physics.slope_rad)]]))  # fmt: skip
    out = [
        f"<mujoco model={quoteattr(name)}>",
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{_f(physics.timestep_s)}" gravity="0 0 {_f(-physics.gravity_m_s2)}" '
        'integrator="implicitfast" cone="pyramidal"><flag autoreset="disable" island="disable"/></option>',
        f'  <default><geom contype="1" conaffinity="0" condim="3" friction="{mu} 0 0"/></default>',
        "  <worldbody>",
        f'    <geom name="{GROUND}" type="plane" size="0 0 1" quat="{_vec(slope)}" contype="0" conaffinity="1"/>',
    ]
    out.extend(_body_xml(spec, spec.root, None, "    "))
    actuated = [j for j in spec.movable_joints if isinstance(j.controller, Oscillator)]
    out.extend("    " + servo_rotor_xml(j.name) for j in actuated)
    out.append("  </worldbody>")
    if actuated:
        out.append("  <tendon>")
        for j in actuated:
            out.append(
                "    " + servo_tendon_xml(j.name, physics.oscillator_torque_limit_nm, physics.timestep_s)
            )
        out.append("  </tendon>")
    out.append("  <sensor>")
    out.append(f'    <subtreecom name="com" body={quoteattr(spec.root.name)}/>')
    for foot in spec.feet:
        out.append(
            f'    <framepos name={quoteattr("com_" + foot)} objtype="body" objname={quoteattr(foot)}/>'
        )
    for link in spec.trunk_links:
        out.append(
            f'    <contact name={quoteattr("touch_" + link)} body1={quoteattr(link)} geom2="{GROUND}" '
            'num="1" data="found"/>'
        )
    out.append("  </sensor>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"
