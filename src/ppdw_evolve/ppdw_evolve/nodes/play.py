"""``ros2 run ppdw_evolve play logs/run.mcap``: republish a recording with its original timing.

The recording is a file, a split recording's output name, or an evolve run's log folder (its
numbered files are played one after the other, as one log).

Thin node over ``ppdw_evolve.mcap.reader``. Messages are published as recorded CDR bytes, spaced
by their log times divided by ``rate``; each publisher offers the QoS recorded in the channel's
``offered_qos_profiles`` (so latched topics stay latched). Topics whose type has no Python
message class here (e.g. tf2_msgs) are skipped with a warning.
"""

from __future__ import annotations

import argparse
import logging
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import rclpy
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from rclpy.task import Future

from ppdw_evolve.mcap.reader import RawMessage, iter_raw_messages, part_paths, scan
from ppdw_evolve.mcap.schema import parse_offered_qos_profiles
from ppdw_evolve.nodes.node_main import (
    StrictParameters,
    import_message_type,
    is_number,
    run_node,
    topics_parameter,
)

_LOG = logging.getLogger("ppdw_play")


def publisher_qos(offered_qos_yaml: str) -> QoSProfile:
    """rosbag2's ``adapt_offer_to_recorded_offers``: the recorded offer if all agree, else defaults."""
    default = QoSProfile(depth=10)
    try:
        offers = parse_offered_qos_profiles(offered_qos_yaml)
    except ValueError:
        return default
    if not offers:
        return default
    key = {(o.reliability, o.durability, o.liveliness) for o in offers}
    if len(key) != 1:
        return default
    o = offers[0]
    reliability = (
        ReliabilityPolicy.BEST_EFFORT if o.reliability == "best_effort" else ReliabilityPolicy.RELIABLE
    )
    durability = (
        DurabilityPolicy.TRANSIENT_LOCAL if o.durability == "transient_local" else DurabilityPolicy.VOLATILE
    )
    qos = QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=10, reliability=reliability, durability=durability
    )
    qos.liveliness = LivelinessPolicy.AUTOMATIC
    if 0 < o.lifespan_ns < 9_223_372_036_854_775_807:
        qos.lifespan = Duration(nanoseconds=o.lifespan_ns)
    return qos


# name, default, description, read-only; numeric defaults also accept integers
PARAMETERS: list[tuple[str, Any, str, bool]] = [
    ("topics", Parameter.Type.STRING_ARRAY, "topics to play; unset or empty = all", False),
    ("rate", 1.0, "playback speed factor (> 0); 2.0 = twice as fast", False),
    ("loop", False, "restart at the end", False),
    ("wait_for_subscribers", 0, "first wait until every played topic has this many subscribers", True),
    ("start_delay_s", 1.0, "then wait this long before the first message, s (>= 0)", True),
]
_CHECKS: dict[str, tuple[Callable[[Any], bool], str]] = {
    "rate": (lambda v: is_number(v) and v > 0, "a number > 0"),
    "wait_for_subscribers": (lambda v: is_number(v) and int(v) == v and v >= 0, "an integer >= 0"),
    "start_delay_s": (lambda v: is_number(v) and v >= 0, "a number >= 0 (s)"),
}


class PlayNode(StrictParameters, Node):
    """Publishes one recording; parameters: topics, rate, loop, wait_for_subscribers, start_delay_s."""

    def __init__(self, path: str) -> None:
        super().__init__("ppdw_play")
        self._path = path
        self.add_on_set_parameters_callback(self._on_set_parameters)
        for name, default, description, read_only in PARAMETERS:
            self.declare_parameter(
                name,
                default,
                ParameterDescriptor(
                    description=description, read_only=read_only, dynamic_typing=is_number(default)
                ),
            )
        self.refuse_unknown_overrides()
        self._rate = float(self.get_parameter("rate").value)
        self._rate_changed = False
        self._stop = threading.Event()
        self.done: Future = Future()
        self._publishers_by_topic: dict[str, Any] = {}
        self._create_publishers()
        self._thread = threading.Thread(target=self._play, name="ppdw_play", daemon=True)
        self._thread.start()

    def _wanted(self) -> list[str]:
        return topics_parameter(self)

    def _on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        for p in params:
            if p.name in _CHECKS and not _CHECKS[p.name][0](p.value):
                return SetParametersResult(
                    successful=False, reason=f"{p.name}={p.value!r}: need {_CHECKS[p.name][1]}"
                )
        for p in params:
            if p.name == "rate":
                self._rate = float(p.value)
                self._rate_changed = True
        return SetParametersResult(successful=True)

    def _create_publishers(self) -> None:
        wanted = set(self._wanted())
        seen: set[str] = set()
        for part in part_paths(self._path):
            for ch in scan(part).channels:
                if ch.topic in seen or (wanted and ch.topic not in wanted):
                    continue
                seen.add(ch.topic)
                if ch.message_encoding != "cdr":
                    self.get_logger().warning(
                        f"skipping {ch.topic}: encoding {ch.message_encoding!r} is not cdr"
                    )
                    continue
                try:
                    msg_type = import_message_type(ch.type_name)
                except (ImportError, ValueError) as exc:
                    self.get_logger().warning(
                        f"skipping {ch.topic}: type {ch.type_name!r} unknown here ({exc})"
                    )
                    continue
                qos = publisher_qos(ch.metadata.get("offered_qos_profiles", ""))
                self._publishers_by_topic[ch.topic] = self.create_publisher(msg_type, ch.topic, qos)
        for topic in sorted(wanted - seen):
            self.get_logger().warning(f"topic {topic} is not in {self._path}")
        self.get_logger().info(f"playing {sorted(self._publishers_by_topic)} from {self._path}")

    def _wait_for_subscribers(self) -> bool:
        """Block until each publisher has ``wait_for_subscribers`` matches; False if stopped."""
        need = int(self.get_parameter("wait_for_subscribers").value)
        waiting = [t for t, p in self._publishers_by_topic.items() if p.get_subscription_count() < need]
        if waiting:
            self.get_logger().info(f"waiting for {need} subscriber(s) on {waiting}")
        while waiting:
            if self._stop.wait(0.05):
                return False
            waiting = [t for t in waiting if self._publishers_by_topic[t].get_subscription_count() < need]
        return True

    def _play(self) -> None:
        try:
            if not self._wait_for_subscribers():
                return
            if self._stop.wait(float(self.get_parameter("start_delay_s").value)):
                return
            count = 0
            while not self._stop.is_set():
                count += self._play_once()
                if not self.get_parameter("loop").value or count == 0:
                    break
            _LOG.info("played %d messages", count)  # Python logging: /rosout may be gone after Ctrl-C
        except Exception as exc:  # noqa: BLE001 - report, then end the node cleanly
            self.get_logger().error(f"playback failed: {exc}")
        finally:
            if not self.done.done():
                self.done.set_result(True)

    def _play_once(self) -> int:
        """One pass over the file, sleeping to reproduce log-time spacing / rate; returns messages sent."""
        anchor_wall = anchor_log = None
        sent = 0
        topics = list(self._publishers_by_topic) or None
        if topics is None:
            return 0
        for msg in iter_raw_messages(self._path, topics):
            if anchor_log is None or self._rate_changed:
                anchor_wall, anchor_log, self._rate_changed = time.monotonic(), msg.log_time_ns, False
            target = anchor_wall + (msg.log_time_ns - anchor_log) / 1e9 / self._rate
            delay = target - time.monotonic()
            if delay > 0 and self._stop.wait(delay):
                break
            if self._publish(msg):
                sent += 1
        return sent

    def _publish(self, msg: RawMessage) -> bool:
        try:
            self._publishers_by_topic[msg.topic].publish(msg.data)
            return True
        except Exception as exc:  # noqa: BLE001 - one bad message must not end playback
            if not self.context.ok():  # shutting down (Ctrl-C / SIGTERM)
                self._stop.set()
            else:
                self.get_logger().error(f"could not publish on {msg.topic}: {exc}")
            return False

    def stop(self) -> None:
        """Stop playback and wait for the playback thread."""
        self._stop.set()
        self._thread.join(timeout=2.0)


def main(args: list[str] | None = None) -> None:
    """Entry point: ``play FILE [--ros-args ...]``; returns when playback ends or on Ctrl-C."""
    logging.basicConfig(level=logging.INFO, format="[%(levelname)s] [%(name)s]: %(message)s")
    argv = sys.argv if args is None else args
    parser = argparse.ArgumentParser(prog="play", description="Republish an MCAP recording.")
    parser.add_argument("path", help="MCAP file, the output name of a split recording, or a run's log folder")
    parsed = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    try:
        part_paths(parsed.path)
    except FileNotFoundError as exc:
        _LOG.error("%s", exc)
        sys.exit(2)
    code = run_node(
        lambda: PlayNode(str(Path(parsed.path))),
        lambda node: rclpy.spin_until_future_complete(node, node.done),
        lambda node: node.stop(),
        (OSError, ValueError),
        _LOG,
        args=argv,
    )
    sys.exit(code)


if __name__ == "__main__":
    main()
