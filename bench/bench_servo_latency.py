"""Servo bridge latency and jitter at 50 Hz over a mock Maestro pty.

Publishes ``joint_commands`` at 50 Hz from a timer in this process to the installed ``bridge``
(configs/servo_maestro.yaml, read-back and error polling on, port = a pty served in this process by
the mock Maestro), and timestamps each Set Target when its bytes arrive at the device, on the same
clock (time.monotonic). Every command carries a distinct target, so each arrival is matched to its
publish. Reports publish->device latency (p50/p99/max) and the jitter of the device's input stream
(|interval - 20 ms|, p50/p99), with the publisher's own jitter and the machine's scheduling noise
floor during the run (how late a plain 50 Hz sleep loop in another process wakes) for comparison:
on a loaded machine the tails are the scheduler's, not the bridge's.

Targets: p99 latency < 5 ms, jitter p99 < 2 ms. Run: ``python bench/bench_servo_latency.py
[--seconds 20]`` with the workspace built (PPDW_INSTALL selects another install space).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src" / "ppdw_servo_bridge"))

if os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST") != "LOCALHOST":
    sys.exit("ROS_AUTOMATIC_DISCOVERY_RANGE must be LOCALHOST (DDS stays on this machine)")

import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from ppdw_servo_bridge.demo_stream import load_params_file  # noqa: E402
from ppdw_servo_bridge.mock.device import PtyDevice  # noqa: E402
from ppdw_servo_bridge.mock.maestro import MaestroEmulator  # noqa: E402
from ppdw_servo_bridge.nodes.processes import Proc, child_env, default_install_dir, executable, ros_args  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

RATE_HZ = 50.0
TARGET_P99_LATENCY_MS = 5.0
TARGET_P99_JITTER_MS = 2.0


def set_fifo(pid: int) -> None:
    """SCHED_FIFO priority 10 for pid (0 = this process); a note if not permitted."""
    try:
        os.sched_setscheduler(pid, os.SCHED_FIFO, os.sched_param(10))
    except (PermissionError, OSError) as exc:
        print(f"  (could not set SCHED_FIFO: {exc}; measuring with normal scheduling)")


FLOOR_PROBE = """
import os, sys, time
if sys.argv[2] == "rt":
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))
    except OSError:
        pass
rate, n = 50.0, int(float(sys.argv[1]) * 50.0)
start, late = time.monotonic(), []
for k in range(1, n + 1):
    due = start + k / rate
    time.sleep(max(0.0, due - time.monotonic()))
    late.append(time.monotonic() - due)
late.sort()
print(late[int(0.99 * (len(late) - 1))] * 1e3, late[-1] * 1e3)
"""


def start_floor_probe(seconds: float, realtime: bool) -> subprocess.Popen:
    """The machine's scheduling noise floor during the run: a plain 50 Hz sleep loop in its own process."""
    argv = [sys.executable, "-c", FLOOR_PROBE, str(seconds), "rt" if realtime else "-"]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, text=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="streaming time (s)")
    parser.add_argument(
        "--realtime",
        action="store_true",
        help="run the bridge and the publisher with SCHED_FIFO priority 10 (root)",
    )
    args = parser.parse_args()
    if args.realtime:
        set_fifo(0)
    install = default_install_dir()
    params_file = REPO / "configs" / "servo_maestro.yaml"
    work = Path(tempfile.mkdtemp(prefix="bench_servo_"))
    device = PtyDevice(MaestroEmulator(), link=work / "servo").start()
    cal = load_params_file(params_file, "maestro", device.path).joints[0]
    env = child_env(install, {"ROS_DOMAIN_ID": os.environ.get("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))})
    os.environ["ROS_DOMAIN_ID"] = env["ROS_DOMAIN_ID"]
    bridge = Proc(
        [executable(install, "bridge"), *ros_args(params_file, port=device.path)], env, work / "bridge.log"
    )
    if args.realtime:
        set_fifo(bridge.pid)  # before the child has started its DDS threads, which inherit it
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("bench_servo_latency", context=context)
    pub = node.create_publisher(JointState, "joint_commands", 10)
    count = int(args.seconds * RATE_HZ)
    # distinct targets, 1250.00 .. 1749.75 us in 0.25 us steps: each arrival identifies its command
    qus_values = [5000 + (i * 7) % 2000 for i in range(count)]
    publish_s: list[float] = []
    done = threading.Event()

    def tick() -> None:
        i = len(publish_s)
        if i >= count:
            done.set()
            return
        msg = JointState(name=[cal.name], position=[cal.angle_rad(qus_values[i] / 4.0)])
        publish_s.append(time.monotonic())
        pub.publish(msg)

    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    probe: subprocess.Popen | None = None
    try:
        deadline = time.monotonic() + 20.0
        while pub.get_subscription_count() == 0:
            if time.monotonic() > deadline or not bridge.alive():
                print(bridge.output(), file=sys.stderr)
                return 1
            time.sleep(0.05)
        time.sleep(0.5)  # let both ends finish matching before timing starts
        probe = start_floor_probe(args.seconds, args.realtime)
        node.create_timer(1.0 / RATE_HZ, tick)
        done.wait(args.seconds + 30.0)
        time.sleep(0.2)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        bridge.stop()
        device.close()
        if probe is not None and probe.poll() is None and not done.is_set():
            probe.kill()
    assert probe is not None
    floor_p99_ms, floor_max_ms = (float(x) for x in probe.communicate(timeout=60)[0].split())
    arrivals: dict[int, float] = {}
    for e in device.emulator.log.events:
        if e.event == "target" and e.channel == cal.channel:
            arrivals.setdefault(round(e.value_us * 4), e.time_s)
    pairs = [(publish_s[i], arrivals[q]) for i, q in enumerate(qus_values[: len(publish_s)]) if q in arrivals]
    if len(pairs) < 0.9 * count:
        print(f"only {len(pairs)} of {count} commands reached the device", file=sys.stderr)
        return 1
    pub_t, dev_t = np.array(pairs).T
    latency_ms = (dev_t - pub_t) * 1e3
    period_ms = 1e3 / RATE_HZ
    jitter_ms = np.abs(np.diff(dev_t) * 1e3 - period_ms)
    pub_jitter_ms = np.abs(np.diff(pub_t) * 1e3 - period_ms)
    p50, p99 = np.percentile(latency_ms, [50, 99])
    j50, j99 = np.percentile(jitter_ms, [50, 99])
    print(f"servo bridge @ {RATE_HZ:.0f} Hz over a mock Maestro pty: {len(pairs)}/{count} commands received")
    print(
        f"  latency joint_commands publish -> bytes at device: p50 {p50:.2f} ms, p99 {p99:.2f} ms, "
        f"max {latency_ms.max():.2f} ms   (target p99 < {TARGET_P99_LATENCY_MS:.0f} ms: "
        f"{'met' if p99 < TARGET_P99_LATENCY_MS else 'MISSED'})"
    )
    print(
        f"  output jitter |interval - {period_ms:.0f} ms| at the device: p50 {j50:.3f} ms, p99 {j99:.3f} ms   "
        f"(target p99 < {TARGET_P99_JITTER_MS:.0f} ms: {'met' if j99 < TARGET_P99_JITTER_MS else 'MISSED'})"
    )
    added_ms = np.abs(np.diff(latency_ms))  # output interval minus input interval
    print(
        f"  publisher's own jitter (timer in this process): p99 {np.percentile(pub_jitter_ms, 99):.3f} ms; "
        f"jitter added on the way (|change in latency|): p50 {np.percentile(added_ms, 50):.3f} ms, "
        f"p99 {np.percentile(added_ms, 99):.3f} ms"
    )
    sched = "SCHED_FIFO 10" if args.realtime else "normal scheduling"
    print(
        f"  machine: {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}, {sched}; noise floor during the "
        f"run: a plain 50 Hz sleep loop woke {floor_p99_ms:.2f} ms late at p99 (max {floor_max_ms:.1f} ms)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
