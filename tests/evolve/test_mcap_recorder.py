"""Recorder file format, compression, splitting and crash recovery (pure: no ROS graph)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap.records import Message
from mcap_ros2.reader import read_ros2_messages
from ppdw_evolve.mcap.reader import RecordStream, iter_raw_messages, part_paths, scan
from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.schema import TRANSIENT_LOCAL_OFFER, parse_offered_qos_profiles, ros2msg_schema
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String

pytestmark = pytest.mark.timeout(60)

T0 = 1_700_000_000_000_000_000
JS = "sensor_msgs/msg/JointState"


def joint_state(i: int) -> JointState:
    msg = JointState(name=["hip", "knee"], position=[0.01 * i, -0.02 * i], velocity=[1.0, float(i)])
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(T0 + i * 10_000_000, 1_000_000_000)
    return msg


def write_run(path: Path, n: int, **options: object) -> list[JointState]:
    msgs = [joint_state(i) for i in range(n)]
    with Recorder(path, **options) as rec:  # type: ignore[arg-type]
        rec.add_topic("/robot_description", "std_msgs/msg/String", [TRANSIENT_LOCAL_OFFER])
        rec.write("/robot_description", "std_msgs/msg/String", serialize_message(String(data="<robot/>")), T0)
        for i, msg in enumerate(msgs):
            rec.write(
                "/joint_states", JS, serialize_message(msg), T0 + i * 10_000_000, T0 + i * 10_000_000 - 5
            )
    return msgs


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_file_is_rosbag2_style_and_messages_round_trip(tmp_path: Path, compression: str) -> None:
    path = tmp_path / "run.mcap"
    msgs = write_run(path, 300, compression=compression, chunk_size=4096)
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary is not None and summary.statistics.message_count == 301
        assert {c.compression for c in summary.chunk_indexes} == {
            "" if compression == "none" else compression
        }
        assert len(summary.chunk_indexes) > 1
        schemas = {s.name: s for s in summary.schemas.values()}
        assert schemas[JS].encoding == "ros2msg" and schemas[JS].data.decode() == ros2msg_schema(JS)
        channels = {c.topic: c for c in summary.channels.values()}
        assert all(c.message_encoding == "cdr" for c in channels.values())
        (offer,) = parse_offered_qos_profiles(channels["/robot_description"].metadata["offered_qos_profiles"])
        assert offer.durability == "transient_local"
        assert channels["/joint_states"].metadata["topic_type_hash"].startswith("RIHS01_")
        meta = [m for m in reader.iter_metadata() if m.name == "rosbag2"]
        assert len(meta) == 2  # on open and on close, as rosbag2 writes it
        final = yaml.safe_load(meta[-1].metadata["serialized_metadata"])
        assert final["ros_distro"] == "jazzy" and final["message_count"] == 301
        raw = [m for _, ch, m in reader.iter_messages(topics=["/joint_states"])]
    assert [deserialize_message(m.data, JointState) for m in raw] == msgs
    assert raw[3].publish_time == raw[3].log_time - 5
    decoded = [m.ros_msg for m in read_ros2_messages(str(path), topics=["/joint_states"])]
    assert [list(d.position) for d in decoded] == [list(m.position) for m in msgs]
    assert decoded[7].header.stamp.nanosec == msgs[7].header.stamp.nanosec


def test_split_by_size_gives_numbered_self_contained_files(tmp_path: Path) -> None:
    msgs = write_run(tmp_path / "run.mcap", 2000, chunk_size=2048, split_size_mb=0.01)
    parts = part_paths(tmp_path / "run.mcap")
    assert [p.name for p in parts] == [f"run_{i}.mcap" for i in range(len(parts))]
    assert len(parts) >= 3 and not (tmp_path / "run.mcap").exists()
    got: list[JointState] = []
    for part in parts:
        info = scan(part)
        assert info.indexed and info.size_bytes < 0.01 * 2**20 + 12_000  # limit + one chunk + summary
        counts = {c.topic: c.count for c in info.channels}
        assert counts["/robot_description"] == 1  # latched topic repeated at the start of each part
        with open(part, "rb") as fh:
            got += [
                deserialize_message(m.data, JointState)
                for _, _, m in make_reader(fh).iter_messages(topics=["/joint_states"])
            ]
    assert got == msgs


def test_split_by_duration(tmp_path: Path) -> None:
    write_run(tmp_path / "run.mcap", 1000, split_duration_s=3.0)  # 10 s of messages at 100 Hz
    parts = part_paths(tmp_path / "run.mcap")
    assert len(parts) == 4
    for part in parts:
        info = scan(part)
        assert info.end_ns - info.start_ns < 3.0e9
    assert sum(m.topic == "/joint_states" for m in iter_raw_messages(tmp_path / "run.mcap")) == 1000


CHILD = textwrap.dedent(
    """
    import os, signal, sys
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    from ppdw_evolve.mcap.recorder import Recorder
    rec = Recorder(sys.argv[1], chunk_size=1500)
    for i in range(int(sys.argv[2])):
        rec.write("/joint_states", "sensor_msgs/msg/JointState",
                  serialize_message(JointState(name=["a"], position=[float(i)])), 1_000_000 + i)
    os.kill(os.getpid(), signal.SIGKILL)
    """
)


def test_kill_9_leaves_every_complete_chunk_readable(tmp_path: Path) -> None:
    path = tmp_path / "killed.mcap"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.run([sys.executable, "-c", CHILD, str(path), "500"], env=env, timeout=30)
    assert proc.returncode == -signal.SIGKILL
    with open(path, "rb") as fh, pytest.raises(Exception):  # noqa: B017 - no footer: indexed reading fails
        list(make_reader(fh).iter_messages())
    stream = RecordStream(path)
    positions = [
        deserialize_message(m.data, JointState).position[0] for m in stream if isinstance(m, Message)
    ]
    per_chunk = 1500 // 60 + 2  # a JointState here is ~60 bytes of chunk data with its record header
    assert stream.chunk_count >= 10
    assert positions == [float(i) for i in range(len(positions))]
    assert 500 - per_chunk <= len(positions) < 500  # only the open chunk is lost
    info = scan(path)
    assert not info.indexed and info.message_count == len(positions) and "not finished" in (info.error or "")


def test_truncated_anywhere_reads_a_prefix_and_never_raises(tmp_path: Path) -> None:
    path = tmp_path / "full.mcap"
    msgs = write_run(path, 400, chunk_size=1024)
    data = path.read_bytes()
    cut_path = tmp_path / "cut.mcap"
    previous = -1
    for cut in range(16, len(data), max(1, len(data) // 97)):
        cut_path.write_bytes(data[:cut])
        got = [
            deserialize_message(m.data, JointState) for m in iter_raw_messages(cut_path, ["/joint_states"])
        ]
        assert got == msgs[: len(got)]
        assert len(got) >= previous  # more bytes never give fewer messages
        previous = len(got)
    assert previous > 350
