"""The bridge's logic without ROS: validate commands, clamp, rate-limit, watchdog, stop/start, I/O.

:class:`BridgeCore` owns a driver (bytes of one controller) and a transport (the serial port). The
node calls :meth:`BridgeCore.command` from its subscriptions and :meth:`BridgeCore.tick` from a
timer; everything here is synchronous and single-threaded, with an injected clock.

Modes: ``idle`` (no command yet, nothing sent), ``streaming``, ``watchdog`` (no command for
timeout_s: safe pose sent, the next valid command resumes), ``stopped`` (by ~/stop: safe pose held,
commands ignored until ~/start).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Collection, Mapping, Sequence
from enum import StrEnum
from typing import Any

from ppdw_servo_bridge.bridge.calibration import JointCalibration, SafetyLimiter
from ppdw_servo_bridge.bridge.drivers import DeviceQuery, ServoDriver
from ppdw_servo_bridge.bridge.logutil import ThrottledLogger
from ppdw_servo_bridge.bridge.transport import SerialTransport

_LOG = logging.getLogger(__name__)


class Mode(StrEnum):
    """What the bridge is doing with the servos."""

    IDLE = "idle"
    STREAMING = "streaming"
    WATCHDOG = "watchdog"
    STOPPED = "stopped"


class CommandError(ValueError):
    """A command the bridge rejects (it changes nothing)."""


def validate_positions(
    names: Sequence[str], positions: Sequence[float], known: Collection[str]
) -> dict[str, float]:
    """JointState-style names/positions (rad) to {name: angle}; CommandError if anything is off."""
    if not names:
        raise CommandError("no joint names")
    if len(positions) != len(names):
        raise CommandError(f"{len(names)} names but {len(positions)} positions")
    if len(set(names)) != len(names):
        raise CommandError(f"duplicate joint names in {list(names)}")
    unknown = [n for n in names if n not in known]
    if unknown:
        raise CommandError(f"unknown joints {unknown} (known: {sorted(known)})")
    bad = [n for n, p in zip(names, positions, strict=True) if not math.isfinite(p)]
    if bad:
        raise CommandError(f"non-finite positions for {bad}")
    return {n: float(p) for n, p in zip(names, positions, strict=True)}


def validate_array(values: Sequence[float], joint_order: Sequence[str]) -> dict[str, float]:
    """Float64MultiArray-style values in joint_order to {name: angle}; CommandError if invalid."""
    if len(values) != len(joint_order):
        raise CommandError(f"{len(values)} values for {len(joint_order)} joints {list(joint_order)}")
    return validate_positions(list(joint_order), list(values), joint_order)


class BridgeCore:
    """Commands in, bytes out, with the safety behaviour of the bridge (see the module docstring)."""

    def __init__(
        self,
        joints: Sequence[JointCalibration],
        driver: ServoDriver,
        transport: SerialTransport,
        timeout_s: float = 0.5,
        max_send_rate_hz: float = 100.0,
        keepalive_s: float = 0.0,
        clock: Callable[[], float] = time.monotonic,
        warn_period_s: float = 1.0,
    ) -> None:
        self.driver = driver
        self.transport = transport
        self.timeout_s = timeout_s
        self.min_send_interval_s = 1.0 / max_send_rate_hz
        self.keepalive_s = keepalive_s
        self._clock = clock
        self._warn = ThrottledLogger(_LOG, warn_period_s, clock)
        self.set_joints(joints)
        self.mode = Mode.IDLE
        self._targets_us: dict[str, float | None] = {}  # intended pulse per joint (None = off)
        self._pending_us: dict[str, float] = {}
        self._last_command_s = -math.inf
        self._last_send_s = -math.inf
        self._last_traffic_s = -math.inf
        self.counts = {"accepted": 0, "rejected": 0, "ignored_stopped": 0, "writes": 0, "write_failures": 0}
        self.device_errors: list[str] = []
        self.device_error_count = 0

    # --- configuration -------------------------------------------------------------------------
    def set_joints(self, joints: Sequence[JointCalibration]) -> None:
        """Replace the joint calibrations (same names and channels; applied to the next command)."""
        self.joints = {j.name: j for j in joints}
        self.joint_order = [j.name for j in joints]
        previous = getattr(self, "limiter", None)
        self.limiter = SafetyLimiter(self.joints, self._warn.throttle.period_s, self._clock)
        if previous is not None:
            self.limiter.clamped_count = previous.clamped_count

    def connect(self) -> None:
        """Open the port (TransportError if it cannot) and configure the controller."""
        self.transport.open()
        self._on_connect()

    def _on_connect(self) -> None:
        self._write(self.driver.connect(list(self.joints.values())))
        if self._targets_us:
            self._write_pulses(self._targets_us)

    # --- commands ------------------------------------------------------------------------------
    def command(self, angles_rad: Mapping[str, float]) -> bool:
        """Accept validated angles (rad); sends now unless rate-limited. False if ignored (stopped)."""
        if self.mode is Mode.STOPPED:
            self.counts["ignored_stopped"] += 1
            self._warn.warning("stopped", "command ignored: the bridge is stopped (call ~/start)")
            return False
        now = self._clock()
        self.counts["accepted"] += 1
        self._pending_us.update(self.limiter.pulses_us(angles_rad))
        self._last_command_s = now
        if self.mode is not Mode.STREAMING:
            _LOG.info("commands received: streaming (was %s)", self.mode.value)
            self.mode = Mode.STREAMING
        if now - self._last_send_s >= self.min_send_interval_s:
            self._flush(now)
        return True

    def command_joint_state(self, names: Sequence[str], positions: Sequence[float]) -> bool:
        """A JointState command; rejected (warning, nothing changes) if invalid."""
        try:
            angles = validate_positions(names, positions, self.joints)
        except CommandError as exc:
            return self._reject("joint_commands", exc)
        return self.command(angles)

    def command_array(self, values: Sequence[float]) -> bool:
        """A Float64MultiArray command in joints order; rejected if invalid."""
        try:
            angles = validate_array(values, self.joint_order)
        except CommandError as exc:
            return self._reject("commands", exc)
        return self.command(angles)

    def _reject(self, source: str, exc: CommandError) -> bool:
        self.counts["rejected"] += 1
        self._warn.warning(f"reject:{source}", f"rejected {source} message: {exc}")
        return False

    # --- periodic work -------------------------------------------------------------------------
    def tick(self) -> None:
        """Reconnect, watchdog, deferred sends and keepalive; call at the send rate."""
        now = self._clock()
        if self.transport.maintain():
            self._on_connect()
        if self.mode is Mode.STREAMING and now - self._last_command_s > self.timeout_s:
            _LOG.warning("no command for %.2f s: sending the safe pose", self.timeout_s)  # once per episode
            self._go_safe()
            self.mode = Mode.WATCHDOG
        elif self._pending_us and now - self._last_send_s >= self.min_send_interval_s:
            self._flush(now)
        if self.keepalive_s > 0 and self.transport.is_open and now - self._last_traffic_s >= self.keepalive_s:
            if self.poll_errors() is None and self._targets_us:
                self._write_pulses(self._targets_us)

    def _flush(self, now: float) -> None:
        pulses = dict(self._pending_us)
        self._pending_us.clear()
        self._targets_us.update(pulses)
        self._last_send_s = now
        self._write_pulses(pulses)

    def _go_safe(self) -> None:
        self._pending_us.clear()
        safe = {name: j.safe_pulse_us for name, j in self.joints.items()}
        self._targets_us.update(safe)
        self._last_send_s = self._clock()
        self._write_pulses(safe)

    def _write_pulses(self, pulses: Mapping[str, float | None]) -> None:
        on = {self.joints[n].channel: p for n, p in pulses.items() if p is not None}
        off = [self.joints[n].channel for n, p in pulses.items() if p is None]
        data = (self.driver.targets(on) if on else b"") + (self.driver.off(off) if off else b"")
        self._write(data)

    def _write(self, data: bytes) -> None:
        if not data or not self.transport.is_open:
            return
        if self.transport.write(data):
            self.counts["writes"] += 1
            self._last_traffic_s = self._clock()
        else:
            self.counts["write_failures"] += 1

    # --- services ------------------------------------------------------------------------------
    def stop(self) -> str:
        """Send the safe pose and hold it, ignoring commands until start()."""
        self._go_safe()
        self.mode = Mode.STOPPED
        _LOG.warning("stopped: safe pose sent; commands are ignored until ~/start")
        return "stopped: safe pose sent and held"

    def start(self) -> str:
        """Leave the stopped mode; the next command streams again."""
        if self.mode is not Mode.STOPPED:
            return f"not stopped (mode {self.mode.value})"
        self.mode = Mode.IDLE
        _LOG.info("started: waiting for commands")
        return "started: the next command is sent"

    def shutdown(self) -> None:
        """Safe pose, then close the port (call once, when the node exits)."""
        if self.transport.is_open and self.mode is not Mode.IDLE:
            self._go_safe()
            _LOG.info("shutting down: safe pose sent")
        self.transport.close()

    # --- read-back -----------------------------------------------------------------------------
    def commanded_angles(self) -> dict[str, float]:
        """Angle (rad) each joint is commanded to after clamping (joints that are off omitted)."""
        return {n: self.joints[n].angle_rad(p) for n, p in self._targets_us.items() if p is not None}

    def _ask(self, query: DeviceQuery | None) -> Any:
        """Send a driver's query and decode its reply; None if the driver has none, the port is closed
        or the controller did not answer in time."""
        if query is None or not self.transport.is_open:
            return None
        reply = self.transport.query(query.request, query.reply_len)
        if reply is None:
            return None
        self._last_traffic_s = self._clock()
        return query.decode(reply)

    def measured_angles(self) -> dict[str, float] | None:
        """Angles read back from the controller (off channels omitted), or None if unavailable."""
        by_channel = self._ask(self.driver.position_query([j.channel for j in self.joints.values()]))
        if by_channel is None:
            return None
        return {
            n: j.angle_rad(p) for n, j in self.joints.items() if (p := by_channel.get(j.channel)) is not None
        }

    def poll_errors(self) -> list[str] | None:
        """Read (and clear) the controller's error register; None if unsupported or no answer."""
        names = self._ask(self.driver.error_query())
        if names is None:
            return None
        if names:
            self.device_errors = names
            self.device_error_count += 1
            self._warn.warning("device_errors", f"controller reports errors: {', '.join(names)}")
        return names

    def status(self) -> dict[str, str]:
        """Key/value status for diagnostics."""
        out = {
            "mode": self.mode.value,
            "port": self.transport.url,
            "connected": str(self.transport.is_open),
            "reconnects": str(self.transport.reconnects),
            "port_failures": str(self.transport.failures),
            "last_port_error": self.transport.last_error,
            "clamped": str(self.limiter.clamped_count),
            "device_errors": ",".join(self.device_errors),
            "device_error_reports": str(self.device_error_count),
        }
        out.update({k: str(v) for k, v in self.counts.items()})
        return out
