"""Read rosbag2-style MCAP files, including unfinished ones (recorder killed, no summary).

A recording is one file, its numbered split parts, or a folder of them (an evolve run's log,
``<record_dir>/<name>/<name>_<N>.mcap``): readers take any of these as one log.
Finished files are read through their index (log-time order). A file without a usable summary is
read linearly with ``mcap.stream_reader.StreamReader`` (CRCs checked): every complete chunk is
returned, the truncated tail is reported in ``RecordStream.error`` instead of raised.
"""

from __future__ import annotations

import logging
import os
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.reader import SeekingReader
from mcap.records import Channel, Chunk, Footer, Header, Metadata, Schema
from mcap.records import Message as McapMessage
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap_ros2.decoder import DecoderFactory

_LOG = logging.getLogger(__name__)


_NUMBERED = re.compile(r"^(.*)_(\d+)\.mcap$")


def _part_key(path: Path) -> tuple[str, int, str]:
    m = _NUMBERED.match(path.name)
    return (m.group(1), int(m.group(2)), "") if m else (path.stem, -1, path.name)


def part_paths(path: str | os.PathLike[str]) -> list[Path]:
    """The files of one recording, in order: ``run.mcap`` itself; or its split parts ``run_0.mcap``,
    ``run_1.mcap``...; or, for a folder (an evolve run's log), every ``.mcap`` file in it, numbered
    parts by number."""
    p = Path(path)
    if p.is_file():
        return [p]
    if p.is_dir():
        files = sorted((c for c in p.iterdir() if c.suffix == ".mcap" and c.is_file()), key=_part_key)
        if not files:
            raise FileNotFoundError(f"no MCAP file in folder {p}")
        return files
    pattern = re.compile(rf"^{re.escape(p.stem)}_(\d+){re.escape(p.suffix or '.mcap')}$")
    parts = sorted((int(m.group(1)), c) for c in p.parent.glob(f"{p.stem}_*") if (m := pattern.match(c.name)))
    if not parts:
        raise FileNotFoundError(f"no MCAP file {p} (nor split parts {p.stem}_N{p.suffix or '.mcap'})")
    return [c for _, c in parts]


class RecordStream:
    """Records of one file in file order; stops quietly at a truncated or corrupt tail.

    Chunks are opened here (CRC checked) and counted; ``error`` says why reading stopped early.
    """

    def __init__(self, path: str | os.PathLike[str], validate_crcs: bool = True) -> None:
        self.path = Path(path)
        self.validate_crcs = validate_crcs
        self.error: str | None = None
        self.footer_seen = False
        self.header: Header | None = None
        self.chunk_count = 0
        self.compression: set[str] = set()

    def __iter__(self) -> Iterator[Any]:
        with open(self.path, "rb") as fh:
            records = StreamReader(fh, emit_chunks=True, validate_crcs=self.validate_crcs).records
            while True:
                try:
                    record = next(records)
                    inner = breakup_chunk(record, self.validate_crcs) if isinstance(record, Chunk) else None
                except StopIteration:
                    return
                except Exception as exc:  # noqa: BLE001 - any failure at the tail ends the data
                    self.error = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
                    return
                if inner is not None:
                    self.chunk_count += 1
                    self.compression.add(record.compression or "none")
                    yield from inner
                    continue
                if isinstance(record, Header):
                    self.header = record
                elif isinstance(record, Footer):
                    self.footer_seen = True
                yield record


@dataclass(frozen=True)
class RawMessage:
    """One recorded message: CDR bytes and its channel; times in ns since the epoch."""

    topic: str
    type_name: str
    data: bytes
    log_time_ns: int
    publish_time_ns: int
    channel_metadata: dict[str, str]
    message_encoding: str = "cdr"
    schema: Schema | None = None


@dataclass
class ChannelStats:
    """One topic of a file."""

    topic: str
    type_name: str
    message_encoding: str
    metadata: dict[str, str]
    count: int = 0


@dataclass
class FileInfo:
    """What ``mcap_info`` prints for one file; times in ns since the epoch."""

    path: Path
    size_bytes: int
    profile: str = ""
    library: str = ""
    channels: list[ChannelStats] = field(default_factory=list)
    message_count: int = 0
    start_ns: int = 0
    end_ns: int = 0
    chunk_count: int = 0
    compression: set[str] = field(default_factory=set)
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    indexed: bool = False
    error: str | None = None

    @property
    def ros_distro(self) -> str:
        """Distro from the ``rosbag2`` metadata record (serialized_metadata or ROS_DISTRO key)."""
        record = self.metadata.get("rosbag2", {})
        if "ROS_DISTRO" in record:
            return record["ROS_DISTRO"]
        try:
            meta = yaml.safe_load(record.get("serialized_metadata", "")) or {}
            return str(meta.get("ros_distro", ""))
        except yaml.YAMLError:
            return ""


def _summary(path: Path) -> Any:
    """The file's summary, or None when it is missing or unreadable (unfinished file)."""
    try:
        with open(path, "rb") as fh:
            summary = SeekingReader(fh).get_summary()
    except Exception:  # noqa: BLE001 - an unfinished file has no valid footer
        return None
    if summary is None or summary.statistics is None:
        return None
    return summary


def is_finished(path: str | os.PathLike[str]) -> bool:
    """True if the file has a readable summary section (its writer finished it)."""
    return _summary(Path(path)) is not None


def scan(path: str | os.PathLike[str]) -> FileInfo:
    """Topics, counts, time range, metadata of one file; falls back to a linear scan if unindexed.

    ValueError if the file is not MCAP at all."""
    p = Path(path)
    info = FileInfo(path=p, size_bytes=p.stat().st_size)
    summary = _summary(p)
    if summary is not None:
        with open(p, "rb") as fh:
            reader = SeekingReader(fh)
            header = reader.get_header()
            info.profile, info.library = header.profile, header.library
            info.metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        stats = summary.statistics
        info.indexed = True
        info.message_count = stats.message_count
        info.start_ns, info.end_ns = stats.message_start_time, stats.message_end_time
        info.chunk_count = stats.chunk_count
        info.compression = {c.compression or "none" for c in summary.chunk_indexes}
        for cid, ch in sorted(summary.channels.items()):
            schema = summary.schemas.get(ch.schema_id)
            info.channels.append(
                ChannelStats(
                    ch.topic,
                    schema.name if schema else "",
                    ch.message_encoding,
                    dict(ch.metadata),
                    stats.channel_message_counts.get(cid, 0),
                )
            )
        return info
    schemas: dict[int, Schema] = {}
    channels: dict[int, ChannelStats] = {}
    stream = RecordStream(p)
    for record in stream:
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel) and record.id not in channels:
            schema = schemas.get(record.schema_id)
            channels[record.id] = ChannelStats(
                record.topic, schema.name if schema else "", record.message_encoding, dict(record.metadata)
            )
        elif isinstance(record, McapMessage):
            ch = channels.get(record.channel_id)
            if ch is not None:
                ch.count += 1
            info.start_ns = (
                record.log_time if info.message_count == 0 else min(info.start_ns, record.log_time)
            )
            info.end_ns = max(info.end_ns, record.log_time)
            info.message_count += 1
        elif isinstance(record, Metadata):
            info.metadata[record.name] = dict(record.metadata)
    if stream.header is None:
        raise ValueError(f"{p} is not an MCAP file ({stream.error})")
    info.channels = [channels[k] for k in sorted(channels)]
    info.chunk_count, info.compression = stream.chunk_count, stream.compression
    info.profile, info.library = stream.header.profile, stream.header.library
    if not stream.footer_seen:
        tail = "" if stream.error in (None, "EndOfFile") else f", tail unreadable ({stream.error})"
        info.error = f"no summary section (recording was not finished){tail}"
    elif stream.error:
        info.error = stream.error
    return info


def iter_raw_messages(
    path: str | os.PathLike[str], topics: Iterable[str] | None = None
) -> Iterator[RawMessage]:
    """Messages of every part of a recording: log-time order if indexed, else file order."""
    wanted = set(topics) if topics is not None else None
    for part in part_paths(path):
        if _summary(part) is not None:
            with open(part, "rb") as fh:
                for schema, channel, message in SeekingReader(fh, validate_crcs=True).iter_messages(
                    topics=sorted(wanted) if wanted is not None else None, log_time_order=True
                ):
                    yield _raw(schema, channel, message)
            continue
        _LOG.warning("%s has no summary (unfinished recording): reading complete chunks in file order", part)
        schemas: dict[int, Schema] = {}
        channels: dict[int, Channel] = {}
        stream = RecordStream(part)
        for record in stream:
            if isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, McapMessage):
                channel = channels.get(record.channel_id)
                if channel is None or (wanted is not None and channel.topic not in wanted):
                    continue
                yield _raw(schemas.get(channel.schema_id), channel, record)
        if stream.error:
            _LOG.warning("%s: stopped at %s", part, stream.error)


def _raw(schema: Schema | None, channel: Channel, message: McapMessage) -> RawMessage:
    return RawMessage(
        topic=channel.topic,
        type_name=schema.name if schema else "",
        data=bytes(message.data),
        log_time_ns=message.log_time,
        publish_time_ns=message.publish_time,
        channel_metadata=dict(channel.metadata),
        message_encoding=channel.message_encoding,
        schema=schema,
    )


def iter_decoded(
    path: str | os.PathLike[str], topics: Iterable[str] | None = None
) -> Iterator[tuple[RawMessage, Any]]:
    """``(raw, decoded)`` pairs; decoding by ``mcap_ros2`` from the file's own ``ros2msg`` schemas."""
    for part in part_paths(path):
        factory = DecoderFactory()  # per file: schema ids are only unique within one file
        for raw in iter_raw_messages(part, topics):
            decoder = factory.decoder_for(raw.message_encoding, raw.schema)
            yield raw, decoder(raw.data) if decoder is not None else None
