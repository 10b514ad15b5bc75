"""MCAP recording costs: walk-replay size, Recorder write throughput, and (``--ros``) end-to-end
recording through the installed ``record`` node.

1. A walk replay of 600 frames (6 s at 100 Hz) of an 8-joint, 9-link walker: bytes on disk per
   compression, bytes per frame, write time.
2. ``Recorder.write`` of pre-serialized 8-joint JointState messages: messages/s and MB/s.
3. The evolve log's per-generation flush (issue 15): demo-sized generations (24 result messages,
   the best, a 150-frame replay, the progress marker) written with no flush, with a flush at every
   generation, and with flush + fsync: time per generation, file size, and the ratios.
4. ``--ros``: a publisher at a fixed rate -> installed ``record`` (subscription, raw CDR) -> file;
   messages recorded vs published.

Run: ``python bench/bench_mcap.py [--ros]`` (``--ros`` needs the workspace built; PPDW_INSTALL
selects another install space).
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src" / "ppdw_evolve"))

if os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST") != "LOCALHOST":
    sys.exit("ROS_AUTOMATIC_DISCOVERY_RANGE must be LOCALHOST (DDS stays on this machine)")

from ppdw_evolve.mcap.reader import scan  # noqa: E402
from ppdw_evolve.mcap.recorder import Recorder  # noqa: E402
from ppdw_evolve.mcap.walk_replay import WalkFrame, write_walk_replay  # noqa: E402
from rclpy.serialization import serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

LEGS = ("fl", "fr", "hl", "hr")
T0 = 1_800_000_000_000_000_000


def walker() -> tuple[str, list[str]]:
    """URDF of a 9-link walker (body + 4 legs x thigh/shin) and its 8 joint names."""
    links = ['<link name="body"/>'] + [f'<link name="{leg}_{p}"/>' for leg in LEGS for p in ("thigh", "shin")]
    joints, names = [], []
    for leg in LEGS:
        for joint, parent, child in (
            (f"{leg}_hip", "body", f"{leg}_thigh"),
            (f"{leg}_knee", f"{leg}_thigh", f"{leg}_shin"),
        ):
            names.append(joint)
            joints.append(
                f'<joint name="{joint}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
                f'<axis xyz="0 1 0"/></joint>'
            )
    return f'<robot name="walker">{"".join(links + joints)}</robot>', names


def frames(n: int, names: list[str]) -> list[WalkFrame]:
    """Smooth gait-like motion: every link moves a little each frame (realistic for compression)."""
    out = []
    for k in range(n):
        t = k * 0.01
        poses = {
            "body": (
                (0.4 * t, 0.01 * math.sin(t), 0.45 + 0.01 * math.sin(12 * t)),
                (0.0, 0.0, math.sin(0.05 * t), math.cos(0.05 * t)),
            )
        }
        for i, leg in enumerate(LEGS):
            a = 0.3 * math.sin(6 * t + i)
            for j, part in enumerate(("thigh", "shin")):
                poses[f"{leg}_{part}"] = (
                    (0.4 * t + 0.3 * (1 - 2 * (i // 2)), 0.15 * (1 - 2 * (i % 2)), 0.45 - 0.3 * j),
                    (0.0, math.sin(a / 2), 0.0, math.cos(a / 2)),
                )
        out.append(
            WalkFrame(
                t,
                names,
                [0.3 * math.sin(6 * t + i) for i in range(8)],
                [1.8 * math.cos(6 * t + i) for i in range(8)],
                [2.0 * math.sin(6 * t) for _ in range(8)],
                poses,
                "body",
            )
        )
    return out


def bench_walk_replay(tmp: Path) -> None:
    urdf, names = walker()
    walk = frames(600, names)
    for compression in ("zstd", "lz4", "none"):
        path = tmp / f"replay_{compression}.mcap"
        start = time.perf_counter()
        with Recorder(path, compression=compression) as rec:
            write_walk_replay(rec, urdf, walk, T0)
        elapsed = time.perf_counter() - start
        size = path.stat().st_size
        print(
            f"walk replay 600 frames, 8 joints, 9 links, {compression:>4}: {size / 1024:7.1f} KiB "
            f"({size / 600:5.0f} B/frame), written in {elapsed * 1000:5.0f} ms"
        )


def bench_recorder(tmp: Path, n: int = 20_000) -> None:
    msg = JointState(name=[f"joint_{i}" for i in range(8)])
    payloads = []
    for k in range(n):
        msg.position = [math.sin(0.01 * k + i) for i in range(8)]
        msg.velocity = [math.cos(0.01 * k + i) for i in range(8)]
        payloads.append(serialize_message(msg))
    mb = sum(len(p) for p in payloads) / 1e6
    for compression in ("zstd", "lz4", "none"):
        path = tmp / f"throughput_{compression}.mcap"
        start = time.perf_counter()
        with Recorder(path, compression=compression) as rec:
            for k, data in enumerate(payloads):
                rec.write("/joint_states", "sensor_msgs/msg/JointState", data, T0 + k * 1_000_000)
        elapsed = time.perf_counter() - start
        print(
            f"Recorder.write {compression:>4}: {n / elapsed:8.0f} msg/s, {mb / elapsed:5.1f} MB/s payload, "
            f"file {path.stat().st_size / mb / 1e6:4.2f} x payload"
        )


def bench_generation_flush(tmp: Path, generations: int = 48, repeats: int = 5) -> None:
    import json

    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    from std_msgs.msg import Float64MultiArray, String

    urdf, names = walker()
    # 6 s at 100 Hz, every 4th frame: what the evolve log replays; a different stretch of motion
    # per generation (identical replays would compress across generations unrealistically well)
    walks = [frames(150 * (g + 1), names)[150 * g :] for g in range(min(generations, 8))]
    result = {"fitness": 0.0123, "distance_m": 0.0123, "energy_paper_j": 12.3, "mechanical_energy_j": 4.5,
              "cost_of_transport": 1.2, "walking_cycle_s": 0.8, "angular_velocity_rad_s": 7.1,
              "terminated": None, "sim_time_s": 6.0, "actuated_joints": 1, "episode": 17}  # fmt: skip
    results = [
        serialize_message(String(data=json.dumps({"seed": 0, "generation": 0, "index": i,
                                                  "loci": [0.1 * i + k for k in range(10)], **result})))
        for i in range(24)
    ]  # fmt: skip
    best = serialize_message(Float64MultiArray(data=[0.5] * 10))
    status = DiagnosticStatus(name="seed 0", message="seed 0 generation 0")
    status.values = [KeyValue(key=k, value="0.123") for k in ("seed", "generation", "best", "mean", "worst")]
    marker = serialize_message(status)
    timing: dict[str, float] = {}
    cpu: dict[str, float] = {}
    sizes: dict[str, int] = {}
    in_flush: dict[str, float] = {}
    for mode in ("none", "flush", "fsync"):
        best_s = best_cpu = math.inf
        for r in range(repeats):
            path = tmp / f"gens_{mode}_{r}.mcap"
            start, start_cpu = time.perf_counter(), time.process_time()
            with Recorder(path, compression="zstd") as rec:
                t = T0
                for g in range(generations):
                    for data in results:
                        rec.write("/evolve/results", "std_msgs/msg/String", data, t)
                    rec.write("/evolve/best", "std_msgs/msg/Float64MultiArray", best, t)
                    walk = walks[g % len(walks)]
                    write_walk_replay(
                        rec, urdf, walk, t + 1_000_000 - int(walk[0].t_s * 1e9), prefix="/replay"
                    )
                    rec.write("/evolve/progress", "diagnostic_msgs/msg/DiagnosticStatus", marker, t)
                    if mode != "none":
                        f0 = time.perf_counter()
                        rec.flush(fsync=mode == "fsync")
                        in_flush[mode] = in_flush.get(mode, 0.0) + time.perf_counter() - f0
                    t += 7_000_000_000
            best_s = min(best_s, time.perf_counter() - start)
            best_cpu = min(best_cpu, time.process_time() - start_cpu)
            sizes[mode] = path.stat().st_size
        timing[mode], cpu[mode] = best_s / generations, best_cpu / generations
    for mode in ("none", "flush", "fsync"):
        print(
            f"evolve log, {generations} demo generations, {mode:>5}: wall {timing[mode] * 1000:6.1f} ms/gen "
            f"(x{timing[mode] / timing['none']:4.2f}), CPU {cpu[mode] * 1000:6.1f} ms/gen "
            f"(x{cpu[mode] / cpu['none']:4.2f}), file {sizes[mode] / 1024:7.1f} KiB (x{sizes[mode] / sizes['none']:4.2f})"
            + (
                f", in flush {in_flush[mode] / generations / repeats * 1000:.2f} ms/gen"
                if mode in in_flush
                else ""
            )
        )


def bench_ros(tmp: Path, rate_hz: float = 1000.0, seconds: float = 3.0) -> None:
    import rclpy
    from rclpy.node import Node

    install = Path(os.environ.get("PPDW_INSTALL", REPO / "ros_ws" / "install"))
    exe = install / "ppdw_evolve" / "lib" / "ppdw_evolve" / "record"
    out = tmp / "e2e.mcap"
    topic = f"/bench_mcap_{os.getpid()}/joint_states"
    rclpy.init()
    node = Node("bench_mcap")
    pub = node.create_publisher(JointState, topic, 1000)
    rec = subprocess.Popen(
        [str(exe), "--ros-args", "-p", f"output:={out}", "-p", f"topics:=['{topic}']"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 20
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        msg = JointState(name=[f"joint_{i}" for i in range(8)], position=[0.0] * 8, velocity=[0.0] * 8)
        n = int(rate_hz * seconds)
        start = time.monotonic()
        for k in range(n):
            msg.position[0] = float(k)
            pub.publish(msg)
            delay = start + (k + 1) / rate_hz - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        time.sleep(1.0)
    finally:
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=20)
        node.destroy_node()
        rclpy.shutdown()
    got = sum(c.count for c in scan(out).channels if c.topic == topic)
    print(f"record node at {rate_hz:.0f} Hz for {seconds:.0f} s: {got}/{n} messages recorded")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ros", action="store_true", help="also measure the installed record node")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bench_walk_replay(Path(tmp))
        bench_recorder(Path(tmp))
        bench_generation_flush(Path(tmp))
        if args.ros:
            bench_ros(Path(tmp))


if __name__ == "__main__":
    main()
