"""The compiled MuJoCo model of a walker, from a cached MjSpec template per walker structure.

Writing and parsing the MJCF text (mjcf.py) costs more than compiling it (about 2 + 2 ms of a
~12 ms short episode on this machine). Walkers of one family mostly share their structure (links,
shapes, joints and which controller each joint has) and differ only in numbers, so the MjSpec
parsed from the first walker's MJCF is kept per structure and later walkers only overwrite every
number the MJCF would hold (body and inertial frames, masses, inertias, geom sizes and frames,
joint axes and stiffnesses, friction, slope, time step, gravity, servo tendons) before compiling.
Every number is set on every build, so a model depends only on its walker and physics: the same
model as from the MJCF text, in any process and order. MjData of a closed world is kept per
structure too (allocating one costs ~1.5 ms) and handed out again after mj_resetData, which
leaves it as a fresh MjData is.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ppdw_sim.description.body import LinkSpec, WalkerSpec
from ppdw_sim.description.control import Oscillator
from ppdw_sim.description.placement import LinkPlacement, hinge_stiffness, link_placement, quaternion_wxyz
from ppdw_sim.engines.mujoco.mjcf import GROUND, SERVO, to_mjcf
from ppdw_sim.experiment.config import PhysicsConfig

_TEMPLATES: dict[tuple, mujoco.MjSpec] = {}
_MAX_TEMPLATES = 64  # structures kept per process (a family has a few)
_IDLE_DATA: dict[tuple, mujoco.MjData] = {}  # one idle MjData per structure (released by a closed world)


def _structure(spec: WalkerSpec) -> tuple:
    """Everything of a walker the MJCF text holds that is not a number."""
    return (
        spec.family,
        tuple((lk.name, lk.shape) for lk in spec.links),
        tuple((j.name, j.parent, j.child, type(j.controller).__name__) for j in spec.joints),
        tuple(spec.feet),
        tuple(spec.trunk_links),
    )


def _set_link(mj: mujoco.MjSpec, spec: WalkerSpec, link: LinkSpec, parent_frame: np.ndarray | None) -> None:
    """The numbers mjcf._body_xml writes for one link (description.placement), set on the template
    (then its children)."""
    at = link_placement(spec, link, parent_frame)
    body = mj.body(link.name)
    body.pos = at.offset_m
    body.ipos, body.iquat = at.centre_m, at.quaternion_wxyz
    body.mass = at.mass_kg
    body.inertia = at.inertia_diag
    geom = mj.geom(link.name)
    geom.pos, geom.quat = at.centre_m, at.quaternion_wxyz
    geom.size = [*LinkPlacement.half_size_m(link), 0.0][:3]
    if parent_frame is not None:
        joint = next(j for j in spec.joints if j.child == link.name)
        if joint.controller is not None:
            hinge = mj.joint(joint.name)
            hinge.axis = joint.axis
            hinge.stiffness = [hinge_stiffness(joint), 0.0, 0.0]  # MuJoCo 4: (linear, higher-order terms)
    for j in spec.joints:
        if j.parent == link.name:
            _set_link(mj, spec, spec.link(j.child), at.frame_m)


def _set_numbers(mj: mujoco.MjSpec, spec: WalkerSpec, physics: PhysicsConfig) -> None:
    """Overwrite every number of the template that to_mjcf derives from the walker and physics."""
    mj.option.timestep = physics.timestep_s
    mj.option.gravity = [0.0, 0.0, -physics.gravity_m_s2]
    s = -physics.slope_rad
    mj.geom(GROUND).quat = quaternion_wxyz(
        np.array([[math.cos(s), 0, math.sin(s)], [0, 1, 0], [-math.sin(s), 0, math.cos(s)]])
    )
    friction = [physics.friction, 0.0, 0.0]
    for geom in mj.geoms:
        geom.friction = friction
    _set_link(mj, spec, spec.root, None)
    for j in spec.movable_joints:
        if isinstance(j.controller, Oscillator):
            tendon = mj.tendon(SERVO + j.name)
            tendon.frictionloss = physics.oscillator_torque_limit_nm
            tendon.solref_friction = [-1e-12, -1.0 / physics.timestep_s]


def acquire_data(key: tuple, model: mujoco.MjModel) -> mujoco.MjData:
    """A reset MjData for a model of that structure: the idle one if any, else a new one."""
    data = _IDLE_DATA.pop(key, None)
    if data is None:
        return mujoco.MjData(model)
    mujoco.mj_resetData(model, data)
    return data


def release_data(key: tuple, data: mujoco.MjData) -> None:
    """Keep a no longer used MjData for the next model of that structure."""
    if len(_IDLE_DATA) >= _MAX_TEMPLATES:
        _IDLE_DATA.pop(next(iter(_IDLE_DATA)))
    _IDLE_DATA[key] = data


def build_model(spec: WalkerSpec, physics: PhysicsConfig) -> tuple[mujoco.MjModel, tuple]:
    """The compiled MuJoCo model of the walker on the configured ground, and its structure key
    (for acquire_data / release_data; see module doc)."""
    key = _structure(spec)
    template = _TEMPLATES.get(key)
    if template is None:
        template = mujoco.MjSpec.from_string(to_mjcf(spec, physics))
        if len(_TEMPLATES) >= _MAX_TEMPLATES:
            _TEMPLATES.pop(next(iter(_TEMPLATES)))
        _TEMPLATES[key] = template
    _set_numbers(template, spec, physics)
    return template.compile(), key
