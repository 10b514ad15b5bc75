"""Lynxmotion SSC-32 / SSC-32U ASCII protocol: pure encoders and decoders.

One command line ends in CR. ``#<ch>P<pw>[S<us/s>]`` items in one line form a group move that starts
and ends together, optionally timed with a trailing ``T<ms>``. Queries: ``Q`` (``.`` done, ``+``
moving), ``QP <ch>`` (one raw byte per channel = pulse width / 10) and ``VER``. ``#<ch>L`` drives the
output low, which stops the pulses (the manufacturer's way to release a servo).

Encoders raise ``ValueError`` outside the documented ranges (channels 0-31, pulses 500-2500 us);
nothing here clamps. :func:`parse_line` reads a line back (for the mock device and the tests).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

MIN_CHANNEL, MAX_CHANNEL = 0, 31
MIN_PULSE_US, MAX_PULSE_US = 500, 2500
MAX_SPEED_US_S = 65535
MAX_TIME_MS = 65535
CR = b"\r"
ESC = b"\x1b"


def _check_int(name: str, value: int, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{name} must be an int, got {value!r}")
    if not low <= value <= high:
        raise ValueError(f"{name} {value} out of range [{low}, {high}]")
    return value


@dataclass(frozen=True)
class ServoMove:
    """One ``#<ch>P<pw>[S<speed>]`` item: channel, pulse width (us), optional speed (us/s)."""

    channel: int
    pulse_us: int
    speed_us_s: int | None = None


def move(moves: Sequence[ServoMove], time_ms: int | None = None) -> bytes:
    """A (group) move line, e.g. ``#0P1500S100#1P1600T500\\r``."""
    if not moves:
        raise ValueError("a move needs at least one servo")
    parts = []
    for m in moves:
        _check_int("channel", m.channel, MIN_CHANNEL, MAX_CHANNEL)
        _check_int("pulse (us)", m.pulse_us, MIN_PULSE_US, MAX_PULSE_US)
        item = f"#{m.channel}P{m.pulse_us}"
        if m.speed_us_s is not None:
            item += f"S{_check_int('speed (us/s)', m.speed_us_s, 1, MAX_SPEED_US_S)}"
        parts.append(item)
    if time_ms is not None:
        parts.append(f"T{_check_int('time (ms)', time_ms, 1, MAX_TIME_MS)}")
    return "".join(parts).encode("ascii") + CR


def outputs_low(channels: Sequence[int]) -> bytes:
    """``#<ch>L`` for each channel: outputs low, no more pulses."""
    if not channels:
        raise ValueError("no channels given")
    items = [f"#{_check_int('channel', c, MIN_CHANNEL, MAX_CHANNEL)}L" for c in channels]
    return "".join(items).encode("ascii") + CR


def query_movement() -> bytes:
    """``Q``: the device answers ``.`` (move done) or ``+`` (moving)."""
    return b"Q" + CR


def decode_movement(reply: bytes) -> bool:
    """Reply of :func:`query_movement` to True (moving) or False (done)."""
    if reply == b"+":
        return True
    if reply == b".":
        return False
    raise ValueError(f"Q reply must be '.' or '+', got {reply!r}")


def query_pulse_widths(channels: Sequence[int]) -> bytes:
    """``QP <ch>`` for each channel in one line; the device answers one byte per channel."""
    if not channels:
        raise ValueError("no channels given")
    items = [f"QP {_check_int('channel', c, MIN_CHANNEL, MAX_CHANNEL)}" for c in channels]
    return " ".join(items).encode("ascii") + CR


def decode_pulse_widths(reply: bytes, count: int) -> list[int]:
    """QP reply (one byte each, pulse width / 10) to pulse widths (us)."""
    if len(reply) != count:
        raise ValueError(f"QP reply must be {count} bytes, got {len(reply)}")
    return [10 * b for b in reply]


def version() -> bytes:
    """``VER``: the device answers a CR-terminated version string."""
    return b"VER" + CR


def decode_version(reply: bytes) -> str:
    """VER reply to its text (the CR terminator removed)."""
    if not reply.endswith(CR):
        raise ValueError(f"VER reply must end in CR, got {reply!r}")
    return reply[:-1].decode("ascii", errors="replace").strip()


# --- parsing (device side) ---------------------------------------------------------------------


@dataclass(frozen=True)
class GroupMove:
    """Parsed move line: (channel, pulse_us, speed_us_s or None) items and the group time (ms)."""

    moves: tuple[tuple[int, int, int | None], ...]
    time_ms: int | None = None


@dataclass(frozen=True)
class DiscreteOutput:
    """Parsed ``#<ch>H`` / ``#<ch>L``."""

    channel: int
    high: bool


@dataclass(frozen=True)
class Query:
    """Parsed query: kind is "Q", "QP" (with channels) or "VER"."""

    kind: str
    channels: tuple[int, ...] = ()


Command = GroupMove | DiscreteOutput | Query

_TOKEN = re.compile(r"#(\d+)|P(\d+)|S(\d+)|T(\d+)|([HL])|(VER)|QP(\d+)|(Q)")


def parse_line(line: bytes) -> list[Command]:
    """Commands of one line (without its CR); spaces are ignored; ValueError when malformed."""
    text = line.decode("ascii", errors="strict").replace(" ", "").replace("\t", "").upper()
    out: list[Command] = []
    moves: list[tuple[int, int, int | None]] = []
    channel: int | None = None
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ValueError(f"cannot parse {text[pos:]!r} in {text!r}")
        pos = m.end()
        ch, pw, speed, time_ms, level, ver, qp, q = m.groups()
        if ch is not None:
            if int(ch) > MAX_CHANNEL:
                raise ValueError(f"channel {ch} out of range in {text!r}")
            channel = int(ch)
        elif pw is not None or speed is not None or level is not None:
            if channel is None:
                raise ValueError(f"P/S/H/L without a channel in {text!r}")
            if pw is not None:
                moves.append((channel, int(pw), None))
            elif speed is not None:
                if not moves or moves[-1][0] != channel:
                    raise ValueError(f"S without P for channel {channel} in {text!r}")
                moves[-1] = (channel, moves[-1][1], int(speed))
            else:
                out.append(DiscreteOutput(channel, level == "H"))
        elif time_ms is not None:
            if not moves:
                raise ValueError(f"T without a move in {text!r}")
            out.append(GroupMove(tuple(moves), int(time_ms)))
            moves, channel = [], None
        elif ver is not None:
            out.append(Query("VER"))
        elif qp is not None:
            if int(qp) > MAX_CHANNEL:
                raise ValueError(f"channel {qp} out of range in {text!r}")
            prev = out[-1] if out else None
            if isinstance(prev, Query) and prev.kind == "QP":
                out[-1] = Query("QP", prev.channels + (int(qp),))
            else:
                out.append(Query("QP", (int(qp),)))
        elif q is not None:
            out.append(Query("Q"))
    if moves:
        out.append(GroupMove(tuple(moves)))
    return out
