"""Make an unfinished MCAP file complete again: summary, indexes and footer, so readers open it fast.

A file whose writer was killed has no summary section, and maybe a torn last chunk. ``repair``
reads its complete records linearly (CRC-checked; the torn tail ends the data) and writes them
again: the same header, schemas, channels (with their metadata), metadata records and messages in
file order, then a closing ``rosbag2`` metadata record with the counts (as rosbag2 writes one on
close) and a ``ppdw_repair`` record saying what was done. The new file is written beside the old
one (hidden ``.<name>.repair``), fsynced, and renamed over it atomically: a crash during the
repair leaves the old file as it was.

Generation marker: a file whose ``ppdw_run`` metadata names a ``marker_topic`` (an evolve run's
log: ``/evolve/progress`` is written last for each generation) keeps the messages up to its last
marker only; the messages after it (a half-written generation) are dropped, so that the resumed
run records that generation again, once. A finished file is repaired only if it carries a
``ppdw_torn`` record (its writer was closed in the middle of a generation).

Pure module (no rclpy).
"""

from __future__ import annotations

import contextlib
import logging
import os
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.reader import SeekingReader
from mcap.records import Channel, Metadata, Schema
from mcap.records import Message as McapMessage
from mcap.writer import CompressionType, Writer

from ppdw_evolve.atomic_file import fsync_dir
from ppdw_evolve.mcap.reader import RecordStream, is_finished
from ppdw_evolve.mcap.schema import bag_metadata_yaml

_LOG = logging.getLogger(__name__)

RUN_METADATA = "ppdw_run"
"""Metadata record of an evolve run's log file: config_name, run_started_at, database, marker_topic."""
TORN_METADATA = "ppdw_torn"
"""Written when a log file is closed in the middle of a generation (its tail must be dropped)."""
REPAIR_METADATA = "ppdw_repair"
"""Added by :func:`repair`: reason, messages_kept, messages_dropped, tail, original_bytes."""
_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}


@dataclass(frozen=True)
class RepairResult:
    """What :func:`repair` did to one file."""

    path: Path
    reason: str
    kept: int
    dropped: int
    tail_error: str | None

    def line(self) -> str:
        """One line for logs and ``mcap_info --repair``."""
        tail = f"; stopped at {self.tail_error}" if self.tail_error not in (None, "EndOfFile") else ""
        return (
            f"repaired {self.path} ({self.reason}{tail}): {self.kept} messages kept, "
            f"{self.dropped} dropped after the last complete generation"
        )


def needs_repair(path: str | os.PathLike[str]) -> str | None:
    """Why the file must be repaired (unfinished, or closed mid-generation), or None."""
    p = Path(path)
    if not is_finished(p):
        return "unfinished: no summary section"
    with open(p, "rb") as fh, contextlib.suppress(Exception):
        if any(m.name == TORN_METADATA for m in SeekingReader(fh).iter_metadata()):
            return "closed in the middle of a generation"
    return None


def _scan(path: Path, marker_topic: str | None) -> tuple[int, int, str, str | None]:
    """(messages to keep, messages readable, compression, tail error) from one linear pass."""
    channels: dict[int, str] = {}
    last_by_channel: dict[int, int] = {}
    marker = marker_topic
    count = 0
    stream = RecordStream(path)
    for record in stream:
        if isinstance(record, Channel):
            channels[record.id] = record.topic
        elif isinstance(record, Metadata) and record.name == RUN_METADATA and marker is None:
            marker = record.metadata.get("marker_topic") or None
        elif isinstance(record, McapMessage):
            last_by_channel[record.channel_id] = count
            count += 1
    if stream.header is None:
        raise ValueError(f"{path} is not an MCAP file ({stream.error})")
    keep = count
    if marker is not None:
        marks = [n for cid, n in last_by_channel.items() if channels.get(cid) == marker]
        keep = max(marks) + 1 if marks else 0
    compression = next((c for c in ("zstd", "lz4") if c in stream.compression), "none")
    if not stream.compression:
        compression = "zstd"
    return keep, count, compression, stream.error


def repair(
    path: str | os.PathLike[str], marker_topic: str | None = None, chunk_size: int = 1024 * 1024
) -> RepairResult | None:
    """Rewrite ``path`` complete (see the module docstring); None if it needed nothing.

    ``marker_topic`` overrides the file's own ``ppdw_run`` marker. ValueError if not MCAP."""
    p = Path(path)
    reason = needs_repair(p)
    if reason is None:
        return None
    original_bytes = p.stat().st_size
    keep, count, compression, tail = _scan(p, marker_topic)
    tmp = p.with_name(f".{p.name}.repair")
    tmp.unlink(missing_ok=True)  # a leftover of a repair that was itself interrupted
    schema_ids: dict[int, int] = {0: 0}
    channel_ids: dict[int, int] = {}
    channels: dict[int, Channel] = {}
    schemas: dict[int, Schema] = {}
    counts: dict[int, int] = {}
    start = end = 0
    distro = ""
    written = 0
    with open(tmp, "xb") as out:
        writer = Writer(out, chunk_size=chunk_size, compression=_COMPRESSION[compression])
        stream = RecordStream(p)
        started = False
        for record in stream:
            if not started:
                header = stream.header
                writer.start(
                    profile=header.profile if header else "", library=header.library if header else ""
                )
                started = True
            if isinstance(record, Schema) and record.id not in schema_ids:
                schema_ids[record.id] = writer.register_schema(record.name, record.encoding, record.data)
                schemas[record.id] = record
            elif isinstance(record, Channel) and record.id not in channel_ids:
                channel_ids[record.id] = writer.register_channel(
                    record.topic, record.message_encoding, schema_ids.get(record.schema_id, 0),
                    dict(record.metadata),
                )  # fmt: skip
                channels[record.id] = record
            elif isinstance(record, Metadata) and record.name != TORN_METADATA:
                if record.name == "rosbag2":
                    with contextlib.suppress(yaml.YAMLError, AttributeError):
                        distro = str((yaml.safe_load(record.metadata.get("serialized_metadata", "")) or {})
                                     .get("ros_distro", ""))  # fmt: skip
                writer.add_metadata(record.name, dict(record.metadata))
            elif isinstance(record, McapMessage):
                if written >= keep:
                    break
                if record.channel_id not in channel_ids:
                    continue  # a message without its channel cannot be read back anyway
                writer.add_message(
                    channel_ids[record.channel_id], record.log_time, record.data, record.publish_time,
                    record.sequence,
                )  # fmt: skip
                counts[record.channel_id] = counts.get(record.channel_id, 0) + 1
                start = record.log_time if written == 0 else min(start, record.log_time)
                end = max(end, record.log_time)
                written += 1
        if not started:
            raise ValueError(f"{p} is not an MCAP file ({stream.error})")
        if distro:
            topics = [
                {"name": ch.topic, "type": schemas[ch.schema_id].name if ch.schema_id in schemas else "",
                 "qos_yaml": ch.metadata.get("offered_qos_profiles", ""),
                 "type_hash": ch.metadata.get("topic_type_hash", ""), "count": counts.get(cid, 0)}
                for cid, ch in channels.items()
            ]  # fmt: skip
            files = [{"path": p.name, "count": written, "start": start, "end": end}]
            writer.add_metadata("rosbag2", {"serialized_metadata": bag_metadata_yaml(files, topics, distro)})
        writer.add_metadata(
            REPAIR_METADATA,
            {"reason": reason, "messages_kept": str(written), "messages_dropped": str(count - written),
             "tail": tail or "", "original_bytes": str(original_bytes)},
        )  # fmt: skip
        writer.finish()
        out.flush()
        os.fsync(out.fileno())
    os.replace(tmp, p)
    fsync_dir(p.parent)
    result = RepairResult(p, reason, written, count - written, tail)
    _LOG.info("%s", result.line())
    return result


def repair_all(paths: list[Path], marker_topic: str | None = None) -> list[RepairResult]:
    """:func:`repair` every file that needs it; the results of those repaired."""
    return [r for p in paths if (r := repair(p, marker_topic)) is not None]
