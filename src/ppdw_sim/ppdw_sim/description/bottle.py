"""The bottle kit's walkers (issue 11; paper section 5.2, Fig. 13): PET bottles, one RC servo, glue.

Every size and mass comes from the config's ``kit:`` and ``actuator:`` blocks (each number with
its source there); the genes are what a builder changes (genome.py: leg length and pitch, foot
size, hip spring and damping, battery position, servo amplitude and cycle). A standing bottle is a
box of its bounding size (diameter x diameter x length), a bottle lying across is a cylinder; a
leg is a bottle cut to length (mass in proportion), its end cut parallel to the floor; feet are
cardboard soles (area x areal density) glued flat under the leg's lowest point, centred below its
axis; each glued joint adds kit.glue_per_joint_kg.

- ``bottle_ppdw`` (Fig. 13a): a pelvis bottle lying across (y) holding the servo case and the
  board; the torso bottle standing on the servo horn (actuated roll joint at the pelvis top) with
  the battery pack inside at battery.position_m above the servo axis; two rigid legs under the
  pelvis ends on compliant hip pitch joints, a sole glued under each.
- ``bottle_ppdw_quadruped`` (Fig. 13b): a front bottle (servo case and board) and a rear bottle
  (battery inside, battery.position_m behind the servo axis) end to end along x, joined by the
  servo (actuated roll joint); four rigid legs glued on their sides at the outer ends on compliant
  pitch joints (shoulders front, hips rear), one spring and damper for all four.
"""

from __future__ import annotations

import numpy as np

from ppdw_sim.description.body import JointSpec, LinkSpec, Vec3, WalkerSpec, lift_to_ground, rot_y
from ppdw_sim.description.control import Compliance, Oscillator
from ppdw_sim.experiment.kit_config import ActuatorConfig, KitConfig

ROLL_AXIS: Vec3 = (1.0, 0.0, 0.0)
PITCH_AXIS: Vec3 = (0.0, 1.0, 0.0)


def _v(p) -> Vec3:
    return (float(p[0]), float(p[1]), float(p[2]))


def _leg(kit: KitConfig, p: dict, parent: str, top: np.ndarray, name: str, jset: str, hip: Compliance):
    """A cut bottle hanging from `top` on a compliant pitch joint, a sole glued under it."""
    d, length, pitch = kit.bottle_diameter_m, float(p["leg.length_m"]), float(p["leg.pitch"])
    down = rot_y(pitch) @ np.array([0.0, 0.0, -length])
    mass = kit.bottle_mass_kg * length / kit.bottle_length_m + kit.glue_per_joint_kg
    leg = LinkSpec(f"leg_{name}", "box", (d, d, length), mass, _v(top + down / 2), pitch)
    fl, fw, ft = float(p["foot.length_m"]), float(p["foot.width_m"]), kit.foot_thickness_m
    foot_mass = fl * fw * kit.foot_areal_density_kg_m2 + kit.glue_per_joint_kg
    bottom = top + down
    # The leg is cut parallel to the floor and the sole glued flat under its lowest rim: a pitched
    # bottle would otherwise stand on its rim, the sole in the air.
    lowest = float(leg.corners()[:, 2].min())
    foot = LinkSpec(
        f"foot_{name}", "box", (fl, fw, ft), foot_mass, (float(bottom[0]), float(bottom[1]), lowest - ft / 2)
    )
    joints = [
        JointSpec(f"{jset}_{name[-1]}", parent, leg.name, _v(top), PITCH_AXIS, jset, hip),
        JointSpec(f"foot_{name}_fixed", leg.name, foot.name, _v(bottom), PITCH_AXIS, "foot"),
    ]
    return [leg, foot], joints, foot.name


def _battery(kit: KitConfig, parent: str, centre: np.ndarray, along_x: bool) -> tuple[LinkSpec, JointSpec]:
    w, length = kit.battery_width_m, kit.battery_length_m
    size = (length, w, w) if along_x else (w, w, length)
    link = LinkSpec("battery", "box", size, kit.battery_mass_kg, _v(centre))
    return link, JointSpec("battery_fixed", parent, "battery", _v(centre), PITCH_AXIS, "battery")


def build_bottle(family: str, p: dict, kit: KitConfig, servo: ActuatorConfig) -> WalkerSpec:
    """Decoded bottle-kit parameters -> WalkerSpec (module doc)."""
    d, lb, r, glue = (
        kit.bottle_diameter_m,
        kit.bottle_length_m,
        kit.bottle_diameter_m / 2,
        kit.glue_per_joint_kg,
    )
    torso = Oscillator(float(p["torso.amplitude"]), float(p["cycle"]), 0.0)
    hip = Compliance(float(p["hip.elasticity"]), float(p["hip.viscosity"]))
    holder = kit.bottle_mass_kg + servo.mass_kg + kit.board_mass_kg + glue  # the servo case's bottle
    pos = float(p["battery.position_m"])
    links: list[LinkSpec] = []
    joints: list[JointSpec] = []
    feet: list[str] = []
    if family == "bottle_ppdw":
        links.append(LinkSpec("pelvis", "cylinder", (r, lb, 0.0), holder, (0.0, 0.0, 0.0)))
        top = np.array([0.0, 0.0, r])
        links.append(
            LinkSpec("torso", "box", (d, d, lb), kit.bottle_mass_kg + glue, _v(top + [0, 0, lb / 2]))
        )
        joints.append(JointSpec("torso", "pelvis", "torso", _v(top), ROLL_AXIS, "torso", torso))
        battery, fixed = _battery(kit, "torso", top + [0.0, 0.0, pos], along_x=False)
        links.append(battery)
        joints.append(fixed)
        y = lb / 2 - r
        for side, sign in (("l", 1.0), ("r", -1.0)):
            ls, js, foot = _leg(kit, p, "pelvis", np.array([0.0, sign * y, 0.0]), side, "hip", hip)
            links += ls
            joints += js
            feet.append(foot)
    elif family == "bottle_ppdw_quadruped":
        links.append(LinkSpec("front_body", "box", (lb, d, d), holder, (lb / 2, 0.0, 0.0)))
        links.append(LinkSpec("rear_body", "box", (lb, d, d), kit.bottle_mass_kg + glue, (-lb / 2, 0.0, 0.0)))
        joints.append(
            JointSpec("torso", "front_body", "rear_body", (0.0, 0.0, 0.0), ROLL_AXIS, "torso", torso)
        )
        battery, fixed = _battery(kit, "rear_body", np.array([-pos, 0.0, 0.0]), along_x=True)
        links.append(battery)
        joints.append(fixed)
        for body, x, jset, end in (
            ("front_body", lb - r, "shoulder", "front"),
            ("rear_body", r - lb, "hip", "rear"),
        ):
            for side, sign in (("l", 1.0), ("r", -1.0)):
                top = np.array([x, sign * d, 0.0])
                ls, js, foot = _leg(kit, p, body, top, f"{end}_{side}", jset, hip)
                links += ls
                joints += js
                feet.append(foot)
    else:
        raise ValueError(f"not a bottle body family: {family!r}")
    links, joints = lift_to_ground(links, joints)
    return WalkerSpec(family, tuple(links), tuple(joints), tuple(feet), dict(p))
