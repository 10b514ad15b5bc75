"""Write already-serialized (CDR) ROS 2 messages into rosbag2-compatible MCAP files.

Pure module (no rclpy). Files have profile ``ros2``, schema encoding ``ros2msg`` (full
definition as rosbag2 writes it), message encoding ``cdr``, channel metadata
``offered_qos_profiles`` and ``topic_type_hash``, and a ``rosbag2`` metadata record whose
``serialized_metadata`` YAML carries ``ros_distro`` (written when a file opens and again when it
closes, as rosbag2 does). Chunks go straight to the OS (no user-space buffer), so after a
``kill -9`` every completed chunk is in the file (mcap.sink); ``mcap.reader`` reads such files and
``mcap.repair`` makes them complete again. Files are created exclusively: an existing file is
never truncated (FileExistsError).
"""

from __future__ import annotations

import logging
import os
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.writer import CompressionType, Writer

from ppdw_evolve.mcap.schema import (
    QosOffer,
    bag_metadata_yaml,
    canonical_type_name,
    offered_qos_profiles_yaml,
    parse_offered_qos_profiles,
    ros2msg_schema,
    type_description_hash,
)
from ppdw_evolve.mcap.sink import UnbufferedFile

_LOG = logging.getLogger(__name__)

LIBRARY = "ppdw_evolve.recorder (python mcap)"
COMPRESSIONS = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
DEFAULT_ROS_DISTRO = "jazzy"  # the rclpy wheels here are Jazzy; ROS_DISTRO is unset in the venv


@dataclass
class _Topic:
    name: str
    type_name: str
    qos_yaml: str
    type_hash: str
    transient_local: bool
    count: int = 0
    last: tuple[bytes, int, int] | None = None  # last message (data, log ns, publish ns)


def part_path(output: Path, index: int | None) -> Path:
    """``logs/run.mcap`` -> itself (no splitting) or ``logs/run_<index>.mcap``."""
    return output if index is None else output.with_name(f"{output.stem}_{index}{output.suffix}")


class Recorder:
    """MCAP writer for serialized ROS 2 messages, with optional splitting into numbered files.

    ``output``: ``.mcap`` path; without splitting it is the file written, with splitting the files
    are ``<stem>_0.mcap``, ``<stem>_1.mcap``... ``chunk_size`` in bytes (uncompressed);
    ``split_size_mb`` (MiB of chunks and indexes written to the file; checked at chunk boundaries,
    the summary comes on top) and ``split_duration_s`` (log time) start a new file when exceeded;
    0 disables. With ``repeat_transient_local`` a new split file starts with the last message of
    every transient-local topic (e.g. ``robot_description``). ``start_index`` numbers the files
    from that index even without splitting (``<stem>_<start_index>.mcap``, then the next ones): a
    run folder continued by a resumed process. ``metadata`` records are written at the start of
    every file (after the ``rosbag2`` one). Files are created exclusively: a name that exists
    raises FileExistsError, nothing is overwritten. Thread-safe.
    """

    def __init__(
        self,
        output: str | os.PathLike[str],
        *,
        compression: str = "zstd",
        chunk_size: int = 1024 * 1024,
        split_size_mb: float = 0.0,
        split_duration_s: float = 0.0,
        ros_distro: str | None = None,
        repeat_transient_local: bool = True,
        start_index: int | None = None,
        metadata: dict[str, dict[str, str]] | None = None,
    ) -> None:
        if compression not in COMPRESSIONS:
            raise ValueError(f"compression must be one of {sorted(COMPRESSIONS)}, got {compression!r}")
        if chunk_size < 1:
            raise ValueError(f"chunk_size must be >= 1 byte, got {chunk_size}")
        if split_size_mb < 0 or split_duration_s < 0:
            raise ValueError("split_size_mb and split_duration_s must be >= 0")
        path = Path(output)
        self._output = path if path.suffix == ".mcap" else path.with_name(path.name + ".mcap")
        self._compression = compression
        self._chunk_size = int(chunk_size)
        self._split_bytes = int(split_size_mb * 1024 * 1024)
        self._split_ns = int(split_duration_s * 1e9)
        self._splitting = self._split_bytes > 0 or self._split_ns > 0
        if start_index is not None and start_index < 0:
            raise ValueError(f"start_index must be >= 0, got {start_index}")
        self._numbered = self._splitting or start_index is not None
        self._start_index = start_index or 0
        self._metadata = {k: dict(v) for k, v in (metadata or {}).items()}
        self._distro = ros_distro or os.environ.get("ROS_DISTRO") or DEFAULT_ROS_DISTRO
        self._repeat_transient_local = repeat_transient_local
        self._lock = threading.RLock()
        self._topics: dict[str, _Topic] = {}
        self._paths: list[Path] = []
        self._file_stats: list[dict[str, int]] = []
        self._sink: UnbufferedFile | None = None
        self._writer: Writer | None = None
        self._schema_ids: dict[str, int] = {}
        self._channel_ids: dict[str, int] = {}
        self._file_start_ns: int | None = None
        self._file_base = 0
        self._closed = False
        self._output.parent.mkdir(parents=True, exist_ok=True)
        self._open_next()

    # -- public API -------------------------------------------------------------------------
    @property
    def paths(self) -> list[Path]:
        """Files written so far (the last one is open until ``close``)."""
        return list(self._paths)

    @property
    def message_count(self) -> int:
        """Messages written over all files."""
        return sum(t.count for t in self._topics.values())

    def add_topic(
        self,
        topic: str,
        type_name: str,
        offered_qos: Sequence[QosOffer] | str | None = None,
        type_hash: str | None = None,
    ) -> None:
        """Declare a topic; ``offered_qos`` is a list of offers or rosbag2's YAML string."""
        canonical = canonical_type_name(type_name)
        with self._lock:
            known = self._topics.get(topic)
            if known is not None:
                if known.type_name != canonical:
                    raise ValueError(f"topic {topic} already recorded as {known.type_name}, not {canonical}")
                return
            if offered_qos is None:
                offers = [QosOffer()]
                qos_yaml = offered_qos_profiles_yaml(offers)
            elif isinstance(offered_qos, str):
                qos_yaml = offered_qos
                offers = parse_offered_qos_profiles(qos_yaml)
            else:
                offers = list(offered_qos)
                qos_yaml = offered_qos_profiles_yaml(offers)
            ros2msg_schema(canonical)  # fail early (LookupError) on a type without definition
            info = _Topic(
                name=topic,
                type_name=canonical,
                qos_yaml=qos_yaml,
                type_hash=type_description_hash(canonical) if type_hash is None else type_hash,
                transient_local=bool(offers) and all(o.durability == "transient_local" for o in offers),
            )
            self._topics[topic] = info
            self._register(info)

    def write(
        self,
        topic: str,
        type_name: str,
        cdr_bytes: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
    ) -> None:
        """Append one CDR message; times in ns since the Unix epoch (publish defaults to log)."""
        publish = log_time_ns if publish_time_ns is None else publish_time_ns
        with self._lock:
            if self._closed:
                raise RuntimeError("recorder is closed")
            if topic not in self._topics:
                self.add_topic(topic, type_name)
            info = self._topics[topic]
            if type_name != info.type_name and canonical_type_name(type_name) != info.type_name:
                raise ValueError(f"topic {topic} is recorded as {info.type_name}, not {type_name}")
            self._maybe_split(log_time_ns, topic)
            self._add(info, bytes(cdr_bytes), int(log_time_ns), int(publish))
            info.count += 1
            if info.transient_local:
                info.last = (bytes(cdr_bytes), int(log_time_ns), int(publish))

    def flush(self, fsync: bool = False) -> None:
        """Finish the open chunk so everything written so far survives a crash of this process
        (``fsync``: also wait until it is on the disk, so it survives a power loss)."""
        with self._lock:
            if self._writer is not None:
                self._writer.flush()
                if fsync and self._sink is not None:
                    self._sink.fsync()

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Write one metadata record into the current file now."""
        with self._lock:
            if self._writer is None:
                raise RuntimeError("recorder is closed")
            self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def close(self) -> None:
        """Finish the current file (summary, indexes, footer). Idempotent."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._finish_current()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # -- internals --------------------------------------------------------------------------
    def _open_next(self) -> None:
        index = self._start_index + len(self._paths) if self._numbered else None
        path = part_path(self._output, index)
        self._sink = UnbufferedFile(path)
        self._writer = Writer(
            self._sink,  # type: ignore[arg-type]
            chunk_size=self._chunk_size,
            compression=COMPRESSIONS[self._compression],
        )
        self._writer.start(profile="ros2", library=LIBRARY)
        self._paths.append(path)
        self._file_stats.append({"count": 0, "start": 0, "end": 0})
        self._schema_ids = {}
        self._channel_ids = {}
        self._file_start_ns = None
        self._write_bag_metadata()
        for name, data in self._metadata.items():
            self._writer.add_metadata(name, data)
        self._file_base = self._sink.tell()  # header + metadata: not counted against split_size_mb
        for info in self._topics.values():
            self._register(info)
        _LOG.info("recording to %s", path)

    def _register(self, info: _Topic) -> None:
        assert self._writer is not None
        schema_id = self._schema_ids.get(info.type_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                name=info.type_name, encoding="ros2msg", data=ros2msg_schema(info.type_name).encode()
            )
            self._schema_ids[info.type_name] = schema_id
        self._channel_ids[info.name] = self._writer.register_channel(
            topic=info.name,
            message_encoding="cdr",
            schema_id=schema_id,
            metadata={"offered_qos_profiles": info.qos_yaml, "topic_type_hash": info.type_hash},
        )

    def _add(self, info: _Topic, data: bytes, log_ns: int, pub_ns: int) -> None:
        assert self._writer is not None
        self._writer.add_message(
            channel_id=self._channel_ids[info.name], log_time=log_ns, data=data, publish_time=pub_ns
        )
        stats = self._file_stats[-1]
        stats["start"] = log_ns if stats["count"] == 0 else min(stats["start"], log_ns)
        stats["end"] = max(stats["end"], log_ns)
        stats["count"] += 1
        if self._file_start_ns is None:
            self._file_start_ns = log_ns

    def _maybe_split(self, log_time_ns: int, writing: str) -> None:
        if not self._splitting or self._file_stats[-1]["count"] == 0 or self._sink is None:
            return
        too_big = self._split_bytes > 0 and self._sink.tell() - self._file_base >= self._split_bytes
        too_long = (
            self._split_ns > 0
            and self._file_start_ns is not None
            and log_time_ns - self._file_start_ns >= self._split_ns
        )
        if not (too_big or too_long):
            return
        self._finish_current()
        self._open_next()
        if self._repeat_transient_local:
            for info in self._topics.values():
                if info.last is not None and info.name != writing:
                    data, _, pub_ns = info.last
                    self._add(info, data, log_time_ns, pub_ns)

    def _finish_current(self) -> None:
        if self._writer is None or self._sink is None:
            return
        self._write_bag_metadata()
        self._writer.finish()
        self._sink.close()
        self._writer = None
        self._sink = None

    def _write_bag_metadata(self) -> None:
        assert self._writer is not None
        self._writer.add_metadata("rosbag2", {"serialized_metadata": self._bag_metadata_yaml()})

    def _bag_metadata_yaml(self) -> str:
        files = [{"path": p.name, **st} for p, st in zip(self._paths, self._file_stats, strict=True)]
        topics = [
            {
                "name": t.name,
                "type": t.type_name,
                "qos_yaml": t.qos_yaml,
                "type_hash": t.type_hash,
                "count": t.count,
            }
            for t in self._topics.values()
        ]
        return bag_metadata_yaml(files, topics, self._distro)
