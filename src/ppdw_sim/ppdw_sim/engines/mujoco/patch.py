"""A walker's MuJoCo model without a compile: the structure's compiled model with the walker's numbers.

Walkers of one structure (model._structure) differ only in numbers. Compiling the cached MjSpec
costs ~0.4 ms plus ~0.6 ms of writing its numbers through the spec's Python bindings, of a ~5 ms
random-genome episode. Instead, the first walker of a structure is compiled (model.build_model) and
kept; later walkers get a copy of it with every number the compiler would derive from their MJCF
written into the model's arrays, the way the compiler writes them (unit quaternions and axes
normalised as it normalises them), then ``mj_setConst`` (which recomputes the quantities that depend
on them: subtree masses, bounding volumes, inverse weights, the mass matrix at qpos0) and the
solver's ``stat.meaninertia`` (the mean diagonal of M at qpos0). Every array of the model is then
bit-identical to the compiled one (tests/sim/test_mujoco_patch.py, every family);
``stat.meansize``, ``extent`` and ``center`` stay the template's: MuJoCo only draws with them.

``mj_setConst`` also recomputes the "same frame" flags; where it refuses a walker (a body compiled
as "simple" whose frames no longer coincide) :func:`patched_model` returns None and the caller
compiles. ``PPDW_MUJOCO_PATCH=0`` compiles every walker (model.PATCH).
"""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.placement import LinkPlacement, hinge_stiffness, link_placement, quaternion_wxyz
from ppdw_sim.engines.mujoco.mjcf import GROUND
from ppdw_sim.experiment.config import PhysicsConfig

MJ_EPS = 1e-14  # mjEPS of MuJoCo's user code


def _unit(v) -> list[float]:
    """v / |v| as MuJoCo's compiler normalises (mjuu_normvec: the sum of squares left to right,
    nothing done when it is below mjEPS or the norm within mjEPS of 1)."""
    values = [float(x) for x in v]
    total = 0.0
    for x in values:
        total += x * x
    if total < MJ_EPS:
        return values
    norm = math.sqrt(total)
    return [x / norm for x in values] if abs(norm - 1.0) > MJ_EPS else values


class CompiledTemplate:
    """A structure's compiled model (a private copy) and the ids of what a walker's numbers go into.

    ``links``: (link index, parent link index or -1, index of its movable joint in spec.joints or
    None) in the order model._Template visits them (parents first); ``tendons``: the servo tendons'
    names."""

    def __init__(
        self,
        model: mujoco.MjModel,
        spec: WalkerSpec,
        links: list[tuple[int, int, int | None]],
        tendons: list[str],
    ) -> None:
        self.model = copy.copy(model)
        self.scratch = mujoco.MjData(self.model)  # mj_setConst's workspace (never an episode's data)

        def ident(kind, name: str) -> int:
            return mujoco.mj_name2id(self.model, kind, name)

        obj = mujoco.mjtObj
        self.ground = ident(obj.mjOBJ_GEOM, GROUND)
        self.tendons = [ident(obj.mjOBJ_TENDON, t) for t in tendons]
        self.links = []  # (link index, parent index, body id, geom id, (joint index, joint id) or None)
        for i, parent, j in links:
            name = spec.links[i].name
            hinge = None if j is None else (j, ident(obj.mjOBJ_JOINT, spec.joints[j].name))
            self.links.append((i, parent, ident(obj.mjOBJ_BODY, name), ident(obj.mjOBJ_GEOM, name), hinge))
        self.root_body = ident(obj.mjOBJ_BODY, spec.root.name)
        free = next(j for j in range(self.model.njnt) if self.model.jnt_bodyid[j] == self.root_body)
        self.root_qadr = int(self.model.jnt_qposadr[free])


def patched_model(
    template: CompiledTemplate, spec: WalkerSpec, physics: PhysicsConfig
) -> mujoco.MjModel | None:
    """The walker's model from its structure's compiled one (module doc), or None: compile it."""
    m = copy.copy(template.model)
    m.opt.timestep = physics.timestep_s
    m.opt.gravity[:] = [0.0, 0.0, -physics.gravity_m_s2]
    s = -physics.slope_rad
    m.geom_quat[template.ground] = _unit(
        quaternion_wxyz(np.array([[math.cos(s), 0, math.sin(s)], [0, 1, 0], [-math.sin(s), 0, math.cos(s)]]))
    )
    m.geom_friction[:] = [physics.friction, 0.0, 0.0]
    frames: dict[int, np.ndarray] = {}
    for i, parent, body, geom, hinge in template.links:
        link = spec.links[i]
        at = link_placement(spec, link, None if parent < 0 else frames[parent])
        frames[i] = at.frame_m
        quat = _unit(at.quaternion_wxyz)
        m.body_pos[body] = at.offset_m
        m.body_ipos[body] = at.centre_m
        m.body_iquat[body] = quat
        m.body_mass[body] = at.mass_kg
        m.body_inertia[body] = at.inertia_diag
        m.geom_pos[geom] = at.centre_m
        m.geom_quat[geom] = quat
        m.geom_size[geom] = [*LinkPlacement.half_size_m(link), 0.0][:3]
        if hinge is not None:
            joint = spec.joints[hinge[0]]
            m.jnt_axis[hinge[1]] = _unit(joint.axis)
            m.jnt_stiffness[hinge[1]] = hinge_stiffness(joint)
    for t in template.tendons:
        m.tendon_frictionloss[t] = physics.oscillator_torque_limit_nm
        m.tendon_solref_fri[t] = [-1e-12, -1.0 / physics.timestep_s]
    a = template.root_qadr
    m.qpos0[a : a + 3] = m.body_pos[template.root_body]
    m.qpos0[a + 3 : a + 7] = m.body_quat[template.root_body]
    m.qpos_spring[:] = m.qpos0
    try:
        mujoco.mj_setConst(m, template.scratch)
    except mujoco.FatalError:  # e.g. a "simple" body whose frames no longer coincide: compile it
        return None
    d = template.scratch
    total = 0.0
    for i in range(m.nv):
        total += d.M[m.M_rowadr[i] + m.M_rownnz[i] - 1]
    m.stat.meaninertia = total / m.nv
    return m
