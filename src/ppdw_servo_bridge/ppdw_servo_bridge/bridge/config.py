"""Parameter sets of the nodes as validated dataclasses (no ROS: values come in as a flat mapping).

The bridge's parameters are flat ROS names: globals such as ``port`` and ``timeout_s``, and one
block per joint, ``<joint>.channel``, ``<joint>.center_us``, ... (a params file nests them).
:func:`bridge_config` validates a complete set and raises ``ValueError`` with a readable reason;
the node uses it both at start and to vet parameter changes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ppdw_servo_bridge.bridge.calibration import JointCalibration
from ppdw_servo_bridge.bridge.drivers import PROTOCOLS, make_driver

#: Global bridge parameters and their defaults.
BRIDGE_DEFAULTS: dict[str, Any] = {
    "port": "/dev/ttyACM0",
    "baud": 115200,
    "protocol": "maestro",
    "device_number": 12,
    "crc": False,
    "timeout_s": 0.5,
    "max_send_rate_hz": 100.0,
    "state_rate_hz": 20.0,
    "readback": True,
    "diagnostics_rate_hz": 1.0,
    "hardware_timeout_s": 0.0,
    "read_timeout_s": 0.05,
    "reconnect_min_s": 0.2,
    "reconnect_max_s": 2.0,
    "wait_for_port": False,
    "joints": ["torso"],
}
#: Per-joint parameters (``<joint>.<key>``) and their defaults.
JOINT_DEFAULTS: dict[str, Any] = {
    "channel": 0,
    "center_us": 1500.0,
    "us_per_rad": 636.6,
    "min_us": 1000.0,
    "max_us": 2000.0,
    "safe_rad": 0.0,
    "speed_us_s": 0.0,
    "acceleration": 0,
}
#: Parameters a running bridge accepts changes to (the calibration and the watchdog timeout).
DYNAMIC_GLOBALS = ("timeout_s",)
DYNAMIC_JOINT_KEYS = ("center_us", "us_per_rad", "min_us", "max_us", "safe_rad")


def parse_safe_rad(value: Any) -> float | None:
    """A safe pose value: a number (rad), or "off" (None: stop the pulses).

    YAML reads an unquoted ``off`` as the boolean false, so false means "off" too.
    """
    if value is False or (isinstance(value, str) and value.strip().lower() == "off"):
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f'safe_rad must be a finite angle (rad) or "off", got {value!r}')
    return float(value)


@dataclass(frozen=True)
class BridgeConfig:
    """Validated bridge configuration."""

    port: str
    baud: int
    protocol: str
    device_number: int
    crc: bool
    timeout_s: float
    max_send_rate_hz: float
    state_rate_hz: float
    readback: bool
    diagnostics_rate_hz: float
    hardware_timeout_s: float
    read_timeout_s: float
    reconnect_min_s: float
    reconnect_max_s: float
    wait_for_port: bool
    joints: tuple[JointCalibration, ...]

    @property
    def keepalive_s(self) -> float:
        """Longest silence (s) allowed on the line so the Maestro's own serial timeout never trips."""
        return self.hardware_timeout_s / 4.0 if self.hardware_timeout_s > 0 else 0.0


def _positive(values: Mapping[str, Any], key: str, allow_zero: bool = False) -> float:
    v = values[key]
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ValueError(f"{key} must be a finite number, got {v!r}")
    if v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{key} must be {'>= 0' if allow_zero else '> 0'}, got {v}")
    return float(v)


def joint_keys(joint: str) -> list[str]:
    """Flat parameter names of one joint's block."""
    return [f"{joint}.{k}" for k in JOINT_DEFAULTS]


def bridge_config(values: Mapping[str, Any]) -> BridgeConfig:
    """Validate flat bridge parameters (missing ones take their defaults); ValueError if invalid."""
    v = {**BRIDGE_DEFAULTS, **values}
    if v["protocol"] not in PROTOCOLS:
        raise ValueError(f"protocol must be one of {', '.join(PROTOCOLS)}, got {v['protocol']!r}")
    if not isinstance(v["port"], str) or not v["port"]:
        raise ValueError("port must be a device path or pyserial URL")
    if not isinstance(v["device_number"], int) or not 0 <= v["device_number"] <= 127:
        raise ValueError(f"device_number must be in [0, 127], got {v['device_number']!r}")
    if not isinstance(v["baud"], int) or v["baud"] <= 0:
        raise ValueError(f"baud must be a positive int, got {v['baud']!r}")
    names = list(v["joints"])
    if not names or len(set(names)) != len(names) or not all(isinstance(n, str) and n for n in names):
        raise ValueError(f"joints must be a non-empty list of distinct names, got {names!r}")
    joints = []
    for name in names:
        j = {k: v.get(f"{name}.{k}", d) for k, d in JOINT_DEFAULTS.items()}
        joints.append(
            JointCalibration(
                name=name,
                channel=j["channel"],
                center_us=j["center_us"],
                us_per_rad=j["us_per_rad"],
                min_us=j["min_us"],
                max_us=j["max_us"],
                safe_rad=parse_safe_rad(j["safe_rad"]),
                speed_us_s=j["speed_us_s"],
                acceleration=j["acceleration"],
            )
        )
    channels = [j.channel for j in joints]
    if len(set(channels)) != len(channels):
        raise ValueError(f"two joints share a channel: {dict(zip(names, channels, strict=True))}")
    driver = make_driver(v["protocol"], v["device_number"], bool(v["crc"]))
    low, high = driver.pulse_range_us
    for j in joints:
        if j.min_us < low or j.max_us > high:
            raise ValueError(
                f"{j.name}: limits [{j.min_us}, {j.max_us}] us exceed {driver.name}'s [{low}, {high}] us"
            )
        try:
            driver.targets({j.channel: j.center_us})
        except ValueError as exc:
            raise ValueError(f"{j.name}: {exc}") from None
    driver.connect(joints)  # raises for speeds/accelerations the protocol cannot carry
    for key in ("timeout_s", "max_send_rate_hz", "state_rate_hz", "diagnostics_rate_hz", "read_timeout_s"):
        _positive(v, key)
    _positive(v, "hardware_timeout_s", allow_zero=True)
    if v["hardware_timeout_s"] > 0 and v["protocol"] == "ssc32":
        raise ValueError("hardware_timeout_s is a Maestro setting; the SSC-32 has no serial timeout")
    if not 0 < _positive(v, "reconnect_min_s") <= _positive(v, "reconnect_max_s"):
        raise ValueError("reconnect_min_s must not exceed reconnect_max_s")
    return BridgeConfig(
        port=v["port"],
        baud=v["baud"],
        protocol=v["protocol"],
        device_number=v["device_number"],
        crc=bool(v["crc"]),
        timeout_s=float(v["timeout_s"]),
        max_send_rate_hz=float(v["max_send_rate_hz"]),
        state_rate_hz=float(v["state_rate_hz"]),
        readback=bool(v["readback"]),
        diagnostics_rate_hz=float(v["diagnostics_rate_hz"]),
        hardware_timeout_s=float(v["hardware_timeout_s"]),
        read_timeout_s=float(v["read_timeout_s"]),
        reconnect_min_s=float(v["reconnect_min_s"]),
        reconnect_max_s=float(v["reconnect_max_s"]),
        wait_for_port=bool(v["wait_for_port"]),
        joints=tuple(joints),
    )


def parse_joint_map(entries: Sequence[str]) -> dict[str, str]:
    """``["sim:physical", ...]`` to {sim joint: physical joint}, in order; ValueError if malformed."""
    out: dict[str, str] = {}
    for entry in entries:
        sim, sep, phys = (s.strip() for s in str(entry).partition(":"))
        if not sep or not sim or not phys:
            raise ValueError(f'joint_map entries look like "sim_joint:physical_joint", got {entry!r}')
        if sim in out:
            raise ValueError(f"joint_map maps {sim!r} twice")
        if phys in out.values():
            raise ValueError(f"joint_map maps two joints to {phys!r}")
        out[sim] = phys
    return out
