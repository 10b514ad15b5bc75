"""Walker specification: plain dataclasses of links, joints and their controllers.

Geometry is given in the *zero pose* in world coordinates (x forward, y left, z up): every link
frame is world-aligned and sits at the joint that attaches it to its parent (the root link's frame
sits at its geometric centre), so URDF joint origins are pure translations and joint axes are world
vectors. A link's box/cylinder is placed by its centre and its absolute pitch (rotation about y).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ppdw_sim.description.control import Compliance, Gait, JointController, Oscillator

Vec3 = tuple[float, float, float]


def rot_y(pitch_rad: float) -> np.ndarray:
    """Rotation matrix about the y axis."""
    c, s = math.cos(pitch_rad), math.sin(pitch_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_x(roll_rad: float) -> np.ndarray:
    """Rotation matrix about the x axis."""
    c, s = math.cos(roll_rad), math.sin(roll_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@dataclass(frozen=True)
class LinkSpec:
    """A rigid link. shape 'box': size_m = (x, y, z); 'cylinder': (radius, length, 0), axis along y."""

    name: str
    shape: str
    size_m: Vec3
    mass_kg: float
    center_m: Vec3  # world position of the geometric centre (= centre of mass) in the zero pose
    pitch_rad: float = 0.0

    def rotation(self) -> np.ndarray:
        """World orientation of the geometry (cylinders are turned to lie along y)."""
        r = rot_y(self.pitch_rad)
        return r @ rot_x(math.pi / 2) if self.shape == "cylinder" else r

    def local_inertia(self) -> np.ndarray:
        """Principal inertia (kg m^2) about the centre in the geometry frame (cylinder axis = local z)."""
        m = self.mass_kg
        if self.shape == "box":
            x, y, z = self.size_m
            return np.diag([m * (y * y + z * z), m * (x * x + z * z), m * (x * x + y * y)]) / 12.0
        r, h = self.size_m[0], self.size_m[1]
        side = m * (3 * r * r + h * h) / 12.0
        return np.diag([side, side, m * r * r / 2.0])

    def corners(self) -> np.ndarray:
        """World coordinates of the 8 corners of the link's bounding box in the zero pose."""
        if self.shape == "box":
            half = np.array(self.size_m) / 2.0
        else:
            half = np.array([self.size_m[0], self.size_m[0], self.size_m[1] / 2.0])
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return np.array(self.center_m) + (signs * half) @ self.rotation().T

    def inertia_about(self, point: np.ndarray, axis: np.ndarray) -> float:
        """Moment of inertia (kg m^2) about the line through point along unit axis."""
        r = self.rotation()
        i_world = r @ self.local_inertia() @ r.T
        d = np.array(self.center_m) - point
        perp = d - axis * float(d @ axis)
        return float(axis @ i_world @ axis) + self.mass_kg * float(perp @ perp)


@dataclass(frozen=True)
class JointSpec:
    """A revolute joint (controller set) or a fixed joint (controller None)."""

    name: str
    parent: str
    child: str
    point_m: Vec3  # world position of the joint in the zero pose (= child link frame origin)
    axis: Vec3  # unit rotation axis in world coordinates (zero pose)
    joint_set: str  # the paper's joint type this joint belongs to, e.g. "knee"
    controller: JointController | None = None


@dataclass(frozen=True)
class WalkerSpec:
    """A whole walker: links (root first), joints, foot links, and family bookkeeping."""

    family: str
    links: tuple[LinkSpec, ...]
    joints: tuple[JointSpec, ...]
    feet: tuple[str, ...]
    parameters: dict[str, float | bool | int] = field(default_factory=dict)

    @property
    def root(self) -> LinkSpec:
        """The URDF root link."""
        return self.links[0]

    @property
    def total_mass_kg(self) -> float:
        """Sum of all link masses (kg)."""
        return sum(link.mass_kg for link in self.links)

    @property
    def movable_joints(self) -> tuple[JointSpec, ...]:
        """Revolute joints, in URDF order."""
        return tuple(j for j in self.joints if j.controller is not None)

    @property
    def controllers(self) -> dict[str, JointController]:
        """Controller of every revolute joint by joint name."""
        return {j.name: j.controller for j in self.movable_joints}  # type: ignore[misc]

    @property
    def gait(self) -> Gait:
        """The oscillators of the walker: the trajectory the simulator and the servo play."""
        return Gait.from_controllers(self.controllers)

    @property
    def actuated_joints(self) -> list[str]:
        """Names of the oscillator joints."""
        return [j.name for j in self.movable_joints if isinstance(j.controller, Oscillator)]

    @property
    def actuated_sets(self) -> list[str]:
        """The paper's joint types (sets) that are actuated, in body order."""
        out: list[str] = []
        for j in self.movable_joints:
            if isinstance(j.controller, Oscillator) and j.joint_set not in out:
                out.append(j.joint_set)
        return out

    @property
    def compliant_joints(self) -> dict[str, Compliance]:
        """Compliant joints by name."""
        return {j.name: j.controller for j in self.movable_joints if isinstance(j.controller, Compliance)}

    def link(self, name: str) -> LinkSpec:
        """The link of that name."""
        for link in self.links:
            if link.name == name:
                return link
        raise KeyError(name)

    def frame_origin(self, link_name: str) -> np.ndarray:
        """World position (zero pose) of a link's frame: its parent joint, or its centre for the root."""
        for j in self.joints:
            if j.child == link_name:
                return np.array(j.point_m)
        return np.array(self.link(link_name).center_m)

    def subtree(self, link_name: str) -> list[str]:
        """The link and all its descendants."""
        out = [link_name]
        for j in self.joints:
            if j.parent in out and j.child not in out:
                out.extend(self.subtree(j.child))
        return list(dict.fromkeys(out))

    def parent_of(self, link_name: str) -> str | None:
        """The parent link of a link (None for the root)."""
        for j in self.joints:
            if j.child == link_name:
                return j.parent
        return None

    @cached_property
    def trunk_links(self) -> tuple[str, ...]:
        """Links that are not part of a leg: torso, hip, pelvis (what a crawler drags on the ground).
        Computed once per spec (the spec is frozen).

        A leg is a foot and its ancestors up to, not including, the first one that carries more
        than one foot.
        """
        parent = {j.child: j.parent for j in self.joints}
        feet_below = dict.fromkeys((lk.name for lk in self.links), 0)  # feet in each link's subtree
        for foot in dict.fromkeys(self.feet):
            link: str | None = foot
            while link is not None:
                feet_below[link] += 1
                link = parent.get(link)
        legs: set[str] = set()
        for foot in self.feet:
            link = foot
            while link is not None and feet_below[link] == 1:
                legs.add(link)
                link = parent.get(link)
        return tuple(lk.name for lk in self.links if lk.name not in legs)

    def effective_inertia(self, joint: JointSpec) -> float:
        """Reduced inertia (kg m^2) of the two bodies a joint separates, about its axis.

        I1 I2 / (I1 + I2) with I1 the child subtree and I2 the rest, both about the joint axis:
        the inertia a free-floating two-body system shows to the joint (used to predict an
        oscillator's torque, tau = I theta''). The simulation itself does not need it: the physics
        engine works with the full mass matrix.
        """
        point, axis = np.array(joint.point_m), np.array(joint.axis)
        child = set(self.subtree(joint.child))
        i1 = sum(lk.inertia_about(point, axis) for lk in self.links if lk.name in child)
        i2 = sum(lk.inertia_about(point, axis) for lk in self.links if lk.name not in child)
        return max(1e-6, i1 * i2 / (i1 + i2))


def unit_axis(x: float, y: float, z: float, fallback: Vec3 = (0.0, 1.0, 0.0)) -> Vec3:
    """Normalize an axis gene triple; a (near) zero vector becomes the fallback (pitch axis)."""
    n = math.sqrt(x * x + y * y + z * z)
    if n < 1e-2:
        return fallback
    return (x / n, y / n, z / n)


def mirror_axis(axis: Vec3) -> Vec3:
    """Mirror a rotation axis through the xz plane (axial vector: (x, y, z) -> (-x, y, -z))."""
    return (-axis[0], axis[1], -axis[2])


def lift_to_ground(links: list[LinkSpec], joints: list[JointSpec], clearance_m: float = 0.0):
    """Translate a zero-pose walker so its lowest point is clearance_m above z = 0."""
    lowest = min(float(lk.corners()[:, 2].min()) for lk in links)
    dz = clearance_m - lowest
    links2 = [
        LinkSpec(lk.name, lk.shape, lk.size_m, lk.mass_kg, _shift(lk.center_m, dz), lk.pitch_rad)
        for lk in links
    ]
    joints2 = [
        JointSpec(j.name, j.parent, j.child, _shift(j.point_m, dz), j.axis, j.joint_set, j.controller)
        for j in joints
    ]
    return links2, joints2


def _shift(p: Vec3, dz: float) -> Vec3:
    return (float(p[0]), float(p[1]), float(p[2] + dz))
