"""ROS 2 message definitions and QoS text in the form rosbag2 writes them into MCAP files.

Pure module (no rclpy). ``ros2msg_schema`` reproduces rosbag2's
``LocalMessageDefinitionSource::get_full_text`` for ``.msg`` definitions: the type's own
``.msg`` text, then each dependency (depth first, dependencies of one definition in sorted
order, each type once), every dependency preceded by ``"\\n"``, a line of 80 ``=`` and a line
``MSG: pkg/Type`` (the name as it is written in the field declaration).
"""

from __future__ import annotations

import functools
import json
import logging
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

_LOG = logging.getLogger(__name__)

SEPARATOR = "=" * 80
MAX_RECURSION_DEPTH = 50  # rosbag2's ROSBAG2_CPP_LOCAL_MESSAGE_DEFINITION_SOURCE_MAX_RECURSION_DEPTH

PRIMITIVE_TYPES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
    }
)

# Same pattern rosbag2 uses to find field types in a .msg text ("foo_msgs/Bar" in "foo_msgs/Bar[] bar").
_FIELD_TYPE_RE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_ROS_NAME = r"[a-zA-Z][a-zA-Z0-9_]*"
_NAME_RE = re.compile(rf"^({_ROS_NAME})/(?:({_ROS_NAME})/)?({_ROS_NAME})$")

# Definitions of types whose packages are not installed here (tf2_msgs is not on PyPI).
# Text identical to the package's .msg file.
HAND_WRITTEN_DEFINITIONS: dict[str, str] = {
    "tf2_msgs/msg/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
}

# rmw's RMW_DURATION_INFINITE, as DDS reports unset deadline/lifespan/lease durations.
DURATION_INFINITE_NS = 9_223_372_036_854_775_807


def split_type_name(type_name: str) -> tuple[str, str, str]:
    """``"pkg/Type"`` or ``"pkg/msg/Type"`` -> ``(pkg, "msg", Type)``; ValueError otherwise."""
    match = _NAME_RE.match(type_name.strip())
    if match is None:
        raise ValueError(f"not a ROS 2 type name: {type_name!r} (expected pkg/msg/Type)")
    pkg, namespace, name = match.groups()
    return pkg, namespace or "msg", name


def canonical_type_name(type_name: str) -> str:
    """``"sensor_msgs/JointState"`` -> ``"sensor_msgs/msg/JointState"``."""
    pkg, namespace, name = split_type_name(type_name)
    return f"{pkg}/{namespace}/{name}"


def share_dirs() -> list[Path]:
    """Directories searched for ``<pkg>/msg/<Type>.msg``: AMENT_PREFIX_PATH, then this Python's prefix."""
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    dirs: list[Path] = []
    for prefix in prefixes:
        share = Path(prefix) / "share"
        if share not in dirs:
            dirs.append(share)
    return dirs


def _interface_file(type_name: str, extension: str) -> Path | None:
    pkg, namespace, name = split_type_name(type_name)
    for share in share_dirs():
        path = share / pkg / namespace / f"{name}{extension}"
        if path.is_file():
            return path
    return None


def message_definition_text(type_name: str) -> str:
    """The ``.msg`` text of one type (hand-written or installed); LookupError if not found."""
    canonical = canonical_type_name(type_name)
    if canonical in HAND_WRITTEN_DEFINITIONS:
        return HAND_WRITTEN_DEFINITIONS[canonical]
    path = _interface_file(canonical, ".msg")
    if path is None:
        raise LookupError(f"no .msg definition for {canonical} under {[str(d) for d in share_dirs()]}")
    with open(path, encoding="utf-8", newline="") as fh:
        return fh.read()


def msg_dependencies(text: str, package: str) -> list[str]:
    """Non-primitive field types of a .msg text, qualified with ``package`` if bare, sorted."""
    deps: set[str] = set()
    for match in _FIELD_TYPE_RE.finditer(text):
        field_type = match.group(1)
        if field_type in PRIMITIVE_TYPES:
            continue
        deps.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(deps)


@functools.lru_cache(maxsize=256)
def ros2msg_schema(type_name: str) -> str:
    """The complete ``ros2msg`` definition of ``type_name`` exactly as rosbag2 writes it."""
    seen: set[str] = set()

    def append_recursive(name: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f"reached max recursion depth resolving definition of {type_name}")
        text = message_definition_text(name)
        result = text
        for dep in msg_dependencies(text, split_type_name(name)[0]):
            if dep not in seen:
                seen.add(dep)
                result += f"\n{SEPARATOR}\nMSG: {dep}\n" + append_recursive(dep, depth - 1)
        return result

    return append_recursive(type_name, MAX_RECURSION_DEPTH)


@functools.lru_cache(maxsize=256)
def type_description_hash(type_name: str) -> str:
    """The type's ``RIHS01_...`` hash from its installed ``.json`` type description, or ``""``."""
    try:
        path = _interface_file(type_name, ".json")
    except ValueError:
        return ""
    if path is None:
        return ""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        canonical = canonical_type_name(type_name)
        for entry in data.get("type_hashes", []):
            if entry.get("type_name") == canonical:
                return str(entry.get("hash_string", ""))
    except (OSError, ValueError, AttributeError) as exc:
        _LOG.warning("unreadable type description %s: %s", path, exc)
    return ""


@dataclass(frozen=True)
class QosOffer:
    """One publisher's offered QoS, policies named as rmw's ``*_to_str`` names them; durations in ns."""

    history: str = "keep_last"
    depth: int = 10
    reliability: str = "reliable"
    durability: str = "volatile"
    deadline_ns: int = DURATION_INFINITE_NS
    lifespan_ns: int = DURATION_INFINITE_NS
    liveliness: str = "automatic"
    liveliness_lease_duration_ns: int = DURATION_INFINITE_NS
    avoid_ros_namespace_conventions: bool = False


TRANSIENT_LOCAL_OFFER = QosOffer(depth=1, durability="transient_local")


def _duration(ns: int) -> dict[str, int]:
    return {"sec": int(ns) // 1_000_000_000, "nsec": int(ns) % 1_000_000_000}


def qos_offer_dict(offer: QosOffer) -> dict[str, object]:
    """One offer as rosbag2 (metadata version 9) encodes a QoS profile in YAML."""
    return {
        "history": offer.history,
        "depth": int(offer.depth),
        "reliability": offer.reliability,
        "durability": offer.durability,
        "deadline": _duration(offer.deadline_ns),
        "lifespan": _duration(offer.lifespan_ns),
        "liveliness": offer.liveliness,
        "liveliness_lease_duration": _duration(offer.liveliness_lease_duration_ns),
        "avoid_ros_namespace_conventions": bool(offer.avoid_ros_namespace_conventions),
    }


def offered_qos_profiles_yaml(offers: list[QosOffer] | tuple[QosOffer, ...]) -> str:
    """The ``offered_qos_profiles`` channel metadata string (a YAML sequence, as rosbag2 dumps it)."""
    if not offers:
        return "[]\n"
    return yaml.safe_dump([qos_offer_dict(o) for o in offers], sort_keys=False, default_flow_style=False)


def parse_offered_qos_profiles(text: str) -> list[QosOffer]:
    """Inverse of ``offered_qos_profiles_yaml``; also reads rosbag2's integer (version <= 8) enums."""
    enums = {
        "history": ["system_default", "keep_last", "keep_all", "unknown"],
        "reliability": ["system_default", "reliable", "best_effort", "unknown", "best_available"],
        "durability": ["system_default", "transient_local", "volatile", "unknown", "best_available"],
        "liveliness": [
            "system_default",
            "automatic",
            "manual_by_node",
            "manual_by_topic",
            "unknown",
            "best_available",
        ],
    }
    data = yaml.safe_load(text) if text.strip() else []
    if not isinstance(data, list):
        raise ValueError("offered_qos_profiles is not a YAML sequence")
    offers: list[QosOffer] = []
    for item in data:
        if not isinstance(item, dict):
            raise ValueError("offered_qos_profiles entry is not a mapping")
        fields: dict[str, object] = {}
        for key, names in enums.items():
            value = item.get(key, getattr(QosOffer, key))
            if isinstance(value, int) and 0 <= value < len(names):
                value = names[value]
            fields[key] = str(value)
        for key in ("deadline", "lifespan", "liveliness_lease_duration"):
            dur = item.get(key) or {}
            fields[f"{key}_ns"] = int(dur.get("sec", 0)) * 1_000_000_000 + int(dur.get("nsec", 0))
        fields["depth"] = int(item.get("depth", 0))
        fields["avoid_ros_namespace_conventions"] = bool(item.get("avoid_ros_namespace_conventions", False))
        offers.append(QosOffer(**fields))  # type: ignore[arg-type]
    return offers


def bag_metadata_dict(files: list[dict[str, Any]], topics: list[dict[str, Any]], ros_distro: str) -> dict:
    """rosbag2 ``BagMetadata`` (version 9, Jazzy), as the mapping rosbag2's ``yaml.hpp`` writes.

    ``files``: dicts with path, count, start, end (ns); ``topics``: dicts with name, type,
    qos_yaml, type_hash, count. The ``serialized_metadata`` of a file's ``rosbag2`` record, and
    (under ``rosbag2_bagfile_information``) a bag folder's ``metadata.yaml``.
    """
    used = [f for f in files if f["count"] > 0]
    start = min((f["start"] for f in used), default=0)
    end = max((f["end"] for f in used), default=0)
    meta = {
        "version": 9,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": end - start},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(f["count"] for f in files),
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t["name"],
                    "type": t["type"],
                    "serialization_format": "cdr",
                    "offered_qos_profiles": yaml.safe_load(t["qos_yaml"]) or [],
                    "type_description_hash": t["type_hash"],
                },
                "message_count": t["count"],
            }
            for t in topics
        ],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [f["path"] for f in files],
        "files": [
            {
                "path": f["path"],
                "starting_time": {"nanoseconds_since_epoch": f["start"]},
                "duration": {"nanoseconds": f["end"] - f["start"]},
                "message_count": f["count"],
            }
            for f in files
        ],
        "custom_data": None,
        "ros_distro": ros_distro,
    }
    return meta


def bag_metadata_yaml(files: list[dict[str, Any]], topics: list[dict[str, Any]], ros_distro: str) -> str:
    """:func:`bag_metadata_dict` as YAML: the ``serialized_metadata`` of the ``rosbag2`` record."""
    return yaml.safe_dump(
        bag_metadata_dict(files, topics, ros_distro), sort_keys=False, default_flow_style=False
    )
