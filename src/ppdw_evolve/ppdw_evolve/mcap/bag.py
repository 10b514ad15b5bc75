"""A folder of MCAP files as one rosbag2 bag: its ``metadata.yaml``.

rosbag2 (``ros2 bag info/play``) and the ``rosbags`` reader open a folder as a bag only through
its ``metadata.yaml`` (``rosbag2_bagfile_information``, version 9 for Jazzy: storage ``mcap``,
the files in order with their start, duration and message count, every topic with its type,
``cdr``, offered QoS profiles, type hash and message count). rosbag2 writes it when a bag closes
and ``ros2 bag reindex`` rebuilds it; here :func:`bag_metadata` builds it from the files' own
summaries (statistics, channels, schemas) and :func:`write_bag_metadata` writes it atomically
(a hidden temporary file, fsynced, renamed over the old one).

Pure module (no rclpy). Unfinished files (no summary) are refused: repair them first
(:mod:`ppdw_evolve.mcap.repair`).
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any

import yaml

from ppdw_evolve.atomic_file import write_text_atomic
from ppdw_evolve.mcap.reader import part_paths, scan
from ppdw_evolve.mcap.recorder import DEFAULT_ROS_DISTRO
from ppdw_evolve.mcap.schema import bag_metadata_dict

_LOG = logging.getLogger(__name__)

METADATA_FILE = "metadata.yaml"
ROOT_KEY = "rosbag2_bagfile_information"


def bag_metadata(folder: str | os.PathLike[str], files: list[Path] | None = None) -> dict[str, Any]:
    """The ``metadata.yaml`` document of ``folder`` holding ``files`` (default: its ``.mcap`` files,
    numbered ones by number), from each file's summary. ValueError if a file is unfinished, not
    in ``folder``, or records a topic with another type than an earlier file."""
    root = Path(folder)
    paths = part_paths(root) if files is None else [Path(f) for f in files]
    file_rows: list[dict[str, Any]] = []
    topics: dict[str, dict[str, Any]] = {}
    distro = ""
    for path in paths:
        if path.parent.resolve() != root.resolve():
            raise ValueError(f"{path} is not in the bag folder {root}")
        info = scan(path)
        if not info.indexed:
            raise ValueError(
                f"{path} is unfinished (no summary): repair it first (mcap_info --repair {root})"
            )
        distro = distro or info.ros_distro
        file_rows.append({"path": path.name, "count": info.message_count, "start": info.start_ns,
                          "end": info.end_ns})  # fmt: skip
        for ch in info.channels:
            known = topics.get(ch.topic)
            if known is None:
                topics[ch.topic] = {
                    "name": ch.topic,
                    "type": ch.type_name,
                    "qos_yaml": ch.metadata.get("offered_qos_profiles", ""),
                    "type_hash": ch.metadata.get("topic_type_hash", ""),
                    "count": ch.count,
                }
                continue
            if known["type"] != ch.type_name:
                raise ValueError(
                    f"{path}: topic {ch.topic} is {ch.type_name}, an earlier file has {known['type']}"
                )
            if known["qos_yaml"] != ch.metadata.get("offered_qos_profiles", ""):
                _LOG.warning("%s: topic %s offers other QoS than in an earlier file; metadata keeps the first",
                             path, ch.topic)  # fmt: skip
            known["count"] += ch.count
    inner = bag_metadata_dict(file_rows, list(topics.values()), distro or DEFAULT_ROS_DISTRO)
    return {ROOT_KEY: inner}


def metadata_text(document: dict[str, Any]) -> str:
    """The YAML text of a :func:`bag_metadata` document (keys in rosbag2's order)."""
    return yaml.safe_dump(document, sort_keys=False, default_flow_style=False)


def write_bag_metadata(folder: str | os.PathLike[str], files: list[Path] | None = None) -> Path:
    """Write ``folder/metadata.yaml`` for ``files`` (see :func:`bag_metadata`) atomically; its path."""
    root = Path(folder)
    text = metadata_text(bag_metadata(root, files))
    return write_text_atomic(root / METADATA_FILE, text)


def read_bag_metadata(folder: str | os.PathLike[str]) -> dict[str, Any] | None:
    """The folder's ``metadata.yaml`` inner mapping, or None if it has none (or it is unreadable)."""
    path = Path(folder) / METADATA_FILE
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None
    inner = doc.get(ROOT_KEY) if isinstance(doc, dict) else None
    return inner if isinstance(inner, dict) else None
