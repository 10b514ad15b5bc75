"""The numbers a robot file holds for each link and joint, computed once for URDF and MJCF.

Link frames are world-aligned in the zero pose and sit at the parent joint (body.py); a link's
inertial frame and geometry sit at its centre, turned by its rotation. urdf.py, the MuJoCo engine's
mjcf.py and its cached-model builder all take these numbers from here, so the files and the
compiled models cannot drift apart. Floats are written exactly (repr), so a file reproduces the
spec bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ppdw_sim.description.body import JointSpec, LinkSpec, WalkerSpec
from ppdw_sim.description.control import Compliance


def exact(x: float) -> str:
    """Exact float text (repr)."""
    return repr(float(x))


def exact_vec(v) -> str:
    """Exact float text of a vector, space separated."""
    return " ".join(exact(x) for x in v)


def quaternion_wxyz(r: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    t = float(np.trace(r))
    if t > 0.0:
        s = 2.0 * math.sqrt(1.0 + t)
        return 0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(max(0.0, 1.0 + r[i, i] - r[j, j] - r[k, k]))
    q = [0.0, 0.0, 0.0, 0.0]
    q[0] = (r[k, j] - r[j, k]) / s
    q[1 + i] = 0.25 * s
    q[1 + j] = (r[j, i] + r[i, j]) / s
    q[1 + k] = (r[k, i] + r[i, k]) / s
    return q[0], q[1], q[2], q[3]


def rpy(r: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (fixed-axis x, y, z) of a rotation matrix."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(r[2, 1], r[2, 2])
        yaw = math.atan2(r[1, 0], r[0, 0])
    else:  # gimbal lock: fold yaw into roll
        roll, yaw = math.atan2(-r[1, 2], r[1, 1]), 0.0
    return roll, pitch, yaw


@dataclass(frozen=True)
class LinkPlacement:
    """One link's numbers (m, kg, kg m^2) in its own frame."""

    frame_m: np.ndarray  # the link frame's world position (zero pose)
    offset_m: np.ndarray  # the link frame relative to its parent's frame (the root: its world position)
    centre_m: np.ndarray  # inertial frame and geometry centre, in the link frame
    rotation: np.ndarray  # orientation of the inertial frame and geometry
    quaternion_wxyz: tuple[float, float, float, float]
    mass_kg: float
    inertia_diag: np.ndarray  # principal inertia about the centre in the geometry frame

    @staticmethod
    def half_size_m(link: LinkSpec) -> list[float]:
        """MuJoCo's geom size: a box's half extents, a cylinder's (radius, half length)."""
        if link.shape == "box":
            return [float(x) for x in np.array(link.size_m) / 2.0]
        if link.shape == "cylinder":
            return [float(link.size_m[0]), float(link.size_m[1] / 2.0)]
        raise ValueError(f"link {link.name}: unknown shape {link.shape!r}")


def link_placement(spec: WalkerSpec, link: LinkSpec, parent_frame: np.ndarray | None) -> LinkPlacement:
    """The numbers of one link (parent_frame: the parent's frame_m, None for the root)."""
    frame = spec.frame_origin(link.name)
    r = link.rotation()
    return LinkPlacement(
        frame_m=frame,
        offset_m=frame if parent_frame is None else frame - parent_frame,
        centre_m=np.array(link.center_m) - frame,
        rotation=r,
        quaternion_wxyz=quaternion_wxyz(r),
        mass_kg=float(link.mass_kg),
        inertia_diag=np.diag(link.local_inertia()),
    )


def hinge_stiffness(joint: JointSpec) -> float:
    """The spring of a movable joint (N m/rad): a compliant joint's elasticity, else 0."""
    return joint.controller.elasticity if isinstance(joint.controller, Compliance) else 0.0
