"""The real kit in a config (issue 11): the RC servo (`actuator:`) and the bottle parts (`kit:`).

Numbers live in the configs (each with its source); this module holds their fields and checks.
With an actuator, physics.oscillator_torque_limit_nm and physics.oscillator_speed_limit_rad_s (the
limits the episode applies to the actuated joint) default to the servo's stall torque and no-load
speed, so a derated servo (a perturbation) is a smaller physics value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

BOTTLE_BODIES = ("bottle_ppdw", "bottle_ppdw_quadruped")  # the kit's biped and quadruped (Fig. 13)


@dataclass(frozen=True)
class ActuatorConfig:
    """An RC servo as the actuated joint (issue 11), from its datasheet; model "" = the ideal motor.

    The torque-speed line of its DC motor (stall torque at 0 speed, none at the no-load speed), a
    proportional position loop of time constant response_time_s (target speed = error / that,
    at most the no-load speed) inside a deadband, and the target held between pulses.
    """

    model: str = ""  # e.g. "TowerPro MG996R"
    supply_v: float = 0.0  # the voltage the datasheet numbers are for (V)
    stall_torque_nm: float = 0.0
    no_load_speed_rad_s: float = 0.0
    travel_rad: float = 0.0  # +- half travel between the bridge's min_us and max_us
    amplitude_max_rad: float = 0.0  # the amplitude gene's upper bound: inside the travel
    response_time_s: float = 0.0  # position loop time constant
    deadband_rad: float = 0.0
    pulse_period_s: float = 0.02  # the RC pulse frame: a new target every period
    center_us: float = 1500.0  # nominal pulse at 0 rad (to calibrate: docs/servo.md)
    us_per_rad: float = 636.6  # nominal pulse per rad (to calibrate)
    mass_kg: float = 0.0
    source: str = ""

    @property
    def is_servo(self) -> bool:
        """True when a servo is configured (else the ideal motor of physics.*)."""
        return bool(self.model)


@dataclass(frozen=True)
class KitConfig:
    """The bottle kit's parts (issue 11, paper section 5.2): what the bottle bodies are built of."""

    bottle_diameter_m: float = 0.0
    bottle_length_m: float = 0.0
    bottle_mass_kg: float = 0.0
    board_mass_kg: float = 0.0  # the controller board, on the pelvis / front body
    battery_mass_kg: float = 0.0  # the battery pack, inside the torso / rear bottle
    battery_length_m: float = 0.0  # along the bottle
    battery_width_m: float = 0.0  # square section
    glue_per_joint_kg: float = 0.0  # hot glue at each glued joint
    foot_thickness_m: float = 0.0
    foot_areal_density_kg_m2: float = 0.0
    source: str = ""


def check_actuator(c: Any, need: Callable[[bool, str], None]) -> None:
    """The actuator and kit blocks' checks (c: an ExperimentConfig; need(ok, message) raises)."""
    a, p, k = c.actuator, c.physics, c.kit
    need(p.oscillator_speed_limit_rad_s >= 0.0, "physics.oscillator_speed_limit_rad_s must be >= 0")
    if c.body in BOTTLE_BODIES:
        need(a.is_servo, f"actuator: body {c.body!r} needs an actuator block (model, stall torque, ...)")
        for name in ("bottle_diameter_m", "bottle_length_m", "bottle_mass_kg", "battery_mass_kg",
                     "battery_length_m", "battery_width_m", "foot_thickness_m"):  # fmt: skip
            need(getattr(k, name) > 0.0, f"kit.{name}: body {c.body!r} needs it > 0")
        from ppdw_sim.description.genome import BATTERY_POSITION_RANGE_M, LEG_LENGTH_RANGE_M

        need(
            LEG_LENGTH_RANGE_M[1] <= k.bottle_length_m,
            "kit.bottle_length_m: shorter than the longest leg gene",
        )
        lo, hi = BATTERY_POSITION_RANGE_M
        need(
            k.battery_length_m / 2 <= lo and hi + k.battery_length_m / 2 <= k.bottle_length_m,
            "kit.battery_length_m: the pack does not fit in the bottle over the battery.position_m range",
        )
    if not a.is_servo:
        need(p.oscillator_speed_limit_rad_s == 0.0, "physics.oscillator_speed_limit_rad_s needs an actuator")
        return
    for name in ("stall_torque_nm", "no_load_speed_rad_s", "travel_rad", "amplitude_max_rad",
                 "response_time_s", "pulse_period_s", "us_per_rad"):  # fmt: skip
        need(getattr(a, name) > 0.0, f"actuator.{name}: {getattr(a, name)} must be > 0")
    need(a.deadband_rad >= 0.0, "actuator.deadband_rad must be >= 0")
    need(a.amplitude_max_rad < a.travel_rad, "actuator.amplitude_max_rad must be < actuator.travel_rad")
    need(
        0.0 < p.oscillator_torque_limit_nm <= a.stall_torque_nm,
        "physics.oscillator_torque_limit_nm: with an actuator, at most its stall_torque_nm",
    )
    need(
        0.0 < p.oscillator_speed_limit_rad_s <= a.no_load_speed_rad_s,
        "physics.oscillator_speed_limit_rad_s: with an actuator, in (0, its no_load_speed_rad_s]",
    )


def servo_defaults(data: dict[str, Any]) -> dict[str, Any]:
    """Fill physics' torque and speed limits from the actuator's datasheet where not given."""
    act = data.get("actuator")
    if not isinstance(act, dict) or not act.get("model"):
        return data
    phys = dict(data.get("physics") or {})
    if not isinstance(data.get("physics", {}), dict):
        return data
    for key, src in (("oscillator_torque_limit_nm", "stall_torque_nm"),
                     ("oscillator_speed_limit_rad_s", "no_load_speed_rad_s")):  # fmt: skip
        if key not in phys and src in act:
            phys[key] = act[src]
    return {**data, "physics": phys}
