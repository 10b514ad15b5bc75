"""A folder of MCAP files as one rosbag2 bag (``metadata.yaml``, Jazzy version 9), read by an
independent reader (``rosbags`` with its Jazzy typestore); pure: no ROS graph."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml
from bag_check import read_bag, statistics_counts
from ppdw_evolve.mcap.bag import METADATA_FILE, bag_metadata, read_bag_metadata, write_bag_metadata
from ppdw_evolve.mcap.reader import scan
from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.schema import QosOffer
from ppdw_evolve.nodes import mcap_info
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Reader
from sensor_msgs.msg import JointState
from std_msgs.msg import String

pytestmark = pytest.mark.timeout(60)

T0 = 1_700_000_000_000_000_000
STR = "std_msgs/msg/String"
JS = "sensor_msgs/msg/JointState"
LATCHED = [QosOffer(durability="transient_local", depth=1)]


def write_file(folder: Path, index: int, n: int, t0: int) -> Path:
    """One numbered file of ``folder``: n strings, n joint states, one latched string. (The joint
    states fill every array: rclpy's serialize_message appends uninitialized padding after an
    empty float64 sequence at the end of a message, which rosbags refuses as a size mismatch.)"""
    with Recorder(folder / "run.mcap", start_index=index, chunk_size=400) as rec:
        rec.add_topic("/description", STR, LATCHED)
        rec.write("/description", STR, serialize_message(String(data=f"urdf {index}")), t0)
        for i in range(n):
            rec.write("/text", STR, serialize_message(String(data=f"{index}:{i}")), t0 + 10 * i)
            js = JointState(
                name=["a", "b"], position=[0.1 * i, -0.1 * i], velocity=[0.0, 0.0], effort=[1.0, 0.0]
            )
            rec.write("/joints", JS, serialize_message(js), t0 + 10 * i + 5)
    return rec.paths[-1]


def test_two_files_open_as_one_bag_with_every_count_from_the_statistics(tmp_path: Path) -> None:
    folder = tmp_path / "run"
    files = [write_file(folder, 0, 30, T0), write_file(folder, 1, 12, T0 + 10_000)]
    path = write_bag_metadata(folder)
    assert path == folder / METADATA_FILE and not list(folder.glob(".*.tmp"))
    decoded, count, listed = read_bag(folder)
    assert listed == ["run_0.mcap", "run_1.mcap"]
    assert decoded == statistics_counts(files) == {"/description": 2, "/text": 42, "/joints": 42}
    assert count == sum(decoded.values()) == 86
    meta = read_bag_metadata(folder)
    assert meta is not None and meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    assert meta["ros_distro"] == "jazzy" and meta["message_count"] == 86
    for row, f in zip(meta["files"], files, strict=True):  # per file: its own statistics
        info = scan(f)
        assert row["path"] == f.name and row["message_count"] == info.message_count
        assert row["starting_time"]["nanoseconds_since_epoch"] == info.start_ns
        assert row["duration"]["nanoseconds"] == info.end_ns - info.start_ns
    assert meta["starting_time"]["nanoseconds_since_epoch"] == T0
    assert meta["duration"]["nanoseconds"] == scan(files[1]).end_ns - T0
    topics = {t["topic_metadata"]["name"]: t for t in meta["topics_with_message_count"]}
    assert topics["/joints"]["topic_metadata"]["type"] == JS
    assert topics["/joints"]["topic_metadata"]["serialization_format"] == "cdr"
    assert topics["/joints"]["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    qos = topics["/description"]["topic_metadata"]["offered_qos_profiles"]
    assert qos[0]["durability"] == "transient_local" and qos[0]["depth"] == 1
    with Reader(folder) as reader:  # rosbags' rosbag2 reader: the bag's own numbers
        assert reader.message_count == 86 and reader.start_time == T0
        assert {c.topic: c.ext.offered_qos_profiles[0].durability.name for c in reader.connections} == {
            "/description": "TRANSIENT_LOCAL", "/text": "VOLATILE", "/joints": "VOLATILE"}  # fmt: skip


def test_rewritten_atomically_and_only_from_finished_files(tmp_path: Path) -> None:
    folder = tmp_path / "run"
    first = write_file(folder, 0, 5, T0)
    write_bag_metadata(folder)
    assert read_bag(folder)[2] == ["run_0.mcap"]
    rec = Recorder(folder / "run.mcap", start_index=1, chunk_size=100)  # open: no summary yet
    for i in range(10):
        rec.write("/text", STR, serialize_message(String(data=f"x{i}")), T0 + 1000 + i)
    rec.flush()
    with pytest.raises(ValueError, match="unfinished"):
        bag_metadata(folder)
    assert read_bag(folder)[2] == ["run_0.mcap"]  # the old one is still there, untouched
    write_bag_metadata(folder, [first])  # the finished files only: still one bag
    rec.close()
    write_bag_metadata(folder)
    decoded, count, listed = read_bag(folder)
    assert listed == ["run_0.mcap", "run_1.mcap"] and count == 21 and decoded["/text"] == 15
    other = tmp_path / "elsewhere.mcap"
    shutil.copy(first, other)
    with pytest.raises(ValueError, match="not in the bag folder"):
        bag_metadata(folder, [other])


def test_a_topic_with_two_types_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "run"
    write_file(folder, 0, 2, T0)
    with Recorder(folder / "run.mcap", start_index=1) as rec:
        rec.write("/text", JS, serialize_message(JointState(name=["a"])), T0 + 1000)
    with pytest.raises(ValueError, match="/text is sensor_msgs/msg/JointState"):
        bag_metadata(folder)


def test_mcap_info_repair_of_a_crashed_folder_writes_its_metadata(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    folder = tmp_path / "run"
    write_file(folder, 0, 8, T0)
    rec = Recorder(folder / "run.mcap", start_index=1, chunk_size=100)
    for i in range(20):
        rec.write("/text", STR, serialize_message(String(data=f"y{i}")), T0 + 1000 + i)
    rec.flush()
    crashed = tmp_path / "crashed.mcap"
    shutil.copy(rec.paths[-1], crashed)  # as a kill -9 leaves it: no summary
    rec.close()
    shutil.copy(crashed, folder / "run_1.mcap")
    assert not (folder / METADATA_FILE).exists()
    with pytest.raises(FileNotFoundError):  # no metadata.yaml: not a bag
        read_bag(folder)
    with pytest.raises(SystemExit) as exit_info:
        mcap_info.main(["--repair", str(folder)])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    assert f"wrote {folder / METADATA_FILE} (2 files)" in out
    decoded, count, listed = read_bag(folder)
    assert listed == ["run_0.mcap", "run_1.mcap"]
    assert decoded == statistics_counts([folder / "run_0.mcap", folder / "run_1.mcap"])
    assert decoded["/text"] == 28 and count == sum(decoded.values())
    text = (folder / METADATA_FILE).read_text()
    assert text.startswith("rosbag2_bagfile_information:\n  version: 9\n")
    assert yaml.safe_load(text)["rosbag2_bagfile_information"]["custom_data"] is None
    with pytest.raises(SystemExit) as exit_info:  # a single file: no metadata written for it
        mcap_info.main(["--repair", str(tmp_path / "crashed.mcap")])
    assert exit_info.value.code == 0 and "wrote" not in capsys.readouterr().out
