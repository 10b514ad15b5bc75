"""Byte-for-byte tests of the Maestro and SSC-32 codecs against the manuals' examples."""

from __future__ import annotations

import pytest
from ppdw_servo_bridge.protocols import maestro, ssc32

pytestmark = pytest.mark.timeout(30)

H = bytes.fromhex


# --- Maestro -------------------------------------------------------------------------------------


def test_set_target_compact_and_pololu_match_the_manual():
    packet = maestro.set_target(0, 6000)  # 1500 us
    assert packet == H("84 00 70 2E")
    assert maestro.pololu(packet, 12) == H("AA 0C 04 00 70 2E")
    assert maestro.frame(packet, device_number=12) == H("AA 0C 04 00 70 2E")
    assert maestro.frame(packet) == packet
    assert maestro.us_to_qus(1500.0) == 6000


def test_crc7_forum_test_vector():
    assert maestro.crc7(H("AA 01 10 00")) == 0x6B
    assert maestro.with_crc(H("AA 01 10 00")) == H("AA 01 10 00 6B")
    assert maestro.frame(maestro.get_position(0), device_number=1, crc=True) == H("AA 01 10 00 6B")


def test_crc7_result_always_has_top_bit_clear():
    assert all(maestro.crc7(bytes((a, b))) < 0x80 for a in range(256) for b in (0, 0x55, 0xFF))


def test_other_commands_bytes():
    assert maestro.set_speed(5, 140) == H("87 05 0C 01")
    assert maestro.set_acceleration(1, 255) == H("89 01 7F 01")
    assert maestro.get_position(2) == H("90 02")
    assert maestro.get_moving_state() == H("93")
    assert maestro.get_errors() == H("A1")
    assert maestro.go_home() == H("A2")
    assert maestro.set_target(3, 0) == H("84 03 00 00")  # 0 = pulses off
    assert maestro.set_multiple_targets(2, [6000, 7000]) == H("9F 02 02 70 2E 58 36")
    assert maestro.mini_ssc(3, 254) == H("FF 03 FE")


def test_14bit_split_low_7_bits_then_high_7_bits():
    assert maestro.encode_14bit(0x3FFF) == H("7F 7F")
    assert maestro.encode_14bit(0x80) == H("00 01")
    assert maestro.decode_14bit(0x70, 0x2E) == 6000


def test_replies_decode():
    assert maestro.decode_position(H("70 17")) == 6000
    assert maestro.decode_moving_state(H("01")) is True
    assert maestro.decode_moving_state(H("00")) is False
    assert maestro.decode_errors(H("10 00")) == 0x0010


def test_error_bits_decode_to_names():
    assert maestro.error_names(0) == []
    assert maestro.error_names(maestro.decode_errors(H("10 00"))) == ["serial_protocol_error"]
    assert maestro.error_names(maestro.decode_errors(H("21 01"))) == [
        "serial_signal_error",
        "serial_timeout",
        "script_program_counter_error",
    ]
    assert maestro.error_names(0x08 | 0x04 | 0x02) == [
        "serial_overrun_error",
        "serial_rx_buffer_full",
        "serial_crc_error",
    ]
    assert maestro.error_names(0xC0) == ["script_stack_error", "script_call_stack_error"]
    assert maestro.error_names(1 << 12) == ["bit_12"]


@pytest.mark.parametrize(
    "call",
    [
        lambda: maestro.set_target(0, 16384),
        lambda: maestro.set_target(0, -1),
        lambda: maestro.set_target(128, 6000),
        lambda: maestro.set_target(0, 6000.0),
        lambda: maestro.set_target(True, 6000),
        lambda: maestro.set_acceleration(0, 256),
        lambda: maestro.set_speed(0, 1 << 14),
        lambda: maestro.us_to_qus(4096.0),
        lambda: maestro.pololu(maestro.set_target(0, 6000), 128),
        lambda: maestro.pololu(H("AA 0C 04"), 12),
        lambda: maestro.set_multiple_targets(0, []),
        lambda: maestro.set_multiple_targets(120, [6000] * 10),
        lambda: maestro.mini_ssc(0, 255),
        lambda: maestro.decode_position(H("70")),
        lambda: maestro.decode_errors(H("00 00 00")),
        lambda: maestro.decode_moving_state(H("02")),
        lambda: maestro.error_names(1 << 16),
    ],
)
def test_out_of_range_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_parser_reads_back_every_encoder():
    stream = (
        maestro.set_target(1, 6000)
        + maestro.pololu(maestro.set_speed(5, 140), 12)
        + maestro.get_position(2)
        + maestro.get_errors()
        + maestro.set_multiple_targets(2, [6000, 7000])
        + maestro.mini_ssc(3, 254)
        + maestro.go_home()
    )
    parser = maestro.MaestroParser()
    # feed one byte at a time: the parser is incremental
    out = [item for b in stream for item in parser.feed(bytes((b,)))]
    assert out == [
        maestro.MaestroCommand(0x84, (1, 0x70, 0x2E)),
        maestro.MaestroCommand(0x87, (5, 0x0C, 0x01), device=12),
        maestro.MaestroCommand(0x90, (2,)),
        maestro.MaestroCommand(0xA1, ()),
        maestro.MaestroCommand(0x9F, (2, 2, 0x70, 0x2E, 0x58, 0x36)),
        maestro.MaestroCommand(0xFF, (3, 254)),
        maestro.MaestroCommand(0xA2, ()),
    ]
    assert out[0].value14(1) == 6000


def test_parser_reports_malformed_input():
    parser = maestro.MaestroParser()
    errors = parser.feed(H("05") + H("84 00 70") + H("A1") + H("85 00"))
    kinds = [(type(e).__name__, getattr(e, "kind", None)) for e in errors]
    assert kinds == [
        ("ParseError", "protocol"),  # data byte without a command
        ("ParseError", "protocol"),  # 84 interrupted by A1
        ("MaestroCommand", None),  # the A1 itself
        ("ParseError", "protocol"),  # unknown command 85
        ("ParseError", "protocol"),  # so its 00 is a data byte without a command
    ]


def test_parser_with_crc_accepts_good_and_flags_bad_crc():
    parser = maestro.MaestroParser(crc=True)
    good = maestro.frame(maestro.set_target(0, 6000), device_number=12, crc=True)
    assert parser.feed(good) == [maestro.MaestroCommand(0x84, (0, 0x70, 0x2E), device=12)]
    bad = good[:-1] + bytes(((good[-1] + 1) & 0x7F,))
    (err,) = parser.feed(bad)
    assert isinstance(err, maestro.ParseError) and err.kind == "crc"


# --- SSC-32 --------------------------------------------------------------------------------------


def test_ssc32_move_lines():
    assert ssc32.move([ssc32.ServoMove(0, 1500)]) == b"#0P1500\r"
    group = [ssc32.ServoMove(0, 1500, 100), ssc32.ServoMove(31, 2500)]
    assert ssc32.move(group, time_ms=500) == b"#0P1500S100#31P2500T500\r"
    assert ssc32.outputs_low([0, 3]) == b"#0L#3L\r"


def test_ssc32_queries_and_replies():
    assert ssc32.query_movement() == b"Q\r"
    assert ssc32.decode_movement(b".") is False
    assert ssc32.decode_movement(b"+") is True
    assert ssc32.query_pulse_widths([5]) == b"QP 5\r"
    assert ssc32.query_pulse_widths([0, 1]) == b"QP 0 QP 1\r"
    assert ssc32.decode_pulse_widths(bytes((150,)), 1) == [1500]
    assert ssc32.decode_pulse_widths(bytes((100, 200)), 2) == [1000, 2000]
    assert ssc32.version() == b"VER\r"
    assert ssc32.decode_version(b"SSC32-V2.50USB\r") == "SSC32-V2.50USB"


@pytest.mark.parametrize(
    "call",
    [
        lambda: ssc32.move([ssc32.ServoMove(0, 499)]),
        lambda: ssc32.move([ssc32.ServoMove(0, 2501)]),
        lambda: ssc32.move([ssc32.ServoMove(32, 1500)]),
        lambda: ssc32.move([ssc32.ServoMove(0, 1500.0)]),
        lambda: ssc32.move([ssc32.ServoMove(0, 1500, 0)]),
        lambda: ssc32.move([ssc32.ServoMove(0, 1500)], time_ms=0),
        lambda: ssc32.move([]),
        lambda: ssc32.outputs_low([]),
        lambda: ssc32.query_pulse_widths([40]),
        lambda: ssc32.decode_movement(b"x"),
        lambda: ssc32.decode_pulse_widths(b"\x96", 2),
        lambda: ssc32.decode_version(b"SSC32"),
    ],
)
def test_ssc32_out_of_range_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_ssc32_parse_line_reads_back_the_encoders():
    line = ssc32.move([ssc32.ServoMove(0, 1500, 100), ssc32.ServoMove(1, 1600)], time_ms=500)
    assert ssc32.parse_line(line[:-1]) == [ssc32.GroupMove(((0, 1500, 100), (1, 1600, None)), 500)]
    assert ssc32.parse_line(b"# 5 P 1200") == [ssc32.GroupMove(((5, 1200, None),))]
    assert ssc32.parse_line(b"QP 5 QP 10") == [ssc32.Query("QP", (5, 10))]
    assert ssc32.parse_line(b"#3H #4L") == [ssc32.DiscreteOutput(3, True), ssc32.DiscreteOutput(4, False)]
    assert ssc32.parse_line(b"VER") == [ssc32.Query("VER")]
    assert ssc32.parse_line(b"Q") == [ssc32.Query("Q")]


@pytest.mark.parametrize("line", [b"P1500", b"#0X", b"#40P1500", b"#0S100", b"T100", b"\xff"])
def test_ssc32_parse_line_rejects_malformed(line):
    with pytest.raises(ValueError):
        ssc32.parse_line(line)
