"""Repair of unfinished MCAP files (no footer, torn last chunk, half a generation), exclusive file
creation, run folders and ``mcap_info --repair`` (pure: no ROS graph)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from mcap.reader import make_reader
from ppdw_evolve.mcap.reader import RecordStream, is_finished, iter_raw_messages, part_paths, scan
from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.repair import REPAIR_METADATA, RUN_METADATA, TORN_METADATA, needs_repair, repair
from ppdw_evolve.nodes import mcap_info
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import String

pytestmark = pytest.mark.timeout(60)

T0 = 1_700_000_000_000_000_000
STR = "std_msgs/msg/String"
MARKER = "/evolve/progress"


def put(rec: Recorder, topic: str, text: str, i: int) -> None:
    rec.write(topic, STR, serialize_message(String(data=text)), T0 + i)


def unfinished_copy(rec: Recorder, dest: Path) -> Path:
    """The file as a kill -9 would leave it now (everything written to the OS, no summary)."""
    shutil.copy(rec.paths[-1], dest)
    return dest


def texts(path: Path, topic: str | None = None) -> list[str]:
    return [
        deserialize_message(m.data, String).data
        for m in iter_raw_messages(path, None if topic is None else [topic])
    ]


def test_no_footer_is_rewritten_complete_and_indexed(tmp_path: Path) -> None:
    rec = Recorder(tmp_path / "live.mcap", chunk_size=200)
    for i in range(50):
        put(rec, "/a", f"m{i}", i)
    rec.flush()
    crashed = unfinished_copy(rec, tmp_path / "crashed.mcap")
    rec.close()
    assert not is_finished(crashed) and needs_repair(crashed)
    result = repair(crashed)
    assert result is not None and (result.kept, result.dropped) == (50, 0)
    assert is_finished(crashed) and needs_repair(crashed) is None
    info = scan(crashed)
    assert info.indexed and info.message_count == 50 and {c.topic for c in info.channels} == {"/a"}
    assert texts(crashed) == [f"m{i}" for i in range(50)]
    with open(crashed, "rb") as fh:  # the mcap library's own indexed reader opens it
        reader = make_reader(fh)
        assert [m.log_time for _, _, m in reader.iter_messages()] == [T0 + i for i in range(50)]
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert meta[REPAIR_METADATA]["messages_kept"] == "50" and "rosbag2" in meta
    assert repair(crashed) is None  # nothing more to do
    assert not list(tmp_path.glob(".*.repair"))


def test_torn_last_chunk_keeps_every_complete_chunk(tmp_path: Path) -> None:
    path = tmp_path / "full.mcap"
    with Recorder(path, chunk_size=300) as rec:
        for i in range(200):
            put(rec, "/a", f"m{i}", i)
    data = path.read_bytes()
    torn = tmp_path / "torn.mcap"
    torn.write_bytes(data[: len(data) * 2 // 3])  # cut inside a chunk, no summary
    before = texts(torn)
    assert 50 < len(before) < 200
    result = repair(torn)
    assert result is not None and result.kept == len(before)
    assert scan(torn).indexed and texts(torn) == [f"m{i}" for i in range(len(before))]


def test_messages_after_the_last_marker_are_dropped(tmp_path: Path) -> None:
    meta = {RUN_METADATA: {"marker_topic": MARKER, "run_started_at": "t"}}
    rec = Recorder(tmp_path / "log.mcap", chunk_size=100, metadata=meta)
    for g in range(3):
        put(rec, "/evolve/results", f"r{g}", 3 * g)
        put(rec, MARKER, f"g{g}", 3 * g + 1)
        rec.flush()
    put(rec, "/evolve/results", "r3", 10)  # half of generation 3 on disk, no marker
    put(rec, "/replay/joint_states", "j3", 11)
    rec.flush()
    crashed = unfinished_copy(rec, tmp_path / "crashed.mcap")
    rec.close()
    result = repair(crashed)
    assert result is not None and (result.kept, result.dropped) == (6, 2)
    assert texts(crashed) == ["r0", "g0", "r1", "g1", "r2", "g2"]
    with open(crashed, "rb") as fh:
        kept = {m.name: m.metadata for m in make_reader(fh).iter_metadata()}
    assert kept[RUN_METADATA]["marker_topic"] == MARKER  # identity kept for the next resume


def test_no_marker_at_all_keeps_nothing_and_a_header_only_file_is_valid(tmp_path: Path) -> None:
    meta = {RUN_METADATA: {"marker_topic": MARKER}}
    rec = Recorder(tmp_path / "log.mcap", chunk_size=10_000, metadata=meta)
    header_only = unfinished_copy(rec, tmp_path / "empty.mcap")  # nothing flushed yet
    put(rec, "/evolve/results", "r0", 0)
    rec.flush()
    half = unfinished_copy(rec, tmp_path / "half.mcap")
    rec.close()
    for path in (header_only, half):
        result = repair(path)
        assert result is not None and result.kept == 0
        info = scan(path)
        assert info.indexed and info.message_count == 0


def test_a_finished_file_is_left_alone_unless_marked_torn(tmp_path: Path) -> None:
    path = tmp_path / "done.mcap"
    with Recorder(path, metadata={RUN_METADATA: {"marker_topic": MARKER}}) as rec:
        put(rec, MARKER, "g0", 0)
        put(rec, "/evolve/results", "r1", 1)
        rec.add_metadata("other", {"k": "v"})
    before = path.read_bytes()
    assert repair(path) is None and path.read_bytes() == before
    torn = tmp_path / "torn.mcap"
    with Recorder(torn, metadata={RUN_METADATA: {"marker_topic": MARKER}}) as rec:
        put(rec, MARKER, "g0", 0)
        put(rec, "/evolve/results", "r1", 1)
        rec.add_metadata(TORN_METADATA, {"seed": "0", "generation": "1"})
    assert needs_repair(torn) == "closed in the middle of a generation"
    result = repair(torn)
    assert result is not None and (result.kept, result.dropped) == (1, 1)
    assert needs_repair(torn) is None
    names = [r.name for r in RecordStream(torn) if type(r).__name__ == "Metadata"]
    assert TORN_METADATA not in names


def test_recorder_never_truncates_and_numbers_from_start_index(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    path.write_bytes(b"precious")
    with pytest.raises(FileExistsError):
        Recorder(path)
    assert path.read_bytes() == b"precious"
    with Recorder(tmp_path / "run" / "run.mcap", start_index=3) as rec:
        put(rec, "/a", "x", 0)
    assert [p.name for p in rec.paths] == ["run_3.mcap"]
    with pytest.raises(FileExistsError):
        Recorder(tmp_path / "run" / "run.mcap", start_index=3)


def test_a_folder_is_one_log_and_mcap_info_repairs_it(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    folder = tmp_path / "demo"
    for i in range(2):
        with Recorder(folder / "demo.mcap", start_index=i) as rec:
            put(rec, "/a", f"f{i}", i)
    rec = Recorder(folder / "demo.mcap", start_index=10, chunk_size=50)
    for i in range(5):
        put(rec, "/a", f"g{i}", 100 + i)
    rec.flush()
    shutil.copy(rec.paths[-1], tmp_path / "crashed.mcap")
    rec.close()
    shutil.copy(tmp_path / "crashed.mcap", folder / "demo_10.mcap")  # as the kill left it
    (folder / ".demo_3.mcap.repair").write_bytes(b"leftover")  # not a part: ignored
    assert [p.name for p in part_paths(folder)] == ["demo_0.mcap", "demo_1.mcap", "demo_10.mcap"]
    assert texts(folder) == ["f0", "f1"] + [f"g{i}" for i in range(5)]
    with pytest.raises(SystemExit) as exit_info:
        mcap_info.main([str(folder)])
    assert exit_info.value.code == 0
    assert "demo_10.mcap: NOT indexed" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_info:
        mcap_info.main(["--repair", str(folder)])
    out = capsys.readouterr().out
    assert exit_info.value.code == 0
    assert "repaired" in out and "5 messages kept" in out and "Index:             complete" in out
    assert all(scan(p).indexed for p in part_paths(folder))
