"""End to end over a real ROS graph and a pty: installed gait_player -> bridge -> mock_servo.

Every check reads what the mock device received (its CSV log). Waits poll for a condition (bounded
by a deadline and the pytest-timeout mark); nothing asserts on durations. Each test runs its nodes
in its own namespace and stops every process it started.
"""

from __future__ import annotations

import itertools
import json
import math
import signal
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import rclpy
import yaml
from conftest import REPO, executable
from diagnostic_msgs.msg import DiagnosticArray
from ppdw_servo_bridge.mock.device import LogEvent, read_event_log
from ppdw_servo_bridge.nodes.processes import Proc, child_env, ros_args, start_mock
from ppdw_sim.description.control import Gait, Oscillator
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

pytestmark = pytest.mark.timeout(60, method="signal")
_NS = itertools.count()


def install_dir() -> Path:
    return executable("ppdw_servo_bridge", "bridge").parents[3]


def wait_for(
    cond: Callable[[], object], what: str, timeout_s: float = 20.0, procs: tuple[Proc, ...] = ()
) -> object:
    """Poll cond until truthy; fail with what (and the processes' logs) after timeout_s."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = cond()
        if value:
            return value
        time.sleep(0.02)
    logs = "\n".join(f"--- {p.argv[0]}:\n{p.output()[-3000:]}" for p in procs)
    pytest.fail(f"timed out waiting for {what}\n{logs}")


def qus(pulse_us: float) -> int:
    """The Maestro's quarter-microsecond resolution."""
    return round(pulse_us * 4)


class Ros:
    """A test node in its own context, spun in a background thread."""

    def __init__(self) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node("servo_e2e_test", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        self.thread.join(timeout=5)


@pytest.fixture(scope="module")
def ros() -> Iterator[Ros]:
    harness = Ros()
    yield harness
    harness.close()


class Rig:
    """mock_servo + bridge (in namespace ns), with the test's publishers, clients and subscribers."""

    def __init__(
        self, ros: Ros, tmp: Path, joints: dict[str, dict], protocol: str = "maestro", **params
    ) -> None:
        self.ros, self.tmp, self.ns = ros, tmp, f"/servo_e2e_{next(_NS)}"
        self.csv = tmp / "device.csv"
        self.link = tmp / "servo_port"
        self.procs: list[Proc] = []
        self.protocol = protocol
        self.mock = self.start_mock(self.csv)
        ros_params = {"port": str(self.link), "protocol": protocol, "joints": list(joints), **params}
        ros_params.update(joints)
        self.params_file = tmp / "bridge.yaml"
        self.params_file.write_text(yaml.safe_dump({"/**/bridge": {"ros__parameters": ros_params}}))
        node = ros.node
        self.cmd_pub = node.create_publisher(JointState, f"{self.ns}/joint_commands", 10)
        self.arr_pub = node.create_publisher(Float64MultiArray, f"{self.ns}/bridge/commands", 10)
        self.diag: dict[str, str] = {}
        self.states: list[JointState] = []
        self.subs = [
            node.create_subscription(DiagnosticArray, f"{self.ns}/diagnostics", self._on_diag, 10),
            node.create_subscription(JointState, f"{self.ns}/joint_states", self.states.append, 10),
        ]
        self.bridge = self.start("bridge", ros_args(self.params_file))
        wait_for(
            lambda: self.cmd_pub.get_subscription_count() > 0,
            "the bridge's joint_commands subscription",
            procs=self.all,
        )

    @property
    def all(self) -> tuple[Proc, ...]:
        return tuple(self.procs)

    def start_mock(self, csv: Path) -> Proc:
        proc, port = start_mock(
            install_dir(), self.tmp, self.protocol, log_csv=csv, link=self.link, name=csv.stem
        )
        assert port == str(self.link)
        self.procs.append(proc)
        return proc

    def start(self, exe: str, args: list[str]) -> Proc:
        argv = [executable("ppdw_servo_bridge", exe), *args, "-r", f"__ns:={self.ns}"]
        proc = Proc(argv, child_env(install_dir()), self.tmp / f"{exe}.log")
        self.procs.append(proc)
        return proc

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            self.diag = {kv.key: kv.value for kv in status.values}

    def targets(self, csv: Path | None = None, channel: int = 0) -> list[LogEvent]:
        rows = read_event_log(csv or self.csv) if (csv or self.csv).exists() else []
        return [e for e in rows if e.event == "target" and e.channel == channel]

    def wait_target(self, pulse_us: float, after: int = 0, channel: int = 0) -> int:
        """Wait until the device receives pulse_us (at Maestro resolution) after the first `after` targets."""

        def find() -> int | None:
            rows = self.targets(channel=channel)
            hits = [i for i, e in enumerate(rows) if i >= after and qus(e.value_us) == qus(pulse_us)]
            return hits[0] + 1 if hits else None

        return wait_for(find, f"target {pulse_us:.2f} us on channel {channel}", procs=self.all)

    def publish(self, names: list[str], positions: list[float]) -> None:
        self.cmd_pub.publish(JointState(name=names, position=positions))

    def trigger(self, service: str) -> Trigger.Response:
        client = self.ros.node.create_client(Trigger, f"{self.ns}/bridge/{service}")
        assert client.wait_for_service(timeout_sec=10.0)
        future = client.call_async(Trigger.Request())
        response = wait_for(lambda: future.done() and future.result(), service)
        self.ros.node.destroy_client(client)
        return response

    def set_parameter(self, name: str, value: float | str) -> bool:
        client = self.ros.node.create_client(SetParameters, f"{self.ns}/bridge/set_parameters")
        assert client.wait_for_service(timeout_sec=10.0)
        if isinstance(value, str):
            pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(value))
        request = SetParameters.Request(parameters=[ParameterMsg(name=name, value=pv)])
        future = client.call_async(request)
        response = wait_for(lambda: future.done() and future.result(), f"set {name}")
        self.ros.node.destroy_client(client)
        return response.results[0].successful

    def close(self) -> list[int]:
        codes = [p.stop() for p in reversed(self.procs)]
        for sub in self.subs:
            self.ros.node.destroy_subscription(sub)
        self.ros.node.destroy_publisher(self.cmd_pub)
        self.ros.node.destroy_publisher(self.arr_pub)
        return codes


@pytest.fixture
def rigs(ros, tmp_path) -> Iterator[Callable[..., Rig]]:
    made: list[Rig] = []

    def make(joints: dict[str, dict], **params) -> Rig:
        made.append(Rig(ros, tmp_path, joints, **params))
        return made[-1]

    yield make
    for rig in made:
        rig.close()


def in_order_matches(received: list[int], expected: list[int]) -> int:
    """Number of received values found in expected in order (each expected sample used once)."""
    k = matched = 0
    for value in received:
        for j in range(k, len(expected)):
            if expected[j] == value:
                matched, k = matched + 1, j + 1
                break
    return matched


def test_gait_player_stream_reaches_the_device_through_the_calibration(rigs, tmp_path):
    gait_file = tmp_path / "gait.json"
    gait_file.write_text(
        json.dumps(
            {
                "cycle_s": 0.8,
                "oscillators": [
                    {"joint": "torso", "amplitude_rad": 0.3},
                    {"joint": "upper_hip", "amplitude_rad": 0.2, "phase_rad": 1.0},
                ],
            }
        )
    )
    waist = {
        "channel": 3,
        "center_us": 1520.0,
        "us_per_rad": -600.0,
        "min_us": 1100.0,
        "max_us": 1900.0,
        "safe_rad": "off",
    }
    rig = rigs({"waist": waist}, timeout_s=1.0)  # above VM stalls (up to ~0.3 s seen), below the test waits
    player = rig.start(
        "gait_player",
        ros_args(
            genome=str(gait_file),
            rate_hz=50.0,
            duration_s=1.5,
            ramp_s=0.4,
            amplitude_scale=0.8,
            joint_map=["torso:waist"],
        ),
    )
    assert (
        wait_for(lambda: player.popen.poll() is not None, "gait_player to finish", procs=rig.all)
        and player.popen.returncode == 0
    )
    # the watchdog's "off" (target 0) ends the stream: everything before it is the gait
    rows = wait_for(
        lambda: (r := rig.targets(channel=3)) and r[-1].value_us == 0.0 and r,
        "the watchdog's off",
        procs=rig.all,
    )
    received = [qus(e.value_us) for e in rows[:-1]]
    gait = Gait({"torso": Oscillator(0.3, 0.8), "upper_hip": Oscillator(0.2, 0.8, 1.0)})  # what the file says
    expected = []
    for k in range(75):  # 1.5 s at 50 Hz
        t = k / 50.0
        angle = gait.targets_rad(t, 0.8 * min(1.0, t / 0.4))["torso"]
        expected.append(qus(1520.0 - 600.0 * angle))
    assert len(received) >= 30, f"only {len(received)} of 75 samples arrived"
    assert in_order_matches(received, expected) == len(received), (received, expected)
    assert {e.channel for e in read_event_log(rig.csv) if e.event == "target"} == {3}  # upper_hip not mapped
    assert not [e for e in read_event_log(rig.csv) if e.event == "error"]


def test_watchdog_sends_the_safe_pose_and_joint_states_read_it_back(rigs):
    rig = rigs({"torso": {"channel": 0, "safe_rad": -0.1}}, timeout_s=0.3, state_rate_hz=20.0)
    for _ in range(5):
        rig.publish(["torso"], [0.2])
        time.sleep(0.02)
    n = rig.wait_target(1500.0 + 636.6 * 0.2)
    rig.wait_target(1500.0 - 63.66, after=n)  # nothing else sends that pulse: the watchdog fired
    wait_for(lambda: rig.diag.get("mode") == "watchdog", "diagnostics mode watchdog", procs=rig.all)
    wait_for(
        lambda: rig.states and abs(rig.states[-1].position[0] - (qus(1436.34) / 4 - 1500.0) / 636.6) < 1e-9,
        "joint_states at the safe pose (read back with Get Position)",
    )
    rig.publish(["torso"], [0.0])
    rig.wait_target(1500.0, after=n)  # a new command resumes streaming


def test_stop_holds_safe_until_start(rigs):
    rig = rigs({"torso": {"channel": 0, "safe_rad": 0.05}}, timeout_s=30.0, diagnostics_rate_hz=20.0)
    rig.publish(["torso"], [0.2])
    n = rig.wait_target(1500.0 + 636.6 * 0.2)
    response = rig.trigger("stop")
    assert response.success and "stopped" in response.message
    n = rig.wait_target(1500.0 + 636.6 * 0.05, after=n)
    rig.publish(["torso"], [-0.3])  # ignored while stopped
    wait_for(
        lambda: int(rig.diag.get("ignored_stopped", 0)) >= 1,
        "the bridge to ignore the command",
        procs=rig.all,
    )
    assert rig.trigger("start").success
    rig.publish(["torso"], [0.15])
    rig.wait_target(1500.0 + 636.6 * 0.15, after=n)
    pulses = [qus(e.value_us) for e in rig.targets()]
    assert qus(1500.0 - 636.6 * 0.3) not in pulses
    assert not rig.trigger("start").success  # not stopped any more


def test_bad_messages_and_parameters_change_nothing(rigs):
    rig = rigs({"torso": {"channel": 0}, "hip": {"channel": 1}}, timeout_s=30.0, diagnostics_rate_hz=20.0)
    rig.publish(["torso", "hip"], [0.1, 0.1])
    rig.wait_target(1500.0 + 63.66)
    before = len(read_event_log(rig.csv))
    for names, positions in [
        (["torso"], [math.nan]),
        (["torso"], [math.inf]),
        (["elbow"], [0.2]),
        (["torso", "hip"], [0.2]),
        (["torso", "torso"], [0.2, 0.2]),
    ]:
        rig.publish(names, positions)
    rig.arr_pub.publish(Float64MultiArray(data=[0.2]))
    rig.arr_pub.publish(Float64MultiArray(data=[0.2, math.nan]))
    # parameters: out of range and read-only changes are refused
    assert not rig.set_parameter("torso.min_us", 1600.0)  # above center_us
    assert not rig.set_parameter("torso.safe_rad", "home")
    assert not rig.set_parameter("port", "/dev/ttyS0")
    # markers, one per topic: once they arrive, the bad messages before them have been handled
    rig.publish(["torso"], [0.05])
    rig.arr_pub.publish(Float64MultiArray(data=[0.07, -0.07]))
    rig.wait_target(1500.0 + 636.6 * 0.05)
    rig.wait_target(1500.0 - 636.6 * 0.07, channel=1)
    wait_for(
        lambda: int(rig.diag.get("rejected", 0)) >= 7, "7 rejected messages in diagnostics", procs=rig.all
    )
    after = [(e.channel, qus(e.value_us)) for e in read_event_log(rig.csv)[before:]]
    assert sorted(after) == sorted(
        [(0, qus(1500 + 636.6 * 0.05)), (0, qus(1500 + 636.6 * 0.07)), (1, qus(1500 - 636.6 * 0.07))]
    )
    # a valid calibration change applies to the next command
    assert rig.set_parameter("torso.center_us", 1550.0)
    rig.publish(["torso"], [0.0])
    rig.wait_target(1550.0)
    assert rig.bridge.alive()


def test_sigterm_sends_the_safe_pose_and_exits_cleanly(rigs):
    rig = rigs({"torso": {"channel": 0, "safe_rad": 0.1}}, timeout_s=30.0)
    rig.publish(["torso"], [-0.2])
    n = rig.wait_target(1500.0 - 636.6 * 0.2)
    rig.bridge.popen.send_signal(signal.SIGTERM)
    code = rig.bridge.wait(20.0)
    assert code == 0, f"exit {code}:\n{rig.bridge.output()[-3000:]}"
    assert [qus(e.value_us) for e in rig.targets()[n:]] == [qus(1500.0 + 63.66)]
    assert "Traceback" not in rig.bridge.output()


def test_device_disappearing_and_coming_back_is_survived(rigs, tmp_path):
    rig = rigs(
        {"torso": {"channel": 0}},
        timeout_s=1.0,
        reconnect_min_s=0.05,
        reconnect_max_s=0.2,
        diagnostics_rate_hz=10.0,
    )
    gait_file = tmp_path / "torso.json"
    gait_file.write_text(json.dumps({"joint": "torso", "amplitude_rad": 0.2, "cycle_s": 1.0}))
    rig.start("gait_player", ros_args(genome=str(gait_file), ramp_s=0.0))  # until stopped
    wait_for(lambda: len(rig.targets()) >= 5, "targets before the unplug", procs=rig.all)
    rig.mock.kill()  # yanked out: the pty vanishes...
    rig.link.unlink()  # ...and so does the device node
    wait_for(lambda: rig.diag.get("connected") == "False", "the bridge to notice the unplug", procs=rig.all)
    assert rig.bridge.alive()
    second_csv = tmp_path / "device_again.csv"
    rig.mock = rig.start_mock(second_csv)  # plugged back in at the same path
    wait_for(lambda: len(rig.targets(second_csv)) >= 5, "targets after the replug", procs=rig.all)
    assert rig.bridge.alive()
    wait_for(
        lambda: int(rig.diag.get("reconnects", 0)) >= 1 and rig.diag.get("connected") == "True",
        "reconnect count",
    )


def failed_start_output(exe: str, params: dict, log: Path) -> str:
    """Start ``exe`` of ppdw_servo_bridge with ``params``; it must exit with status 1 (a clear error,
    no hang) within 30 s. Its output."""
    proc = Proc([executable("ppdw_servo_bridge", exe), *ros_args(**params)], child_env(install_dir()), log)
    try:
        assert proc.wait(30.0) == 1
    finally:
        proc.stop()
    return proc.output()


def test_missing_port_at_start_is_a_clear_error(tmp_path):
    out = failed_start_output("bridge", {"port": str(tmp_path / "no_such_port")}, tmp_path / "bridge.log")
    assert "cannot open serial port" in out and "no_such_port" in out
    assert "Traceback" not in out


def test_invalid_parameters_at_start_are_a_clear_error(tmp_path):
    out = failed_start_output("bridge", {"port": "loop://", "torso.min_us": 1800.0}, tmp_path / "bridge.log")
    assert "invalid parameters" in out and "center_us" in out and "Traceback" not in out
    for params, message in [
        ({"genome": str(tmp_path / "missing.json")}, "cannot read gait file"),
        ({"genome": str(REPO / "configs" / "gait_torso.json"), "rate_hz": "fast"}, "rate_hz"),
        (
            {"genome": str(REPO / "configs" / "gait_torso.json"), "joint_map": ["knee:knee"]},
            "not in the gait",
        ),
    ]:
        out = failed_start_output("gait_player", params, tmp_path / "gait_player.log")
        assert message in out and "Traceback" not in out, out


def test_demo_stream_over_ssc32_with_the_shipped_params_file(tmp_path):
    from ppdw_servo_bridge.demo_stream import stream

    result = stream(
        REPO / "configs" / "gait_torso.json",
        1.0,
        "ssc32",
        install_dir=install_dir(),
        params_file=REPO / "configs" / "servo_ssc32.yaml",
        workdir=tmp_path,
    )
    gait = [round(v) for v in result.received_us(0)]
    tail = 0
    while gait and gait[-1] == 1500:  # the watchdog's and the shutdown's safe pose (safe_rad 0)
        gait.pop()
        tail += 1
    assert tail >= 1
    expected = []
    for k in range(50):
        t = k / 50.0
        angle = Gait({"torso": Oscillator(0.25, 1.0)}).targets_rad(t, min(1.0, t / 0.25))["torso"]
        expected.append(round(1500.0 + 636.6 * angle))
    assert len(gait) >= 20 and in_order_matches(gait, expected) == len(gait)
    assert "device errors: none" in result.summary()


def test_genome_file_streams_through_the_shipped_maestro_config(rigs, tmp_path):
    """Last: needs ppdw_sim.description.walker.gait_from_genome_file (the lead's genome-file reader)."""
    from ppdw_sim.description.genome import genome_length
    from ppdw_sim.description.walker import gait_from_genome_file

    genome = tmp_path / "best_seed0.json"
    genome.write_text(
        json.dumps(
            {"config": str(REPO / "configs" / "demo.yaml"), "loci": [0.3] * genome_length("ppdw_biped")}
        )
    )
    gait = gait_from_genome_file(genome)
    shipped = yaml.safe_load((REPO / "configs" / "servo_maestro.yaml").read_text())["bridge"][
        "ros__parameters"
    ]
    cal = shipped["torso"]
    rig = rigs({"torso": cal}, timeout_s=1.0, readback=shipped["readback"])
    player = rig.start("gait_player", ros_args(genome=str(genome), duration_s=1.0, ramp_s=0.0))
    assert (
        wait_for(lambda: player.popen.poll() is not None, "gait_player", procs=rig.all)
        and player.popen.returncode == 0
    )
    rows = wait_for(
        lambda: (r := rig.targets()) and len(r) > 1 and qus(r[-1].value_us) == qus(cal["center_us"]) and r,
        "the watchdog's safe pose",
        procs=rig.all,
    )
    received = [qus(e.value_us) for e in rows[:-1]]
    expected = []
    for k in range(50):
        pulse = cal["center_us"] + cal["us_per_rad"] * gait.targets_rad(k / 50.0)["torso"]
        expected.append(qus(min(cal["max_us"], max(cal["min_us"], pulse))))  # the bridge's clamp
    assert len(received) >= 20 and in_order_matches(received, expected) == len(received)
    assert max(received) <= qus(cal["max_us"]) and min(received) >= qus(cal["min_us"])
