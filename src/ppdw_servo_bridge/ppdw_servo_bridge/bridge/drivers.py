"""Controller drivers: device operations (targets, off, queries) composed from the pure codecs.

A driver turns "these channels to these pulses (us)" into the bytes of one controller and says how
to read its answers; it does no I/O (the bridge core hands the bytes to a transport).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ppdw_servo_bridge.bridge.calibration import JointCalibration
from ppdw_servo_bridge.protocols import maestro, ssc32

PROTOCOLS = ("maestro", "maestro_pololu", "ssc32")


@dataclass(frozen=True)
class DeviceQuery:
    """A request, the number of reply bytes it gets, and how to decode them."""

    request: bytes
    reply_len: int
    decode: Callable[[bytes], Any]


class ServoDriver(ABC):
    """The byte-level face of one controller family."""

    name: str
    #: Pulse widths (us) the protocol can carry.
    pulse_range_us: tuple[float, float]

    @abstractmethod
    def connect(self, joints: Sequence[JointCalibration]) -> bytes:
        """Bytes to send after the port (re)opens: per-channel speed/acceleration configuration."""

    @abstractmethod
    def targets(self, pulses_us: Mapping[int, float]) -> bytes:
        """Bytes that move each channel to its pulse width (us)."""

    @abstractmethod
    def off(self, channels: Sequence[int]) -> bytes:
        """Bytes that stop the pulses on channels."""

    @abstractmethod
    def position_query(self, channels: Sequence[int]) -> DeviceQuery | None:
        """Query decoding to {channel: pulse_us or None when off}, or None if unsupported."""

    def error_query(self) -> DeviceQuery | None:
        """Query decoding to the device's error names, or None if the protocol has none."""
        return None


class MaestroDriver(ServoDriver):
    """Pololu Maestro, compact protocol or (device_number given) Pololu protocol, optional CRC."""

    pulse_range_us = (0.25, maestro.MAX_14BIT / 4.0)

    def __init__(self, device_number: int | None = None, crc: bool = False) -> None:
        self.device_number = device_number
        self.crc = crc
        self.name = "maestro" if device_number is None else "maestro_pololu"

    def _frame(self, packet: bytes) -> bytes:
        return maestro.frame(packet, self.device_number, self.crc)

    def connect(self, joints: Sequence[JointCalibration]) -> bytes:
        out = bytearray()
        for j in joints:
            # speed unit: 0.25 us per 10 ms, i.e. 1 unit = 25 us/s
            speed = max(1, round(j.speed_us_s / 25.0)) if j.speed_us_s > 0 else 0
            out += self._frame(maestro.set_speed(j.channel, speed))
            out += self._frame(maestro.set_acceleration(j.channel, j.acceleration))
        return bytes(out)

    def targets(self, pulses_us: Mapping[int, float]) -> bytes:
        return b"".join(
            self._frame(maestro.set_target(ch, maestro.us_to_qus(p))) for ch, p in pulses_us.items()
        )

    def off(self, channels: Sequence[int]) -> bytes:
        return b"".join(self._frame(maestro.set_target(ch, 0)) for ch in channels)

    def position_query(self, channels: Sequence[int]) -> DeviceQuery:
        chans = list(channels)

        def decode(reply: bytes) -> dict[int, float | None]:
            out: dict[int, float | None] = {}
            for i, ch in enumerate(chans):
                qus = maestro.decode_position(reply[2 * i : 2 * i + 2])
                out[ch] = qus / 4.0 if qus else None
            return out

        request = b"".join(self._frame(maestro.get_position(ch)) for ch in chans)
        return DeviceQuery(request, 2 * len(chans), decode)

    def error_query(self) -> DeviceQuery:
        return DeviceQuery(
            self._frame(maestro.get_errors()), 2, lambda r: maestro.error_names(maestro.decode_errors(r))
        )


class Ssc32Driver(ServoDriver):
    """Lynxmotion SSC-32 / SSC-32U: one group-move line per update, ``#<ch>L`` for off."""

    name = "ssc32"
    pulse_range_us = (float(ssc32.MIN_PULSE_US), float(ssc32.MAX_PULSE_US))

    def __init__(self) -> None:
        self._speed_us_s: dict[int, int] = {}
        self._started: set[int] = set()

    def connect(self, joints: Sequence[JointCalibration]) -> bytes:
        self._speed_us_s = {j.channel: round(j.speed_us_s) for j in joints if j.speed_us_s > 0}
        # S is ignored on a channel's first command after power-up: send the first one plain.
        self._started = set()
        return b""

    def targets(self, pulses_us: Mapping[int, float]) -> bytes:
        moves = []
        for ch, p in pulses_us.items():
            speed = self._speed_us_s.get(ch) if ch in self._started else None
            moves.append(ssc32.ServoMove(ch, round(p), speed))
            self._started.add(ch)
        return ssc32.move(moves)

    def off(self, channels: Sequence[int]) -> bytes:
        self._started.difference_update(channels)
        return ssc32.outputs_low(list(channels))

    def position_query(self, channels: Sequence[int]) -> DeviceQuery:
        chans = list(channels)

        def decode(reply: bytes) -> dict[int, float | None]:
            widths = ssc32.decode_pulse_widths(reply, len(chans))
            return {ch: (float(w) if w else None) for ch, w in zip(chans, widths, strict=True)}

        return DeviceQuery(ssc32.query_pulse_widths(chans), len(chans), decode)


def make_driver(
    protocol: str, device_number: int = maestro.DEFAULT_DEVICE_NUMBER, crc: bool = False
) -> ServoDriver:
    """The driver for protocol (one of :data:`PROTOCOLS`)."""
    if protocol == "maestro":
        return MaestroDriver(None, crc)
    if protocol == "maestro_pololu":
        return MaestroDriver(device_number, crc)
    if protocol == "ssc32":
        if crc:
            raise ValueError("crc is a Maestro option; the SSC-32 has no CRC")
        return Ssc32Driver()
    raise ValueError(f"protocol must be one of {', '.join(PROTOCOLS)}, got {protocol!r}")
