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
import os

import mujoco
import numpy as np

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.control import Oscillator
from ppdw_sim.description.placement import LinkPlacement, hinge_stiffness, link_placement, quaternion_wxyz
from ppdw_sim.engines.mujoco.mjcf import GROUND, SERVO, to_mjcf
from ppdw_sim.engines.mujoco.patch import CompiledTemplate, patched_model
from ppdw_sim.experiment.config import PhysicsConfig

_TEMPLATES: dict[tuple, _Template] = {}
_COMPILED: dict[tuple, CompiledTemplate] = {}  # per structure: its first compiled model (patch.py)
PATCH = os.environ.get("PPDW_MUJOCO_PATCH", "1") != "0"  # later walkers of a structure without a compile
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


class _Template:
    """A structure's MjSpec and its elements in the order _set_numbers writes them (looked up once)."""

    def __init__(self, mj: mujoco.MjSpec, spec: WalkerSpec) -> None:
        self.mj = mj
        child_joint = {j.child: i for i, j in enumerate(spec.joints)}
        # (link index, parent link index or -1, body, geom, (joint index, hinge) or None), parents first
        self.links: list[tuple[int, int, object, object, tuple[int, object] | None]] = []
        link_index = {lk.name: i for i, lk in enumerate(spec.links)}

        def visit(name: str, parent: str | None) -> None:
            i = child_joint.get(name) if parent is not None else None
            movable = i is not None and spec.joints[i].controller is not None
            hinge = (i, mj.joint(spec.joints[i].name)) if movable else None
            parent_index = -1 if parent is None else link_index[parent]
            self.links.append((link_index[name], parent_index, mj.body(name), mj.geom(name), hinge))
            for j in spec.joints:
                if j.parent == name:
                    visit(j.child, name)

        visit(spec.root.name, None)
        self.ground = mj.geom(GROUND)
        self.geoms = list(mj.geoms)
        self.tendons = [
            mj.tendon(SERVO + j.name) for j in spec.movable_joints if isinstance(j.controller, Oscillator)
        ]


def _set_links(template: _Template, spec: WalkerSpec) -> None:
    """The numbers mjcf._body_xml writes for every link (description.placement), set on the template."""
    frames: dict[int, np.ndarray] = {}
    for i, parent, body, geom, hinge in template.links:
        link = spec.links[i]
        at = link_placement(spec, link, None if parent < 0 else frames[parent])
        frames[i] = at.frame_m
        body.pos = at.offset_m
        body.ipos, body.iquat = at.centre_m, at.quaternion_wxyz
        body.mass = at.mass_kg
        body.inertia = at.inertia_diag
        geom.pos, geom.quat = at.centre_m, at.quaternion_wxyz
        geom.size = [*LinkPlacement.half_size_m(link), 0.0][:3]
        if hinge is not None:
            joint = spec.joints[hinge[0]]
            hinge[1].axis = joint.axis
            hinge[1].stiffness = [hinge_stiffness(joint), 0.0, 0.0]  # MuJoCo 4: (linear, higher-order terms)


def _set_numbers(template: _Template, spec: WalkerSpec, physics: PhysicsConfig) -> None:
    """Overwrite every number of the template that to_mjcf derives from the walker and physics."""
    mj = template.mj
    mj.option.timestep = physics.timestep_s
    mj.option.gravity = [0.0, 0.0, -physics.gravity_m_s2]
    s = -physics.slope_rad
    template.ground.quat = quaternion_wxyz(
        np.array([[math.cos(s), 0, math.sin(s)], [0, 1, 0], [-math.sin(s), 0, math.cos(s)]])
    )
    friction = [physics.friction, 0.0, 0.0]
    for geom in template.geoms:
        geom.friction = friction
    _set_links(template, spec)
    for tendon in template.tendons:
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
    compiled = _COMPILED.get(key) if PATCH else None
    if compiled is not None:
        model = patched_model(compiled, spec, physics)
        if model is not None:
            return model, key
    template = _TEMPLATES.get(key)
    if template is None:
        template = _Template(mujoco.MjSpec.from_string(to_mjcf(spec, physics)), spec)
        if len(_TEMPLATES) >= _MAX_TEMPLATES:  # the oldest structure leaves both caches
            oldest = next(iter(_TEMPLATES))
            _TEMPLATES.pop(oldest)
            _COMPILED.pop(oldest, None)
        _TEMPLATES[key] = template
    _set_numbers(template, spec, physics)
    model = template.mj.compile()
    if PATCH and key not in _COMPILED:
        links = [
            (i, parent, None if hinge is None else hinge[0]) for i, parent, _, _, hinge in template.links
        ]
        tendons = [SERVO + j.name for j in spec.movable_joints if isinstance(j.controller, Oscillator)]
        _COMPILED[key] = CompiledTemplate(model, spec, links, tendons)
    return model, key
