"""A Lynxmotion SSC-32 / SSC-32U emulator: line commands, group moves with S and T, queries.

Like the device: pulses are limited to 500-2500 us (P0 and ``#<ch>L`` stop the pulses); S (us/s)
and T (ms) make a group move start and end together; S/T are ignored on a channel's first move;
``Q`` answers ``+`` while moving, ``QP`` one byte per channel (pulse / 10), ``VER`` a version line;
ESC cancels the line. A line it cannot parse is recorded as an error (the real board ignores it).
"""

from __future__ import annotations

import time
from collections.abc import Callable

from ppdw_servo_bridge.mock.device import EventLog, ServoEmulator
from ppdw_servo_bridge.protocols import ssc32

VERSION = "SSC32-V2.50USB"
MAX_LINE = 256


class Ssc32Emulator(ServoEmulator):
    """Line-level SSC-32; positions and targets in microseconds."""

    protocol = "ssc32"

    def __init__(self, log: EventLog | None = None, clock: Callable[[], float] = time.monotonic) -> None:
        super().__init__(ssc32.MAX_CHANNEL + 1, log, clock)
        self._line = bytearray()

    def receive(self, data: bytes, now: float | None = None) -> bytes:
        now = self.clock() if now is None else now
        self.advance(now)
        reply = bytearray()
        for byte in data:
            if byte == 0x1B:
                self._line.clear()
            elif byte == 0x0D:
                reply += self._execute_line(bytes(self._line), now)
                self._line.clear()
            elif byte != 0x0A:
                self._line.append(byte)
                if len(self._line) > MAX_LINE:
                    self.error(f"line longer than {MAX_LINE} bytes dropped", now)
                    self._line.clear()
        return bytes(reply)

    def _execute_line(self, line: bytes, now: float) -> bytes:
        if not line.strip():
            return b""
        try:
            commands = ssc32.parse_line(line)
        except (ValueError, UnicodeDecodeError) as exc:
            self.error(f"bad line {line!r}: {exc}", now)
            return b""
        reply = bytearray()
        for cmd in commands:
            if isinstance(cmd, ssc32.GroupMove):
                self._group_move(cmd, now)
            elif isinstance(cmd, ssc32.DiscreteOutput):
                self.log.record(now, "target", cmd.channel, 0.0, "high" if cmd.high else "low")
                self.channels[cmd.channel].set_target(0.0)
            elif cmd.kind == "Q":
                reply += b"+" if any(ch.moving for ch in self.channels) else b"."
            elif cmd.kind == "QP":
                reply += bytes(min(255, round(self.channels[c].position / 10)) for c in cmd.channels)
            else:
                reply += VERSION.encode("ascii") + b"\r"
        return bytes(reply)

    def _group_move(self, cmd: ssc32.GroupMove, now: float) -> None:
        plan = []
        for channel, pulse, speed in cmd.moves:
            self.log.record(now, "target", channel, float(pulse), f"S{speed}" if speed else "")
            target = 0.0 if pulse == 0 else float(min(ssc32.MAX_PULSE_US, max(ssc32.MIN_PULSE_US, pulse)))
            plan.append((self.channels[channel], target, speed))
        # the group's duration: the slowest servo at its S limit, or T if longer
        durations = [abs(t - ch.position) / s for ch, t, s in plan if s and ch.position and t]
        if cmd.time_ms:
            durations.append(cmd.time_ms / 1000.0)
        duration_s = max(durations, default=0.0)
        for ch, target, _ in plan:
            first = ch.position == 0
            ch.set_target(target)
            ch.max_accel = 0.0
            ch.max_speed = 0.0 if first or duration_s == 0 else abs(target - ch.position) / duration_s
