"""``ros2 run ppdw_evolve record``: record ROS 2 topics into a rosbag2-style MCAP file.

Thin node around ``ppdw_evolve.mcap.recorder.Recorder``. Subscribes raw (CDR bytes) to every listed
topic (empty ``topics`` = every visible topic, also ones appearing later; the graph is polled),
with a QoS request adapted to the publishers' offers as rosbag2 does (transient-local if all
offer it, so latched ``robot_description`` is recorded). Ctrl-C / SIGTERM finish the file.
An existing output (or a split part of it) is never overwritten: the node refuses to start unless
``overwrite:=true`` asks it to delete those files first. After a kill -9, ``mcap_info --repair``
makes the file complete again.
"""

from __future__ import annotations

import logging
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import rclpy
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.topic_endpoint_info import TopicEndpointInfo
from rclpy.validate_full_topic_name import validate_full_topic_name

from ppdw_evolve.mcap.recorder import COMPRESSIONS, Recorder, part_path
from ppdw_evolve.mcap.repair import repair
from ppdw_evolve.mcap.schema import QosOffer
from ppdw_evolve.nodes.node_main import (
    StrictParameters,
    absolute_topic,
    import_message_type,
    is_number,
    run_node,
    topics_parameter,
)


def qos_offer(profile: QoSProfile) -> QosOffer:
    """An rclpy QoS profile (as discovered on a publisher) -> the recorder's QosOffer."""
    return QosOffer(
        history=profile.history.name.lower(),
        depth=int(profile.depth),
        reliability=profile.reliability.name.lower(),
        durability=profile.durability.name.lower(),
        deadline_ns=profile.deadline.nanoseconds,
        lifespan_ns=profile.lifespan.nanoseconds,
        liveliness=profile.liveliness.name.lower(),
        liveliness_lease_duration_ns=profile.liveliness_lease_duration.nanoseconds,
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions),
    )


def request_qos(offers: list[TopicEndpointInfo], depth: int = 1000) -> QoSProfile:
    """rosbag2's ``adapt_request_to_offers``: reliable / transient-local only if every publisher offers it."""
    profiles = [o.qos_profile for o in offers]
    reliable = bool(profiles) and all(p.reliability == ReliabilityPolicy.RELIABLE for p in profiles)
    latched = bool(profiles) and all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in profiles)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


_CHECKS: dict[str, tuple[Callable[[Any], bool], str]] = {
    "compression": (lambda v: v in COMPRESSIONS, "zstd, lz4 or none"),
    "chunk_size": (lambda v: is_number(v) and v >= 1 and int(v) == v, "an integer >= 1 (bytes)"),
    "split_size_mb": (lambda v: is_number(v) and v >= 0, "a number >= 0 (MiB)"),
    "split_duration_s": (lambda v: is_number(v) and v >= 0, "a number >= 0 (s)"),
    "discovery_period_s": (lambda v: is_number(v) and v > 0, "a number > 0 (s)"),
    "flush_period_s": (lambda v: is_number(v) and v >= 0, "a number >= 0 (s)"),
    "queue_depth": (lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 1, "an integer >= 1"),
}


def check_parameter(name: str, value: Any) -> str | None:
    """Why ``value`` is not acceptable for parameter ``name``, or None if it is."""
    if name == "topics":
        for topic in value or []:
            try:
                validate_full_topic_name(absolute_topic(topic))
            except Exception as exc:  # noqa: BLE001 - report any invalid name
                return f"topics: {exc}"
        return None
    if name in _CHECKS:
        ok, need = _CHECKS[name]
        if not ok(value):
            return f"{name}={value!r} rejected: need {need}"
    return None


# name, default, description, dynamic typing (doubles that also accept integers); all but
# `topics` are read-only after start.
PARAMETERS: list[tuple[str, Any, str, bool]] = [
    ("output", "", "MCAP file to write; '' = logs/record_<UTC time>.mcap", False),
    ("overwrite", False, "delete an existing output (and its split parts) first, instead of refusing", False),
    (
        "topics",
        Parameter.Type.STRING_ARRAY,
        "topics to record; unset or empty = all (also later ones)",
        False,
    ),
    ("compression", "zstd", "chunk compression: zstd | lz4 | none", False),
    ("chunk_size", 1024 * 1024, "uncompressed chunk size, bytes (>= 1)", False),
    ("split_size_mb", 0.0, "start a new numbered file after this many MiB of chunks; 0 = never", True),
    ("split_duration_s", 0.0, "start a new numbered file after this much log time, s; 0 = never", True),
    ("discovery_period_s", 0.5, "graph polling period for new topics, s (> 0)", True),
    ("flush_period_s", 5.0, "finish the open chunk this often so a crash loses less, s; 0 = when full", True),
    ("queue_depth", 1000, "subscription history per topic (keep last), messages", False),
]


def existing_outputs(output: Path) -> list[Path]:
    """Files a recording to ``output`` could collide with: ``output`` and its parts ``<stem>_N.mcap``."""
    found = [output] if output.exists() else []
    pattern = re.compile(rf"^{re.escape(output.stem)}_\d+\.mcap$")
    if output.parent.is_dir():
        found += sorted(c for c in output.parent.iterdir() if pattern.match(c.name))
    return found


def _hidden(topic: str) -> bool:
    return any(part.startswith("_") for part in topic.split("/"))


class RecordNode(StrictParameters, Node):
    """Records topics to MCAP; parameters are described in docs/nodes.md."""

    def __init__(self, context: rclpy.context.Context | None = None) -> None:
        super().__init__("ppdw_record", context=context)
        self._recorder: Recorder | None = None
        self._subs: dict[str, Any] = {}
        self._skipped: set[str] = set()
        self._write_errors = 0
        self.add_on_set_parameters_callback(self._on_set_parameters)
        for name, default, description, dynamic in PARAMETERS:
            self.declare_parameter(
                name,
                default,
                ParameterDescriptor(
                    description=description, read_only=name != "topics", dynamic_typing=dynamic
                ),
            )
        self.refuse_unknown_overrides()  # before any file is touched
        output = self.get_parameter("output").value or time.strftime(
            "logs/record_%Y%m%d_%H%M%S.mcap", time.gmtime()
        )
        if not output.endswith(".mcap"):
            output += ".mcap"
        split_mb, split_s = self._float("split_size_mb"), self._float("split_duration_s")
        existing = existing_outputs(Path(output))
        if existing and not self.get_parameter("overwrite").value:
            names = ", ".join(str(p) for p in existing[:3]) + (" ..." if len(existing) > 3 else "")
            raise FileExistsError(
                f"{names} already exist(s): a recording is never overwritten; choose another output "
                "or set overwrite:=true to delete it first"
            )
        for old in existing:  # overwrite:=true: the user's explicit choice, said in the log
            self.get_logger().warning(f"overwrite:=true: deleting {old}")
            old.unlink()
        try:
            self._recorder = Recorder(
                output,
                compression=self.get_parameter("compression").value,
                chunk_size=self.get_parameter("chunk_size").value,
                split_size_mb=split_mb,
                split_duration_s=split_s,
            )
        except BaseException:  # e.g. Ctrl-C while the file is being started: finish what was written
            _finish_started(Path(output), split_mb > 0 or split_s > 0)
            raise
        try:
            self.get_logger().info(f"recording {self._wanted() or 'all topics'} to {self._recorder.paths[0]}")
            self._discover()
            self.create_timer(self._float("discovery_period_s"), self._discover)
            flush_s = self._float("flush_period_s")
            if flush_s > 0:
                self.create_timer(flush_s, self._recorder.flush)
        except BaseException:  # e.g. SIGTERM while starting: leave a finished file behind
            self.close()
            raise

    def _float(self, name: str) -> float:
        return float(self.get_parameter(name).value)

    def _wanted(self) -> list[str]:
        return topics_parameter(self)

    def _on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        for p in params:
            reason = check_parameter(p.name, p.value)
            if reason is not None:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _discover(self) -> None:
        """Subscribe to wanted topics that now have publishers; drop ones no longer listed."""
        wanted = self._wanted()
        for topic in [t for t in self._subs if wanted and t not in wanted]:
            self.destroy_subscription(self._subs.pop(topic))
            self.get_logger().info(f"stopped recording {topic}")
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or topic in self._skipped:
                continue
            if wanted and topic not in wanted:
                continue
            if not wanted and _hidden(topic):
                continue
            offers = self.get_publishers_info_by_topic(topic)
            if not offers:
                continue
            if len(types) != 1:
                self._skip(topic, f"has several types {types}")
                continue
            try:
                self._subscribe(topic, types[0], offers)
            except (ImportError, ValueError, LookupError) as exc:
                self._skip(topic, f"type {types[0]} unavailable here ({exc})")
            except Exception as exc:  # noqa: BLE001 - e.g. a type support failure: skip, keep recording
                if not self.context.ok():
                    raise
                self._skip(topic, f"cannot subscribe ({type(exc).__name__}: {exc})")

    def _skip(self, topic: str, why: str) -> None:
        self._skipped.add(topic)
        self.get_logger().warning(f"not recording {topic}: {why}")

    def _subscribe(self, topic: str, type_name: str, offers: list[TopicEndpointInfo]) -> None:
        assert self._recorder is not None
        msg_type = import_message_type(type_name)
        self._recorder.add_topic(
            topic, type_name, [qos_offer(o.qos_profile) for o in offers], str(offers[0].topic_type_hash)
        )

        def callback(data: bytes, info: dict[str, Any]) -> None:
            self._on_message(topic, type_name, data, info)

        self._subs[topic] = self.create_subscription(
            msg_type, topic, callback, request_qos(offers, self.get_parameter("queue_depth").value), raw=True
        )
        self.get_logger().info(f"subscribed to {topic} [{type_name}]")

    def _on_message(self, topic: str, type_name: str, data: bytes, info: dict[str, Any]) -> None:
        if self._recorder is None:
            return
        log_ns = self.get_clock().now().nanoseconds
        try:
            self._recorder.write(topic, type_name, data, log_ns, int(info.get("source_timestamp") or log_ns))
        except Exception as exc:  # noqa: BLE001 - a bad write must not kill the recorder
            self._write_errors += 1
            if self._write_errors <= 10:
                self.get_logger().error(f"dropped a message on {topic}: {exc}")

    def close(self) -> None:
        """Finish the MCAP file(s): summary, indexes, footer."""
        if self._recorder is None:
            return
        recorder, self._recorder = self._recorder, None
        recorder.close()
        names = ", ".join(str(p) for p in recorder.paths)
        # Python logging: after Ctrl-C the ROS context (and /rosout) is already shut down.
        logging.getLogger("ppdw_record").info("recorded %d messages to %s", recorder.message_count, names)


def _finish_started(output: Path, split: bool) -> None:
    """After an interrupted Recorder start: repair (finish) the file it had begun, if any."""
    first = part_path(output, 0 if split else None)
    if first.exists():
        try:
            repair(first)
        except (OSError, ValueError) as exc:
            logging.getLogger("ppdw_record").error("could not finish %s: %s", first, exc)


def main(args: list[str] | None = None) -> None:
    """Entry point: spin until Ctrl-C / SIGTERM, then finish the file."""
    logging.basicConfig(level=logging.INFO, format="[%(levelname)s] [%(name)s]: %(message)s")
    code = run_node(
        RecordNode,
        rclpy.spin,
        lambda node: node.close(),
        (OSError, ValueError, LookupError),
        logging.getLogger("ppdw_record"),
        args=args,
    )
    sys.exit(code)


if __name__ == "__main__":
    main()
