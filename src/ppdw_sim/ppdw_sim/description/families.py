"""Body families: decoded genome parameters -> WalkerSpec (sections 3.1, 4 and 5 of the paper).

Every family is contralaterally symmetric about the xz plane: right-side links mirror the left
ones (y -> -y), right joint axes are mirrored axial vectors, right oscillators run in anti-phase,
and both sides of a joint set share one elasticity/viscosity or amplitude; all oscillators share
one cycle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ppdw_sim.description.body import (
    JointSpec,
    LinkSpec,
    Vec3,
    WalkerSpec,
    lift_to_ground,
    mirror_axis,
    rot_y,
    unit_axis,
)
from ppdw_sim.description.bottle import build_bottle
from ppdw_sim.description.control import Compliance, JointController, Oscillator
from ppdw_sim.description.genome import BIPED_SETS, QUADRUPED_SETS, SINGLE_ACTUATOR_CHOICES, decode_parameters
from ppdw_sim.experiment.config import ExperimentConfig
from ppdw_sim.experiment.kit_config import BOTTLE_BODIES, ActuatorConfig, KitConfig

LIMB_SECTION_M = 0.1  # Table 5: link length and width of torso, thigh and shin
FOOT_HEIGHT_M = 0.05  # Table 5
HIP_RADIUS_M = 0.05  # Table 5 "Radium"
LEG_Y_M = 0.1  # lateral position of the lower hip joints (hip radius + half a thigh width)
ROLL_AXIS: Vec3 = (1.0, 0.0, 0.0)  # Table 4: the torso axis is fixed
PITCH_AXIS: Vec3 = (0.0, 1.0, 0.0)


def _segment(top: np.ndarray, height: float, pitch: float, up: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Centre and far end of a link of given height hanging down (or standing up) from `top`."""
    d = rot_y(pitch) @ np.array([0.0, 0.0, height if up else -height])
    return top + d / 2.0, top + d


def _v(p: np.ndarray | Sequence[float]) -> Vec3:
    return (float(p[0]), float(p[1]), float(p[2]))


def _controller(p: dict, set_name: str, actuated: bool, side: str) -> JointController:
    """Oscillator (right side in anti-phase) or spring-damper of a joint set."""
    if actuated:
        return Oscillator(
            float(p[f"{set_name}.amplitude"]), float(p["cycle"]), math.pi if side == "r" else 0.0
        )
    return Compliance(float(p[f"{set_name}.elasticity"]), float(p[f"{set_name}.viscosity"]))


def _axis(p: dict, set_name: str) -> Vec3:
    return unit_axis(p[f"{set_name}.axis_x"], p[f"{set_name}.axis_y"], p[f"{set_name}.axis_z"])


def actuation(family: str, p: dict, sets: Sequence[str]) -> dict[str, bool]:
    """Which joint sets are oscillators: by switch gene, by Table 9 selection, or all (active); ``p``
    is :func:`~ppdw_sim.description.genome.decode_parameters`' output (the report counts a population
    with it without building walkers)."""
    if family == "biped_active":
        return {s: True for s in sets}
    if family == "biped_single_actuator":
        chosen = SINGLE_ACTUATOR_CHOICES[int(p["actuated_set"])]
        members = ("upper_hip", "lower_hip") if chosen == "hip" else (chosen,)
        return {s: s in members for s in sets}
    return {s: bool(p[f"{s}.actuated"]) for s in sets}


def _finish(family: str, links: list[LinkSpec], joints: list[JointSpec], feet: Sequence[str], p: dict):
    links, joints = lift_to_ground(links, joints)
    return WalkerSpec(family, tuple(links), tuple(joints), tuple(feet), dict(p))


def build_biped(family: str, p: dict, total_mass_kg: float) -> WalkerSpec:
    """The 9-link, 8-DOF biped of Tables 4-5 (also single-actuator and active-only variants)."""
    act = actuation(family, p, BIPED_SETS)
    w = {k: float(p[f"mass.{k}"]) for k in ("torso", "hip", "thigh", "shin", "foot")}
    scale = total_mass_kg / (w["torso"] + w["hip"] + 2 * (w["thigh"] + w["shin"] + w["foot"]))
    s = LIMB_SECTION_M
    links = [LinkSpec("hip", "cylinder", (HIP_RADIUS_M, 2 * LEG_Y_M, 0.0), w["hip"] * scale, (0.0, 0.0, 0.0))]
    joints: list[JointSpec] = []
    top = np.array([0.0, 0.0, HIP_RADIUS_M])
    parent, joint, jset, axis = "hip", "upper_hip", "upper_hip", _axis(p, "upper_hip")
    for name in ("lower_torso", "upper_torso"):
        h, pitch = float(p[f"{name}.height"]), float(p[f"{name}.pitch"])
        centre, end = _segment(top, h, pitch, up=True)
        links.append(LinkSpec(name, "box", (s, s, h), w["torso"] * scale / 2, _v(centre), pitch))
        joints.append(
            JointSpec(joint, parent, name, _v(top), axis, jset, _controller(p, jset, act[jset], "c"))
        )
        top, parent, joint, jset, axis = end, name, "torso", "torso", ROLL_AXIS
    for side, sign in (("l", 1.0), ("r", -1.0)):
        top, parent = np.array([0.0, sign * LEG_Y_M, 0.0]), "hip"
        for link, jset in (("thigh", "lower_hip"), ("shin", "knee")):
            h, pitch = float(p[f"{link}.height"]), float(p[f"{link}.pitch"])
            centre, end = _segment(top, h, pitch)
            axis = _axis(p, jset) if side == "l" else mirror_axis(_axis(p, jset))
            links.append(LinkSpec(f"{link}_{side}", "box", (s, s, h), w[link] * scale, _v(centre), pitch))
            ctrl = _controller(p, jset, act[jset], side)
            joints.append(JointSpec(f"{jset}_{side}", parent, f"{link}_{side}", _v(top), axis, jset, ctrl))
            top, parent = end, f"{link}_{side}"
        pitch = float(p["foot.pitch"])
        offset = np.array([0.0, sign * float(p["foot.y_offset"]), 0.0])
        centre = top + offset + rot_y(pitch) @ np.array([0.0, 0.0, -FOOT_HEIGHT_M / 2])
        size = (float(p["foot.length"]), float(p["foot.width"]), FOOT_HEIGHT_M)
        links.append(LinkSpec(f"foot_{side}", "box", size, w["foot"] * scale, _v(centre), pitch))
        axis = _axis(p, "ankle") if side == "l" else mirror_axis(_axis(p, "ankle"))
        ctrl = _controller(p, "ankle", act["ankle"], side)
        joints.append(JointSpec(f"ankle_{side}", parent, f"foot_{side}", _v(top), axis, "ankle", ctrl))
    return _finish(family, links, joints, ("foot_l", "foot_r"), p)


def build_quadruped(family: str, p: dict, total_mass_kg: float) -> WalkerSpec:
    """Section 5's quadruped family: front/rear torso (torso joint), 4 two-link legs."""
    act = actuation(family, p, QUADRUPED_SETS)
    w = {k: float(p[f"mass.{k}"]) for k in ("front_torso", "rear_torso", "upper_leg", "lower_leg")}
    scale = total_mass_kg / (w["front_torso"] + w["rear_torso"] + 4 * (w["upper_leg"] + w["lower_leg"]))
    lf, lr, width, s = (
        float(p["front_torso.length"]),
        float(p["rear_torso.length"]),
        float(p["torso.width"]),
        0.1,
    )
    links = [
        LinkSpec("front_torso", "box", (lf, width, s), w["front_torso"] * scale, (lf / 2, 0.0, 0.0)),
        LinkSpec("rear_torso", "box", (lr, width, s), w["rear_torso"] * scale, (-lr / 2, 0.0, 0.0)),
    ]
    torso_ctrl = _controller(p, "torso", act["torso"], "c")
    joints = [
        JointSpec("torso", "front_torso", "rear_torso", (0.0, 0.0, 0.0), ROLL_AXIS, "torso", torso_ctrl)
    ]
    feet: list[str] = []
    y = width / 2 + s / 2
    for end, body, x, upper_set, lower_set in (
        ("front", "front_torso", lf - s / 2, "shoulder", "elbow"),
        ("rear", "rear_torso", -lr + s / 2, "hip", "knee"),
    ):
        for side, sign in (("l", 1.0), ("r", -1.0)):
            top, parent = np.array([x, sign * y, 0.0]), body
            for seg, jset, mass in (("upper", upper_set, "upper_leg"), ("lower", lower_set, "lower_leg")):
                h, pitch = float(p[f"{seg}_{end}.height"]), float(p[f"{seg}_{end}.pitch"])
                centre, bottom = _segment(top, h, pitch)
                name = f"{seg}_{end}_{side}"
                axis = _axis(p, jset) if side == "l" else mirror_axis(_axis(p, jset))
                links.append(LinkSpec(name, "box", (s, s, h), w[mass] * scale, _v(centre), pitch))
                ctrl = _controller(p, jset, act[jset], side)
                joints.append(JointSpec(f"{jset}_{side}", parent, name, _v(top), axis, jset, ctrl))
                top, parent = bottom, name
            feet.append(parent)
    return _finish(family, links, joints, feet, p)


def _rigid_leg(links, joints, parent, top, side, p, mass_leg, mass_foot, jset, ctrl, prefix=""):
    """A one-link leg on a compliant pitch joint with a foot fixed at its end (PPDW families)."""
    h, pitch = float(p["leg.height"]), float(p["leg.pitch"])
    centre, bottom = _segment(top, h, pitch)
    leg = f"{prefix}leg_{side}"
    links.append(LinkSpec(leg, "box", (0.1, 0.1, h), mass_leg, _v(centre), pitch))
    joints.append(JointSpec(f"{jset}_{side}", parent, leg, _v(top), PITCH_AXIS, jset, ctrl))
    size = (float(p["foot.length"]), float(p["foot.width"]), FOOT_HEIGHT_M)
    foot_centre = bottom + np.array([0.0, 0.0, -FOOT_HEIGHT_M / 2])
    links.append(LinkSpec(f"{prefix}foot_{side}", "box", size, mass_foot, _v(foot_centre)))
    joints.append(
        JointSpec(f"{prefix}foot_{side}_fixed", leg, f"{prefix}foot_{side}", _v(bottom), PITCH_AXIS, "foot")
    )
    return f"{prefix}foot_{side}"


def build_ppdw(family: str, p: dict, total_mass_kg: float) -> WalkerSpec:
    """The hand-designed one-motor walkers of Fig. 13: actuated torso roll, compliant hips, rigid legs.

    Biped: a torso box on a pelvis by the actuated torso joint; two rigid legs with fixed feet on
    compliant hip pitch joints. Quadruped: front and rear bodies joined by the actuated torso joint,
    rigid legs on compliant shoulder and hip pitch joints (one elasticity/viscosity for all four).
    Mass: torso.mass_fraction of the total goes to the torso (biped) or both bodies (quadruped); of
    the rest, the biped gives 20% to the pelvis, 30% to each leg and 10% to each foot, the quadruped
    17.5% to each leg and 7.5% to each foot.
    """
    f = float(p["torso.mass_fraction"])
    rest = (1.0 - f) * total_mass_kg
    torso_osc = Oscillator(float(p["torso.amplitude"]), float(p["cycle"]), 0.0)
    hip = Compliance(float(p["hip.elasticity"]), float(p["hip.viscosity"]))
    links: list[LinkSpec] = []
    joints: list[JointSpec] = []
    feet: list[str] = []
    if family == "ppdw_biped":
        h = float(p["torso.height"])
        links.append(
            LinkSpec("pelvis", "cylinder", (HIP_RADIUS_M, 2 * LEG_Y_M, 0.0), 0.2 * rest, (0.0, 0.0, 0.0))
        )
        top = np.array([0.0, 0.0, HIP_RADIUS_M])
        centre, _ = _segment(top, h, 0.0, up=True)
        links.append(LinkSpec("torso", "box", (0.1, 0.2, h), f * total_mass_kg, _v(centre)))
        joints.append(JointSpec("torso", "pelvis", "torso", _v(top), ROLL_AXIS, "torso", torso_osc))
        for side, sign in (("l", 1.0), ("r", -1.0)):
            feet.append(
                _rigid_leg(
                    links,
                    joints,
                    "pelvis",
                    np.array([0.0, sign * LEG_Y_M, 0.0]),
                    side,
                    p,
                    0.3 * rest,
                    0.1 * rest,
                    "hip",
                    hip,
                )
            )
    else:
        length = float(p["torso.length"])
        half = f * total_mass_kg / 2
        links.append(LinkSpec("front_body", "box", (length, 0.2, 0.1), half, (length / 2, 0.0, 0.0)))
        links.append(LinkSpec("rear_body", "box", (length, 0.2, 0.1), half, (-length / 2, 0.0, 0.0)))
        joints.append(
            JointSpec("torso", "front_body", "rear_body", (0.0, 0.0, 0.0), ROLL_AXIS, "torso", torso_osc)
        )
        for body, x, jset in (
            ("front_body", length - 0.05, "shoulder"),
            ("rear_body", -length + 0.05, "hip"),
        ):
            for side, sign in (("l", 1.0), ("r", -1.0)):
                top = np.array([x, sign * 0.15, 0.0])
                prefix = "front_" if jset == "shoulder" else "rear_"
                feet.append(
                    _rigid_leg(
                        links, joints, body, top, side, p, 0.175 * rest, 0.075 * rest, jset, hip, prefix
                    )
                )
    return _finish(family, links, joints, feet, p)


BUILDERS = {
    "biped": build_biped,
    "biped_single_actuator": build_biped,
    "biped_active": build_biped,
    "quadruped": build_quadruped,
    "ppdw_biped": build_ppdw,
    "ppdw_quadruped": build_ppdw,
}


def decode(
    body: str,
    loci: Sequence[float],
    total_mass_kg: float = 20.0,
    kit: KitConfig | None = None,
    actuator: ActuatorConfig | None = None,
) -> WalkerSpec:
    """Genome -> WalkerSpec for a body family; raises ValueError for bad loci.

    kit / actuator: the config's blocks; a servo caps every amplitude at its usable travel, and the
    bottle families need both (they are built of the kit's parts; total_mass_kg is not used).
    """
    servo = actuator if actuator is not None and actuator.is_servo else None
    params = decode_parameters(body, loci, servo.amplitude_max_rad if servo else None)
    if body in BOTTLE_BODIES:
        if kit is None or servo is None:
            raise ValueError(f"body {body!r} is built from a config's kit and actuator blocks (decode_for)")
        return build_bottle(body, params, kit, servo)
    return BUILDERS[body](body, params, total_mass_kg)


def decode_for(config: ExperimentConfig, loci: Sequence[float]) -> WalkerSpec:
    """The walker of a genome under its config (body, total mass, kit and servo)."""
    return decode(config.body, loci, config.total_mass_kg, config.kit, config.actuator)
