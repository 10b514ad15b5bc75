"""Joint angle <-> servo pulse, and the one safety clamp of the bridge.

``pulse_us = center_us + us_per_rad * angle_rad`` (a negative us_per_rad reverses the servo). Every
command the bridge sends passes :meth:`SafetyLimiter.pulses_us`, which clamps the pulse to the
joint's [min_us, max_us] and logs a throttled warning when it does; codecs never clamp.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from ppdw_servo_bridge.bridge.logutil import ThrottledLogger

_LOG = logging.getLogger(__name__)


def _finite(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class JointCalibration:
    """One servo joint: channel, calibration (us, us/rad), pulse limits (us) and safe pose (rad).

    safe_rad None means "off": the safe action stops the pulses instead of holding an angle.
    speed_us_s (0 = unlimited) and acceleration (Maestro units, 0 = unlimited) are sent to the
    controller when it connects.
    """

    name: str
    channel: int
    center_us: float = 1500.0
    us_per_rad: float = 636.6
    min_us: float = 1000.0
    max_us: float = 2000.0
    safe_rad: float | None = 0.0
    speed_us_s: float = 0.0
    acceleration: int = 0

    def __post_init__(self) -> None:
        if not self.name or not isinstance(self.name, str):
            raise ValueError(f"joint name must be a non-empty string, got {self.name!r}")
        if isinstance(self.channel, bool) or not isinstance(self.channel, int) or self.channel < 0:
            raise ValueError(f"{self.name}.channel must be an int >= 0, got {self.channel!r}")
        for key in ("center_us", "us_per_rad", "min_us", "max_us", "speed_us_s"):
            object.__setattr__(self, key, _finite(f"{self.name}.{key}", getattr(self, key)))
        if self.us_per_rad == 0.0:
            raise ValueError(f"{self.name}.us_per_rad must not be 0")
        if not self.min_us < self.max_us:
            raise ValueError(f"{self.name}: min_us {self.min_us} must be below max_us {self.max_us}")
        if not self.min_us <= self.center_us <= self.max_us:
            raise ValueError(
                f"{self.name}: center_us {self.center_us} outside [{self.min_us}, {self.max_us}]"
            )
        if self.speed_us_s < 0.0:
            raise ValueError(f"{self.name}.speed_us_s must be >= 0, got {self.speed_us_s}")
        if isinstance(self.acceleration, bool) or not isinstance(self.acceleration, int):
            raise ValueError(f"{self.name}.acceleration must be an int, got {self.acceleration!r}")
        if not 0 <= self.acceleration <= 255:
            raise ValueError(f"{self.name}.acceleration must be in [0, 255], got {self.acceleration}")
        if self.safe_rad is not None:
            object.__setattr__(self, "safe_rad", _finite(f"{self.name}.safe_rad", self.safe_rad))
            safe = self.pulse_us(self.safe_rad)
            if not self.min_us <= safe <= self.max_us:
                raise ValueError(
                    f"{self.name}: safe_rad {self.safe_rad} maps to {safe:.1f} us, "
                    f"outside [{self.min_us}, {self.max_us}]"
                )

    def pulse_us(self, angle_rad: float) -> float:
        """Pulse width (us) for angle_rad, not clamped."""
        return self.center_us + self.us_per_rad * angle_rad

    def angle_rad(self, pulse_us: float) -> float:
        """Joint angle (rad) of a pulse width (us)."""
        return (pulse_us - self.center_us) / self.us_per_rad

    @property
    def safe_pulse_us(self) -> float | None:
        """Pulse of the safe pose (us), or None when the safe action is "off"."""
        return None if self.safe_rad is None else self.pulse_us(self.safe_rad)

    def clamp_pulse_us(self, pulse_us: float) -> float:
        """pulse_us limited to [min_us, max_us]."""
        return min(self.max_us, max(self.min_us, pulse_us))


class SafetyLimiter:
    """The bridge's one clamp: angles (rad) -> pulses (us) within each joint's limits, logged."""

    def __init__(
        self,
        joints: Mapping[str, JointCalibration],
        warn_period_s: float = 1.0,
        clock: Callable[[], float] = time.monotonic,
        logger: logging.Logger = _LOG,
    ) -> None:
        self.joints = dict(joints)
        self.clamped_count = 0
        self._log = ThrottledLogger(logger, warn_period_s, clock)

    def pulses_us(self, angles_rad: Mapping[str, float]) -> dict[str, float]:
        """Clamped pulse (us) of each joint in angles_rad (names must be known joints)."""
        out: dict[str, float] = {}
        for name, angle in angles_rad.items():
            cal = self.joints[name]
            raw = cal.pulse_us(angle)
            pulse = cal.clamp_pulse_us(raw)
            if pulse != raw:
                self.clamped_count += 1
                self._log.warning(
                    f"clamp:{name}",
                    f"joint {name}: {angle:+.3f} rad -> {raw:.1f} us clamped to {pulse:.1f} us "
                    f"(limits [{cal.min_us:.0f}, {cal.max_us:.0f}] us)",
                )
            out[name] = pulse
        return out
