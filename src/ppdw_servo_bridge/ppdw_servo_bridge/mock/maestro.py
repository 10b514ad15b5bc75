"""A Pololu Maestro emulator: compact, Pololu and Mini SSC protocols, optional CRC, errors, timeout.

Like the device: targets are clamped to each channel's [min, max] (default 992-2000 us), 0 stops the
pulses; speed (0.25 us / 10 ms) and acceleration (0.25 us / 10 ms / 80 ms) limits make the position
move over time; malformed bytes set the protocol (or CRC) error bit; Get Errors reads and clears
the register; any error, and the serial timeout when enabled, sends the channels home (off by
default). Both protocols are always accepted; Pololu packets for another device are ignored.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from ppdw_servo_bridge.mock.device import EventLog, ServoEmulator
from ppdw_servo_bridge.protocols import maestro

ERROR_BIT = {name: bit for bit, name in maestro.ERROR_BITS.items()}
MINI_SSC_NEUTRAL_US = 1500.0
MINI_SSC_RANGE_US = 476.25


class MaestroEmulator(ServoEmulator):
    """Byte-level Maestro; positions and targets in quarter-microseconds."""

    protocol = "maestro"

    def __init__(
        self,
        device_number: int = maestro.DEFAULT_DEVICE_NUMBER,
        crc: bool = False,
        channels: int = 24,
        min_us: float = 992.0,
        max_us: float = 2000.0,
        home_us: float = 0.0,
        serial_timeout_s: float = 0.0,
        log: EventLog | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        super().__init__(channels, log, clock)
        self.device_number = device_number
        self.parser = maestro.MaestroParser(crc=crc)
        self.min_qus, self.max_qus = round(4 * min_us), round(4 * max_us)
        self.home_qus = round(4 * home_us)
        self.serial_timeout_s = serial_timeout_s
        self.error_bits = 0
        self._last_valid_s = clock()
        self._timed_out = False

    def _set_error(self, name: str, detail: str, now: float) -> None:
        self.error_bits |= 1 << ERROR_BIT[name]
        self.error(f"{name}: {detail}", now)
        self._go_home(now)

    def _go_home(self, now: float) -> None:
        self.log.record(now, "home", -1, self.home_qus / 4.0)
        for ch in self.channels:
            ch.set_target(float(self.home_qus))

    def _channel(self, index: int, now: float) -> bool:
        if index < len(self.channels):
            return True
        self._set_error("serial_protocol_error", f"channel {index} does not exist", now)
        return False

    def _set_target(self, index: int, qus: int, now: float, detail: str = "") -> None:
        if not self._channel(index, now):
            return
        self.log.record(now, "target", index, qus / 4.0, detail)
        clamped = qus if qus == 0 else min(self.max_qus, max(self.min_qus, qus))
        self.channels[index].set_target(float(clamped))

    def receive(self, data: bytes, now: float | None = None) -> bytes:
        now = self.clock() if now is None else now
        self.advance(now)
        reply = bytearray()
        for item in self.parser.feed(data):
            if isinstance(item, maestro.ParseError):
                name = "serial_crc_error" if item.kind == "crc" else "serial_protocol_error"
                self._set_error(name, item.detail, now)
            elif item.device is None or item.device == self.device_number:
                self._last_valid_s = now
                self._timed_out = False
                reply += self._execute(item, now)
        return bytes(reply)

    def _execute(self, cmd: maestro.MaestroCommand, now: float) -> bytes:
        code, d = cmd.command, cmd.data
        if code == maestro.SET_TARGET:
            self._set_target(d[0], cmd.value14(1), now)
        elif code == maestro.SET_MULTIPLE_TARGETS:
            for i in range(d[0]):
                self._set_target(d[1] + i, cmd.value14(2 + 2 * i), now, "multiple")
        elif code == maestro.MINI_SSC_START:
            if d[1] <= 254 and d[0] < len(self.channels):
                pulse = MINI_SSC_NEUTRAL_US + (d[1] - 127) * MINI_SSC_RANGE_US / 127
                self._set_target(d[0], round(4 * pulse), now, "mini_ssc")
        elif code in (maestro.SET_SPEED, maestro.SET_ACCELERATION):
            if self._channel(d[0], now):
                value = cmd.value14(1)
                ch = self.channels[d[0]]
                if code == maestro.SET_SPEED:
                    ch.max_speed = value * 100.0  # qus per 10 ms -> qus/s
                    self.log.record(now, "speed", d[0], value / 4.0)
                else:
                    value = min(value, maestro.MAX_ACCELERATION)
                    ch.max_accel = value * 100.0 / 0.08  # qus/10 ms per 80 ms -> qus/s^2
                    self.log.record(now, "acceleration", d[0], float(value))
        elif code == maestro.GET_POSITION:
            if self._channel(d[0], now):
                return round(self.channels[d[0]].position).to_bytes(2, "little")
        elif code == maestro.GET_MOVING_STATE:
            return bytes((int(any(ch.moving for ch in self.channels)),))
        elif code == maestro.GET_ERRORS:
            bits, self.error_bits = self.error_bits, 0
            return bits.to_bytes(2, "little")
        elif code == maestro.GO_HOME:
            self._go_home(now)
        elif code == maestro.GET_SCRIPT_STATUS:
            return b"\x01"  # no script running
        return b""

    def poll(self, now: float | None = None) -> None:
        now = self.clock() if now is None else now
        super().poll(now)
        if (
            self.serial_timeout_s > 0
            and not self._timed_out
            and now - self._last_valid_s >= self.serial_timeout_s
        ):
            self._timed_out = True
            self._set_error("serial_timeout", f"no valid command for {self.serial_timeout_s:.2f} s", now)
