"""Calibration, configuration, the bridge core and the transport, without ROS or a device."""

from __future__ import annotations

import logging
import math

import pytest
import serial
from ppdw_servo_bridge.bridge.calibration import JointCalibration, SafetyLimiter
from ppdw_servo_bridge.bridge.config import bridge_config, parse_joint_map, parse_safe_rad
from ppdw_servo_bridge.bridge.core import BridgeCore, Mode
from ppdw_servo_bridge.bridge.drivers import make_driver
from ppdw_servo_bridge.bridge.transport import SerialTransport, TransportError
from ppdw_servo_bridge.protocols import maestro

pytestmark = pytest.mark.timeout(30)
H = bytes.fromhex


class FakeClock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


class FakePort:
    """Stands in for a pyserial port: records writes, answers queries from a queue."""

    def __init__(self, fail_writes: bool = False) -> None:
        self.written: list[bytes] = []
        self.replies: list[bytes] = []
        self.fail_writes = fail_writes
        self.closed = False

    def write(self, data: bytes) -> int:
        if self.fail_writes:
            raise serial.SerialException("write failed: [Errno 5] Input/output error")
        self.written.append(bytes(data))
        return len(data)

    def read(self, n: int) -> bytes:
        return self.replies.pop(0)[:n] if self.replies else b""

    def reset_input_buffer(self) -> None:
        pass

    def close(self) -> None:
        self.closed = True


class Opener:
    def __init__(self) -> None:
        self.ports: list[FakePort] = []
        self.fail = 0  # number of upcoming opens that fail
        self.calls = 0

    def __call__(self, url, **kwargs) -> FakePort:
        self.calls += 1
        assert kwargs["timeout"] > 0 and kwargs["write_timeout"] > 0
        if self.fail:
            self.fail -= 1
            raise serial.SerialException(f"[Errno 2] could not open port {url}: No such file or directory")
        self.ports.append(FakePort())
        return self.ports[-1]

    @property
    def port(self) -> FakePort:
        return self.ports[-1]


def torso(**kw) -> JointCalibration:
    return JointCalibration(**{"name": "torso", "channel": 0, **kw})


def make_core(joints=None, protocol="maestro", timeout_s=0.5, rate_hz=100.0, keepalive_s=0.0):
    clock, opener = FakeClock(), Opener()
    transport = SerialTransport("/dev/fake", opener=opener, clock=clock, min_backoff_s=0.1, max_backoff_s=0.4)
    core = BridgeCore(
        joints or [torso()], make_driver(protocol), transport, timeout_s, rate_hz, keepalive_s, clock=clock
    )
    core.connect()
    opener.port.written.clear()
    return core, clock, opener


# --- calibration ---------------------------------------------------------------------------------


def test_calibration_maps_angles_and_back():
    cal = torso(center_us=1500.0, us_per_rad=636.6)
    assert cal.pulse_us(0.0) == 1500.0
    assert cal.pulse_us(0.5) == pytest.approx(1818.3)
    assert cal.angle_rad(cal.pulse_us(-0.3)) == pytest.approx(-0.3)
    reverse = torso(us_per_rad=-636.6)
    assert reverse.pulse_us(0.5) == pytest.approx(1181.7)
    assert torso(safe_rad=None).safe_pulse_us is None


@pytest.mark.parametrize(
    "kw",
    [
        {"us_per_rad": 0.0},
        {"min_us": 2000.0, "max_us": 1000.0},
        {"center_us": 900.0},
        {"safe_rad": 1.0},  # 2136.6 us: outside the limits
        {"center_us": math.nan},
        {"channel": -1},
        {"acceleration": 256},
        {"speed_us_s": -1.0},
    ],
)
def test_calibration_rejects_bad_values(kw):
    with pytest.raises(ValueError):
        torso(**kw)


def test_safety_limiter_clamps_and_logs_throttled(caplog):
    clock = FakeClock()
    limiter = SafetyLimiter({"torso": torso()}, warn_period_s=1.0, clock=clock)
    with caplog.at_level(logging.WARNING, logger="ppdw_servo_bridge"):
        assert limiter.pulses_us({"torso": 2.0}) == {"torso": 2000.0}
        assert limiter.pulses_us({"torso": -2.0}) == {"torso": 1000.0}
        assert limiter.pulses_us({"torso": 0.1}) == {"torso": pytest.approx(1563.66)}
        clock.t += 1.5
        limiter.pulses_us({"torso": 3.0})
    assert limiter.clamped_count == 3
    messages = [r.getMessage() for r in caplog.records]
    assert len(messages) == 2 and "clamped to 2000.0 us" in messages[0]
    assert "+1 similar suppressed" in messages[1]


# --- configuration -------------------------------------------------------------------------------


def test_bridge_config_reads_joint_blocks():
    cfg = bridge_config(
        {
            "joints": ["torso", "hip"],
            "torso.channel": 0,
            "hip.channel": 5,
            "hip.us_per_rad": -500,
            "hip.safe_rad": "off",
            "torso.safe_rad": False,  # YAML's unquoted off
        }
    )
    torso_cal, hip = cfg.joints
    assert (hip.channel, hip.us_per_rad, hip.safe_rad, torso_cal.safe_rad) == (5, -500.0, None, None)
    assert cfg.protocol == "maestro" and cfg.timeout_s == 0.5


@pytest.mark.parametrize(
    "values, match",
    [
        ({"protocol": "dynamixel"}, "protocol"),
        ({"joints": ["a", "b"]}, "share a channel"),
        ({"joints": []}, "joints"),
        ({"protocol": "ssc32", "torso.min_us": 400.0}, "exceed"),
        ({"protocol": "ssc32", "torso.channel": 32}, "channel"),
        ({"protocol": "ssc32", "hardware_timeout_s": 1.0}, "Maestro"),
        ({"timeout_s": 0.0}, "timeout_s"),
        ({"torso.min_us": 1600.0}, "center_us"),
        ({"torso.safe_rad": "home"}, "safe_rad"),
        ({"reconnect_min_s": 3.0}, "reconnect"),
        ({"device_number": 200}, "device_number"),
    ],
)
def test_bridge_config_rejects(values, match):
    with pytest.raises(ValueError, match=match):
        bridge_config(values)


def test_parse_safe_rad_and_joint_map():
    assert parse_safe_rad(0) == 0.0 and parse_safe_rad("OFF") is None
    assert parse_joint_map(["torso:waist", " knee_l : knee "]) == {"torso": "waist", "knee_l": "knee"}
    for bad in (["torso"], ["torso:a", "torso:b"], ["a:x", "b:x"], [":x"]):
        with pytest.raises(ValueError):
            parse_joint_map(bad)


# --- bridge core ---------------------------------------------------------------------------------


def test_connect_configures_speed_and_acceleration():
    clock, opener = FakeClock(), Opener()
    transport = SerialTransport("/dev/fake", opener=opener, clock=clock)
    joint = torso(speed_us_s=3500.0, acceleration=4)
    BridgeCore([joint], make_driver("maestro_pololu", 12), transport, clock=clock).connect()
    assert opener.port.written == [H("AA 0C 07 00 0C 01") + H("AA 0C 09 00 04 00")]  # speed 140, accel 4


def test_idle_bridge_sends_nothing_and_first_command_is_sent_at_once():
    core, clock, opener = make_core()
    for _ in range(3):
        clock.t += 0.2
        core.tick()
    assert opener.port.written == [] and core.mode is Mode.IDLE
    assert core.command_joint_state(["torso"], [0.0]) is True
    assert opener.port.written == [H("84 00 70 2E")]
    assert core.mode is Mode.STREAMING


def test_rate_limit_defers_and_coalesces():
    core, clock, opener = make_core(rate_hz=50.0)
    core.command({"torso": 0.0})
    clock.t += 0.005
    core.command({"torso": 0.1})
    core.command({"torso": 0.2})
    assert len(opener.port.written) == 1
    clock.t += 0.016
    core.tick()
    assert opener.port.written[1] == maestro.set_target(0, maestro.us_to_qus(1500 + 636.6 * 0.2))


def test_commands_are_clamped_by_the_one_safety_layer():
    core, _, opener = make_core()
    core.command({"torso": 5.0})
    assert opener.port.written == [maestro.set_target(0, 8000)]  # 2000 us
    assert core.commanded_angles()["torso"] == pytest.approx(500 / 636.6)


@pytest.mark.parametrize(
    "names, positions",
    [
        (["torso"], [math.nan]),
        (["torso"], [math.inf]),
        (["elbow"], [0.1]),
        (["torso"], [0.1, 0.2]),
        (["torso", "torso"], [0.1, 0.1]),
        ([], []),
    ],
)
def test_bad_joint_state_changes_nothing(names, positions):
    core, _, opener = make_core()
    core.command({"torso": 0.1})
    before = list(opener.port.written)
    assert core.command_joint_state(names, positions) is False
    assert opener.port.written == before and core.counts["rejected"] == 1
    assert core.commanded_angles() == pytest.approx({"torso": 0.1}, abs=1e-3)


def test_array_commands_follow_joint_order_and_length():
    joints = [torso(), JointCalibration("hip", 4)]
    core, _, opener = make_core(joints)
    assert core.command_array([0.0, 0.0]) is True
    assert opener.port.written == [maestro.set_target(0, 6000) + maestro.set_target(4, 6000)]
    assert core.command_array([0.1]) is False and core.command_array([0.1, math.nan]) is False
    assert len(opener.port.written) == 1


def test_watchdog_sends_safe_pose_once_and_resumes():
    core, clock, opener = make_core([torso(safe_rad=-0.1)], timeout_s=0.5)
    core.command({"torso": 0.2})
    clock.t += 0.4
    core.tick()
    assert len(opener.port.written) == 1
    clock.t += 0.2
    core.tick()
    core.tick()
    assert core.mode is Mode.WATCHDOG
    assert opener.port.written[1:] == [maestro.set_target(0, maestro.us_to_qus(1500 - 63.66))]
    clock.t += 0.02
    core.command({"torso": 0.0})
    assert core.mode is Mode.STREAMING and opener.port.written[-1] == H("84 00 70 2E")


def test_safe_off_stops_pulses_on_both_protocols():
    core, clock, opener = make_core([torso(safe_rad=None)], timeout_s=0.1)
    core.command({"torso": 0.0})
    clock.t += 0.2
    core.tick()
    assert opener.port.written[-1] == H("84 00 00 00")
    core, clock, opener = make_core([torso(safe_rad=None)], protocol="ssc32", timeout_s=0.1)
    core.command({"torso": 0.0})
    clock.t += 0.2
    core.tick()
    assert opener.port.written == [b"#0P1500\r", b"#0L\r"]


def test_stop_holds_safe_until_start():
    core, clock, opener = make_core([torso(safe_rad=0.05)])
    core.command({"torso": 0.3})
    core.stop()
    assert opener.port.written[-1] == maestro.set_target(0, maestro.us_to_qus(1500 + 636.6 * 0.05))
    n = len(opener.port.written)
    clock.t += 1.0
    assert core.command({"torso": 0.3}) is False
    core.tick()
    assert len(opener.port.written) == n and core.counts["ignored_stopped"] == 1
    assert core.start().startswith("started") and core.mode is Mode.IDLE
    assert core.command({"torso": 0.0}) is True and opener.port.written[-1] == H("84 00 70 2E")


def test_shutdown_goes_safe_and_closes():
    core, _, opener = make_core()
    core.command({"torso": 0.3})
    core.shutdown()
    assert opener.port.written[-1] == H("84 00 70 2E") and opener.port.closed


def test_port_failure_is_survived_and_state_resent_on_reconnect():
    core, clock, opener = make_core([torso(speed_us_s=100.0)])
    core.command({"torso": 0.0})
    opener.port.fail_writes = True
    clock.t += 0.02
    core.command({"torso": 0.1})  # fails: port closed, retry scheduled
    assert not core.transport.is_open and core.counts["write_failures"] == 1
    opener.fail = 2  # the port is still missing for two more attempts
    for _ in range(100):
        clock.t += 0.01
        core.tick()
        if len(opener.ports) == 2:
            break
    assert len(opener.ports) == 2 and opener.calls == 4 and core.transport.reconnects == 1
    # reconnected: speed configuration, then the latest target, resent
    assert opener.port.written[0] == H("87 00 04 00 89 00 00 00")
    assert opener.port.written[1] == maestro.set_target(0, maestro.us_to_qus(1500 + 63.66))


def test_keepalive_polls_the_maestro_while_quiet():
    core, clock, opener = make_core(keepalive_s=0.25)
    opener.port.replies.append(H("00 00"))
    clock.t += 0.3
    core.tick()
    assert opener.port.written == [H("A1")]


def test_error_poll_decodes_names():
    core, _, opener = make_core()
    opener.port.replies.append(H("10 00"))
    assert core.poll_errors() == ["serial_protocol_error"]
    assert core.status()["device_errors"] == "serial_protocol_error"


def test_measured_angles_read_back_positions():
    core, _, opener = make_core([torso(), JointCalibration("hip", 3)])
    opener.port.replies.append(H("70 17") + H("00 00"))  # 1500 us, and channel 3 off
    assert core.measured_angles() == {"torso": 0.0}
    assert opener.port.written[-1] == H("90 00 90 03")


# --- transport -----------------------------------------------------------------------------------


def test_missing_port_is_a_transport_error():
    t = SerialTransport("/dev/does-not-exist-ppdw")
    with pytest.raises(TransportError, match="cannot open serial port '/dev/does-not-exist-ppdw'"):
        t.open()


def test_transport_backoff_doubles_up_to_the_maximum():
    clock, opener = FakeClock(), Opener()
    t = SerialTransport("/dev/x", opener=opener, clock=clock, min_backoff_s=0.1, max_backoff_s=0.4)
    t.open()
    t.mark_failed("unplugged")
    opener.fail = 10
    attempts = []
    for _ in range(300):
        clock.t += 0.01
        before = opener.calls
        t.maintain()
        if opener.calls > before:
            attempts.append(round(clock.t - 100.0, 2))
    gaps = [round(b - a, 2) for a, b in zip(attempts, attempts[1:], strict=False)]
    assert attempts[0] == pytest.approx(0.1) and gaps[:4] == [0.1, 0.2, 0.4, 0.4]


def test_transport_query_over_pyserial_loop_url():
    t = SerialTransport("loop://", read_timeout_s=0.05)
    t.open()
    assert t.query(H("90 00"), 2) == H("90 00")  # the loopback echoes the request
    assert t.query(H("A1"), 2) is None and t.is_open  # a short reply is a timeout, not a failure


def test_transport_rejects_missing_timeouts():
    with pytest.raises(ValueError):
        SerialTransport("loop://", read_timeout_s=0)
