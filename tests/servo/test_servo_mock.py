"""The mock controllers: protocol behaviour, dynamics, errors, the CSV log, the pty and the CLI."""

from __future__ import annotations

import os
import signal
import subprocess

import pytest
from ppdw_servo_bridge.bridge.transport import SerialTransport
from ppdw_servo_bridge.mock.device import EventLog, PtyDevice, read_event_log
from ppdw_servo_bridge.mock.maestro import MaestroEmulator
from ppdw_servo_bridge.mock.ssc32 import Ssc32Emulator
from ppdw_servo_bridge.nodes.processes import child_env
from ppdw_servo_bridge.protocols import maestro, ssc32

pytestmark = pytest.mark.timeout(30)
H = bytes.fromhex


class Clock:
    def __init__(self) -> None:
        self.t = 10.0

    def __call__(self) -> float:
        return self.t


def position_us(dev: MaestroEmulator, channel: int) -> float:
    return maestro.decode_position(dev.receive(maestro.get_position(channel))) / 4.0


def test_maestro_targets_answer_position_and_clamp_like_the_device():
    dev = MaestroEmulator(clock=Clock())
    assert dev.receive(H("84 00 70 2E") + H("90 00")) == H("70 17")
    assert dev.receive(
        maestro.pololu(maestro.set_target(1, 9000)) + maestro.pololu(maestro.get_position(1))
    ) == (
        (8000).to_bytes(2, "little")  # clamped to the default 2000 us maximum
    )
    assert dev.receive(maestro.pololu(maestro.set_target(2, 6000), device_number=7)) == b""  # other device
    assert dev.channels[2].target == 0
    targets = [(e.channel, e.value_us) for e in dev.log.events if e.event == "target"]
    assert targets == [(0, 1500.0), (1, 2250.0)]  # logged as received


def test_maestro_speed_and_acceleration_move_the_position_over_time():
    clock = Clock()
    dev = MaestroEmulator(clock=clock)
    dev.receive(maestro.set_target(0, 6000))
    dev.receive(maestro.set_speed(0, 40))  # 40 qus / 10 ms = 1000 us/s
    dev.receive(maestro.set_target(0, 7000))  # +250 us
    assert dev.receive(maestro.get_moving_state()) == H("01")
    clock.t += 0.1
    assert position_us(dev, 0) == pytest.approx(1600.0)
    clock.t += 0.2
    assert position_us(dev, 0) == 1750.0 and dev.receive(maestro.get_moving_state()) == H("00")
    dev.receive(maestro.set_acceleration(0, 10) + maestro.set_speed(0, 0) + maestro.set_target(0, 6000))
    clock.t += 0.01
    assert 1740.0 < position_us(dev, 0) < 1750.0  # accelerating from rest
    clock.t += 1.0
    assert position_us(dev, 0) == 1500.0


def test_maestro_errors_are_recorded_sent_home_and_cleared_by_get_errors():
    dev = MaestroEmulator(clock=Clock())
    dev.receive(maestro.set_target(0, 6000))
    dev.receive(H("05"))  # a data byte without a command
    assert dev.channels[0].target == 0  # home = off
    assert maestro.error_names(maestro.decode_errors(dev.receive(maestro.get_errors()))) == [
        "serial_protocol_error"
    ]
    assert dev.receive(maestro.get_errors()) == H("00 00")
    dev.receive(maestro.set_target(30, 6000))  # no such channel on a 24-channel Maestro
    assert dev.receive(maestro.get_errors()) == H("10 00")
    assert [e.event for e in dev.log.events].count("error") == 2


def test_maestro_crc_mode():
    dev = MaestroEmulator(crc=True, clock=Clock())
    dev.receive(maestro.with_crc(maestro.set_target(0, 6000)))
    assert dev.channels[0].target == 6000
    dev.receive(maestro.set_target(0, 7000) + b"\x00")  # wrong CRC byte
    assert dev.channels[0].target == 0
    assert dev.receive(maestro.with_crc(maestro.get_errors())) == H("08 00")


def test_maestro_serial_timeout_goes_home():
    clock = Clock()
    dev = MaestroEmulator(serial_timeout_s=0.5, clock=clock)
    dev.receive(maestro.set_target(0, 6000))
    clock.t += 0.4
    dev.poll()
    assert dev.channels[0].target == 6000
    clock.t += 0.2
    dev.poll()
    assert dev.channels[0].target == 0
    assert maestro.error_names(maestro.decode_errors(dev.receive(maestro.get_errors()))) == ["serial_timeout"]


def test_ssc32_moves_queries_and_errors():
    clock = Clock()
    dev = Ssc32Emulator(clock=clock)
    assert dev.receive(b"VER\r") == b"SSC32-V2.50USB\r"
    dev.receive(b"#0P1500S1000\r")  # first move: S ignored, jumps
    assert dev.receive(b"QP 0\r") == bytes((150,)) and dev.receive(b"Q\r") == b"."
    dev.receive(b"#0P2000S1000 #1P1000\r")
    assert dev.receive(b"Q\r") == b"+"
    clock.t += 0.25
    assert dev.receive(b"QP 0 QP 1\r") == bytes((175, 100))
    clock.t += 0.3  # at 2000 us
    dev.receive(b"#0P1000T100\r")
    clock.t += 0.05
    assert dev.receive(b"QP 0\r") == bytes((150,))  # half way through a 100 ms timed move
    dev.receive(b"#0P1200\x1b#0P2500\r")  # ESC cancelled the first line
    assert dev.channels[0].target == 2500
    dev.receive(b"#0L\r")
    assert dev.receive(b"QP 0\r") == b"\x00"
    dev.receive(b"#0Z\r")
    assert dev.errors and "bad line" in dev.errors[0]
    targets = [(e.channel, e.value_us) for e in dev.log.events if e.event == "target"]
    assert targets == [(0, 1500.0), (0, 2000.0), (1, 1000.0), (0, 1000.0), (0, 2500.0), (0, 0.0)]


def test_event_log_csv_round_trip(tmp_path):
    log = EventLog(tmp_path / "log.csv")
    dev = MaestroEmulator(log=log, clock=Clock())
    dev.receive(maestro.set_target(3, 6001) + H("05"))
    log.close()
    rows = read_event_log(tmp_path / "log.csv")
    assert [(r.event, r.channel, r.value_us) for r in rows] == [
        ("target", 3, 1500.25),
        ("error", -1, 0.0),
        ("home", -1, 0.0),
    ]


def test_pty_device_serves_a_transport_and_a_restarted_device_at_the_same_link(tmp_path):
    link = tmp_path / "servo"
    first = PtyDevice(MaestroEmulator(), link=link).start()
    t = SerialTransport(str(link), read_timeout_s=0.5, min_backoff_s=0.01, max_backoff_s=0.02)
    try:
        t.open()
        assert t.write(maestro.set_target(0, 6000))
        assert t.query(maestro.get_position(0), 2) == H("70 17")
        first.close()  # the device goes away
        assert not link.exists()
        assert t.query(maestro.get_position(0), 2) is None and not t.is_open
        assert not t.maintain()
        second = PtyDevice(MaestroEmulator(), link=link).start()
        try:
            while not t.maintain():  # bounded by the test timeout
                pass
            assert t.write(maestro.set_target(0, 7000))
            assert t.query(maestro.get_position(0), 2) == (7000).to_bytes(2, "little")
        finally:
            second.close()
    finally:
        t.close()
        first.close()


def test_mock_servo_cli_prints_its_port_and_exits_cleanly(tmp_path, exe):
    link = tmp_path / "port"
    mock = exe("ppdw_servo_bridge", "mock_servo")
    proc = subprocess.Popen(
        [mock, "--protocol", "ssc32", "--link", str(link), "--log-csv", str(tmp_path / "l.csv")],
        env=child_env(mock.parents[3]),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        assert proc.stdout.readline().strip() == str(link)
        assert os.path.realpath(link).startswith("/dev/pts/")
        t = SerialTransport(str(link), read_timeout_s=1.0)
        t.open()
        assert ssc32.decode_version(t.query(b"VER\r", len(b"SSC32-V2.50USB\r"))) == "SSC32-V2.50USB"
        t.close()
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=10) == 0
        assert not link.exists()
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        proc.stdout.close()
        proc.stderr.close()
