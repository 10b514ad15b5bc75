"""Pololu Maestro serial protocol (Micro and Mini Maestro): pure encoders and decoders.

Every function maps integers to bytes or bytes to integers and raises ``ValueError`` for a value the
protocol cannot carry. Nothing here clamps: limits belong to :mod:`ppdw_servo_bridge.bridge.calibration`.

Packets are built in the compact protocol (command byte with its top bit set, then 7-bit data
bytes); :func:`pololu` rewraps one for the Pololu protocol (``0xAA, device, command & 0x7F, ...``)
and :func:`with_crc` appends the optional CRC-7 byte. :class:`MaestroParser` reads the same byte
stream back (for the mock device and the tests). Targets are in quarter-microseconds (qus).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

SET_TARGET = 0x84
SET_SPEED = 0x87
SET_ACCELERATION = 0x89
SET_PWM = 0x8A
GET_POSITION = 0x90
GET_MOVING_STATE = 0x93
SET_MULTIPLE_TARGETS = 0x9F
GET_ERRORS = 0xA1
GO_HOME = 0xA2
STOP_SCRIPT = 0xA4
RESTART_SCRIPT = 0xA7
RESTART_SCRIPT_WITH_PARAMETER = 0xA8
GET_SCRIPT_STATUS = 0xAE
POLOLU_START = 0xAA
MINI_SSC_START = 0xFF

DEFAULT_DEVICE_NUMBER = 12
MAX_14BIT = 0x3FFF
MAX_ACCELERATION = 255
CRC7_POLYNOMIAL = 0x91

#: Fixed number of data bytes after each command byte (SET_MULTIPLE_TARGETS is variable).
DATA_LENGTHS: dict[int, int] = {
    SET_TARGET: 3,
    SET_SPEED: 3,
    SET_ACCELERATION: 3,
    SET_PWM: 4,
    GET_POSITION: 1,
    GET_MOVING_STATE: 0,
    GET_ERRORS: 0,
    GO_HOME: 0,
    STOP_SCRIPT: 0,
    RESTART_SCRIPT: 1,
    RESTART_SCRIPT_WITH_PARAMETER: 3,
    GET_SCRIPT_STATUS: 0,
}
#: Number of reply bytes the device sends for each query command.
REPLY_LENGTHS: dict[int, int] = {GET_POSITION: 2, GET_MOVING_STATE: 1, GET_ERRORS: 2, GET_SCRIPT_STATUS: 1}

#: Error register bits (Get Errors), by bit number.
ERROR_BITS: dict[int, str] = {
    0: "serial_signal_error",
    1: "serial_overrun_error",
    2: "serial_rx_buffer_full",
    3: "serial_crc_error",
    4: "serial_protocol_error",
    5: "serial_timeout",
    6: "script_stack_error",
    7: "script_call_stack_error",
    8: "script_program_counter_error",
}


def _check_int(name: str, value: int, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{name} must be an int, got {value!r}")
    if not low <= value <= high:
        raise ValueError(f"{name} {value} out of range [{low}, {high}]")
    return value


def _channel(channel: int) -> int:
    return _check_int("channel", channel, 0, 0x7F)


def encode_14bit(value: int) -> bytes:
    """Two data bytes of a 14-bit value: low 7 bits, then high 7 bits."""
    _check_int("value", value, 0, MAX_14BIT)
    return bytes((value & 0x7F, (value >> 7) & 0x7F))


def decode_14bit(low: int, high: int) -> int:
    """Inverse of :func:`encode_14bit`."""
    _check_int("low byte", low, 0, 0x7F)
    _check_int("high byte", high, 0, 0x7F)
    return low | (high << 7)


def us_to_qus(pulse_us: float) -> int:
    """Pulse width (us) to the nearest quarter-microsecond target; ValueError beyond 14 bits."""
    qus = round(pulse_us * 4.0)
    return _check_int("target (qus)", qus, 0, MAX_14BIT)


def set_target(channel: int, target_qus: int) -> bytes:
    """Set Target (0x84); target 0 stops the pulses."""
    return bytes((SET_TARGET, _channel(channel))) + encode_14bit(target_qus)


def set_multiple_targets(first_channel: int, targets_qus: Sequence[int]) -> bytes:
    """Set Multiple Targets (0x9F, Mini Maestro only) for contiguous channels from first_channel."""
    if not 1 <= len(targets_qus) <= 24:
        raise ValueError(f"1 to 24 targets expected, got {len(targets_qus)}")
    _channel(first_channel + len(targets_qus) - 1)
    body = b"".join(encode_14bit(t) for t in targets_qus)
    return bytes((SET_MULTIPLE_TARGETS, len(targets_qus), _channel(first_channel))) + body


def set_speed(channel: int, speed: int) -> bytes:
    """Set Speed (0x87) in 0.25 us per 10 ms; 0 = unlimited."""
    return bytes((SET_SPEED, _channel(channel))) + encode_14bit(speed)


def set_acceleration(channel: int, acceleration: int) -> bytes:
    """Set Acceleration (0x89), 0-255 in 0.25 us / 10 ms / 80 ms; 0 = unlimited."""
    _check_int("acceleration", acceleration, 0, MAX_ACCELERATION)
    return bytes((SET_ACCELERATION, _channel(channel))) + encode_14bit(acceleration)


def get_position(channel: int) -> bytes:
    """Get Position (0x90): the device answers two bytes, little-endian qus."""
    return bytes((GET_POSITION, _channel(channel)))


def get_moving_state() -> bytes:
    """Get Moving State (0x93): the device answers 0x00 (done) or 0x01 (moving)."""
    return bytes((GET_MOVING_STATE,))


def get_errors() -> bytes:
    """Get Errors (0xA1): the device answers two bytes and clears its error register."""
    return bytes((GET_ERRORS,))


def go_home() -> bytes:
    """Go Home (0xA2): every channel to its home setting."""
    return bytes((GO_HOME,))


def mini_ssc(channel: int, value: int) -> bytes:
    """Mini SSC command ``FF ch value`` (value 0-254 over the 8-bit range about the neutral)."""
    return bytes((MINI_SSC_START, _check_int("channel", channel, 0, 254), _check_int("value", value, 0, 254)))


def pololu(packet: bytes, device_number: int = DEFAULT_DEVICE_NUMBER) -> bytes:
    """Rewrap a compact packet for the Pololu protocol: ``AA device cmd&0x7F data...``."""
    _check_int("device_number", device_number, 0, 0x7F)
    if not packet or packet[0] < 0x80 or packet[0] in (POLOLU_START, MINI_SSC_START):
        raise ValueError(f"not a compact-protocol packet: {packet.hex(' ')}")
    return bytes((POLOLU_START, device_number, packet[0] & 0x7F)) + packet[1:]


def crc7(data: bytes) -> int:
    """Maestro CRC-7 (polynomial 0x91, bits LSB first) over data; the result has its top bit clear."""
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            if crc & 1:
                crc ^= CRC7_POLYNOMIAL
            crc >>= 1
    return crc


def with_crc(packet: bytes) -> bytes:
    """The packet with its CRC-7 byte appended."""
    return packet + bytes((crc7(packet),))


def frame(packet: bytes, device_number: int | None = None, crc: bool = False) -> bytes:
    """A compact packet as sent: Pololu-wrapped when device_number is given, CRC appended if crc."""
    out = packet if device_number is None else pololu(packet, device_number)
    return with_crc(out) if crc else out


def _u16(reply: bytes, what: str) -> int:
    if len(reply) != 2:
        raise ValueError(f"{what} reply must be 2 bytes, got {len(reply)}")
    return reply[0] | (reply[1] << 8)


def decode_position(reply: bytes) -> int:
    """Get Position reply (2 bytes, little-endian, not 7-bit) to qus."""
    return _u16(reply, "Get Position")


def decode_moving_state(reply: bytes) -> bool:
    """Get Moving State reply to True (some servo still moving) or False."""
    if len(reply) != 1 or reply[0] not in (0, 1):
        raise ValueError(f"Get Moving State reply must be 00 or 01, got {reply.hex(' ')}")
    return reply[0] == 1


def decode_errors(reply: bytes) -> int:
    """Get Errors reply (2 bytes, little-endian) to the error bit field."""
    return _u16(reply, "Get Errors")


def error_names(bits: int) -> list[str]:
    """Names of the error bits set in bits (unknown bits as ``bit_<n>``)."""
    _check_int("error bits", bits, 0, 0xFFFF)
    return [ERROR_BITS.get(i, f"bit_{i}") for i in range(16) if bits >> i & 1]


@dataclass(frozen=True)
class MaestroCommand:
    """One parsed command: its compact command byte, data bytes, and Pololu device (None = compact)."""

    command: int
    data: tuple[int, ...]
    device: int | None = None

    def value14(self, index: int) -> int:
        """The 14-bit value whose low byte is data[index]."""
        return decode_14bit(self.data[index], self.data[index + 1])


@dataclass(frozen=True)
class ParseError:
    """Malformed input: kind is the Maestro error it raises ("protocol" or "crc")."""

    kind: str
    detail: str


class MaestroParser:
    """Incremental parser of a Maestro byte stream (compact, Pololu and Mini SSC, optional CRC)."""

    def __init__(self, crc: bool = False) -> None:
        self.crc = crc
        self._reset()

    def _reset(self) -> None:
        self._packet = bytearray()
        self._state = "idle"  # idle | device | command | data | crc | mini_ssc
        self._command = 0
        self._device: int | None = None
        self._needed = 0

    def feed(self, data: bytes) -> list[MaestroCommand | ParseError]:
        """Parse data; returns the commands and errors completed by it, in order."""
        out: list[MaestroCommand | ParseError] = []
        for byte in data:
            self._byte(byte, out)
        return out

    def _byte(self, byte: int, out: list[MaestroCommand | ParseError]) -> None:
        if self._state == "mini_ssc":
            self._packet.append(byte)
            if len(self._packet) == 3:
                out.append(MaestroCommand(MINI_SSC_START, (self._packet[1], self._packet[2])))
                self._reset()
            return
        if byte & 0x80:
            if self._state != "idle":
                out.append(ParseError("protocol", f"command byte {byte:02X} inside {self._packet.hex(' ')}"))
                self._reset()
            self._start(byte, out)
            return
        if self._state == "idle":
            out.append(ParseError("protocol", f"data byte {byte:02X} without a command"))
            return
        self._packet.append(byte)
        if self._state == "device":
            self._device, self._state = byte, "command"
        elif self._state == "command":
            self._begin_command(byte | 0x80, out)
        elif self._state == "data":
            self._needed -= 1
            if self._command == SET_MULTIPLE_TARGETS and len(self._data()) == 1:
                self._needed += 2 * byte + 1 if byte else 0
                if byte == 0:
                    out.append(ParseError("protocol", "Set Multiple Targets with 0 targets"))
                    self._reset()
                    return
            if self._needed == 0:
                self._complete(out)
        elif self._state == "crc":
            self._check_crc(byte, out)

    def _start(self, byte: int, out: list[MaestroCommand | ParseError]) -> None:
        self._packet.append(byte)
        if byte == POLOLU_START:
            self._state = "device"
        elif byte == MINI_SSC_START:
            self._state = "mini_ssc"
        else:
            self._device = None
            self._begin_command(byte, out)

    def _begin_command(self, command: int, out: list[MaestroCommand | ParseError]) -> None:
        if command != SET_MULTIPLE_TARGETS and command not in DATA_LENGTHS:
            out.append(ParseError("protocol", f"unknown command {command:02X}"))
            self._reset()
            return
        self._command = command
        self._needed = 1 if command == SET_MULTIPLE_TARGETS else DATA_LENGTHS[command]
        self._state = "data"
        if self._needed == 0:
            self._complete(out)

    def _data(self) -> bytes:
        start = 3 if self._device is not None else 1
        return bytes(self._packet[start:])

    def _complete(self, out: list[MaestroCommand | ParseError]) -> None:
        if self.crc:
            self._state = "crc"
            return
        out.append(MaestroCommand(self._command, tuple(self._data()), self._device))
        self._reset()

    def _check_crc(self, byte: int, out: list[MaestroCommand | ParseError]) -> None:
        packet = bytes(self._packet[:-1])
        expected = crc7(packet)
        if byte == expected:
            out.append(MaestroCommand(self._command, tuple(self._data()[:-1]), self._device))
        else:
            out.append(ParseError("crc", f"CRC {byte:02X} != {expected:02X} for {packet.hex(' ')}"))
        self._reset()
