"""WalkerSpec -> URDF text, valid for pybullet and for robot_state_publisher / RViz / Foxglove.

Link frames are world-aligned in the zero pose and sit at the parent joint (see body.py), so each
joint origin is a pure translation and each joint axis is the world axis. Revolute joints get wide
limits (+-pi); the walkers' joints are unlimited in the paper.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from ppdw_sim.description.body import LinkSpec, WalkerSpec
from ppdw_sim.description.placement import exact as _f
from ppdw_sim.description.placement import exact_vec as _vec
from ppdw_sim.description.placement import link_placement, rpy

COLOURS = {
    "torso": "0.85 0.45 0.2 1",
    "leg": "0.3 0.5 0.8 1",
    "foot": "0.25 0.25 0.25 1",
    "other": "0.7 0.7 0.7 1",
}


def _material(name: str) -> str:
    key = (
        "torso"
        if "torso" in name or "body" in name
        else "foot"
        if "foot" in name
        else ("leg" if any(k in name for k in ("thigh", "shin", "leg")) else "other")
    )
    return f'<material name="{key}"><color rgba="{COLOURS[key]}"/></material>'


def _geometry(link: LinkSpec) -> str:
    if link.shape == "box":
        return f'<geometry><box size="{_vec(link.size_m)}"/></geometry>'
    if link.shape == "cylinder":
        return f'<geometry><cylinder radius="{_f(link.size_m[0])}" length="{_f(link.size_m[1])}"/></geometry>'
    raise ValueError(f"link {link.name}: unknown shape {link.shape!r}")


def _link_xml(spec: WalkerSpec, link: LinkSpec) -> str:
    at = link_placement(spec, link, None)
    origin = f'<origin xyz="{_vec(at.centre_m)}" rpy="{_vec(rpy(at.rotation))}"/>'
    ixx, iyy, izz = (float(x) for x in at.inertia_diag)
    return (
        f"  <link name={quoteattr(link.name)}>\n"
        f'    <inertial>{origin}<mass value="{_f(at.mass_kg)}"/>'
        f'<inertia ixx="{_f(ixx)}" ixy="0" ixz="0" iyy="{_f(iyy)}" iyz="0" izz="{_f(izz)}"/></inertial>\n'
        f"    <visual>{origin}{_geometry(link)}{_material(link.name)}</visual>\n"
        f"    <collision>{origin}{_geometry(link)}</collision>\n"
        f"  </link>\n"
    )


def to_urdf(spec: WalkerSpec, robot_name: str | None = None) -> str:
    """URDF XML text of a walker."""
    name = robot_name or f"ppdw_{spec.family}"
    parts = [f'<?xml version="1.0"?>\n<robot name={quoteattr(name)}>\n']
    for link in spec.links:
        parts.append(_link_xml(spec, link))
    for j in spec.joints:
        offset = np.array(j.point_m) - spec.frame_origin(j.parent)
        kind = "fixed" if j.controller is None else "revolute"
        body = f'    <parent link="{j.parent}"/><child link="{j.child}"/><origin xyz="{_vec(offset)}" rpy="0 0 0"/>\n'
        if kind == "revolute":
            body += (
                f'    <axis xyz="{_vec(j.axis)}"/>'
                f'<limit lower="{_f(-math.pi)}" upper="{_f(math.pi)}" effort="1000" velocity="1000"/>'
                '<dynamics damping="0" friction="0"/>\n'
            )
        parts.append(f'  <joint name={quoteattr(j.name)} type="{kind}">\n{body}  </joint>\n')
    parts.append("</robot>\n")
    return "".join(parts)
