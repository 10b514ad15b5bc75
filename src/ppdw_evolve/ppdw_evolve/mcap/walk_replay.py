"""Record a walker's simulated walk so Foxglove's 3D panel (and RViz) can show it moving.

``walk_replay_messages`` builds (the live view streams them) and ``write_walk_replay`` writes
into a ``Recorder``: ``robot_description`` (std_msgs/String, offered transient-local), ``joint_states`` (sensor_msgs/JointState) and ``/tf`` (tf2_msgs/TFMessage:
``world -> root link`` and ``parent -> child`` for every URDF joint, from world link poses).
String and JointState are serialized by rclpy; TFMessage (no Python type installed) by
mcap_ros2's dynamic CDR encoder from its ``ros2msg`` schema.
"""

from __future__ import annotations

import functools
import logging
import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.schema import TRANSIENT_LOCAL_OFFER, QosOffer, ros2msg_schema

_LOG = logging.getLogger(__name__)

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]  # x, y, z, w
Pose = tuple[Vec3, Quat]

WORLD_FRAME = "world"
STRING_TYPE = "std_msgs/msg/String"
JOINT_STATE_TYPE = "sensor_msgs/msg/JointState"
TF_TYPE = "tf2_msgs/msg/TFMessage"
TF_OFFER = QosOffer(depth=100)


@dataclass
class WalkFrame:
    """One instant of a walk: ``t_s`` since its start; joint values (rad, rad/s, N m) and the
    world pose of each URDF link frame (xyz in m, quaternion x, y, z, w)."""

    t_s: float
    joint_names: list[str]
    positions: list[float]
    velocities: list[float]
    efforts: list[float]
    link_poses: dict[str, Pose]
    root_link: str


def urdf_link_parents(urdf_xml: str) -> tuple[str, dict[str, str]]:
    """``(root_link, {child_link: parent_link})`` from the URDF's joints; ValueError if not a tree."""
    try:
        robot = ET.fromstring(urdf_xml)
    except ET.ParseError as exc:
        raise ValueError(f"robot_description is not valid XML: {exc}") from exc
    links = [link.get("name", "") for link in robot.findall("link")]
    parents: dict[str, str] = {}
    for joint in robot.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            raise ValueError(f"URDF joint {joint.get('name')!r} lacks <parent> or <child>")
        child_name = child.get("link", "")
        if child_name in parents:
            raise ValueError(f"URDF link {child_name!r} has two parent joints")
        parents[child_name] = parent.get("link", "")
    roots = [name for name in links if name not in parents]
    if len(roots) != 1:
        raise ValueError(f"URDF must have exactly one root link, found {roots}")
    return roots[0], parents


def _normalized(q: Quat) -> Quat:
    n = math.sqrt(sum(c * c for c in q))
    if not n > 1e-12 or not math.isfinite(n):
        raise ValueError(f"invalid quaternion {q}")
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def _qmul(a: Quat, b: Quat) -> Quat:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def _rotate(q: Quat, v: Vec3) -> Vec3:
    x, y, z, _ = _qmul(_qmul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def relative_pose(parent: Pose, child: Pose) -> Pose:
    """Pose of ``child`` in the ``parent`` frame, both given in the world frame."""
    qp, qc = _normalized(parent[1]), _normalized(child[1])
    inv = (-qp[0], -qp[1], -qp[2], qp[3])
    d = (child[0][0] - parent[0][0], child[0][1] - parent[0][1], child[0][2] - parent[0][2])
    return _rotate(inv, d), _normalized(_qmul(inv, qc))


def frame_transforms(frame: WalkFrame, parents: dict[str, str]) -> list[tuple[str, str, Pose]]:
    """``(parent_frame, child_frame, pose)`` for world->root and every posed child link."""
    if frame.root_link not in frame.link_poses:
        raise ValueError(f"frame at t={frame.t_s}s has no pose for root link {frame.root_link!r}")
    root_pos, root_q = frame.link_poses[frame.root_link]
    out: list[tuple[str, str, Pose]] = [(WORLD_FRAME, frame.root_link, (root_pos, _normalized(root_q)))]
    for child, parent in parents.items():
        if child in frame.link_poses and parent in frame.link_poses:
            out.append((parent, child, relative_pose(frame.link_poses[parent], frame.link_poses[child])))
    return out


@functools.lru_cache(maxsize=1)
def _tf_encoder() -> Callable[[Any], bytes]:
    from mcap_ros2._dynamic import serialize_dynamic

    return serialize_dynamic(TF_TYPE, ros2msg_schema(TF_TYPE))[TF_TYPE]


def _stamp(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def tf_message_cdr(transforms: list[tuple[str, str, Pose]], stamp_ns: int) -> bytes:
    """CDR bytes of a tf2_msgs/TFMessage holding ``transforms`` stamped ``stamp_ns``."""
    msg = {
        "transforms": [
            {
                "header": {"stamp": _stamp(stamp_ns), "frame_id": parent},
                "child_frame_id": child,
                "transform": {
                    "translation": {"x": p[0], "y": p[1], "z": p[2]},
                    "rotation": {"x": q[0], "y": q[1], "z": q[2], "w": q[3]},
                },
            }
            for parent, child, (p, q) in transforms
        ]
    }
    return _tf_encoder()(msg)


def _check(frame: WalkFrame) -> None:
    n = len(frame.joint_names)
    for name in ("positions", "velocities", "efforts"):
        values = getattr(frame, name)
        if len(values) not in (0, n):
            raise ValueError(f"frame at t={frame.t_s}s: {name} has {len(values)} values for {n} joints")
    if not math.isfinite(frame.t_s) or frame.t_s < 0:
        raise ValueError(f"frame time must be finite and >= 0 s, got {frame.t_s}")


@dataclass(frozen=True)
class ReplayMessage:
    """One serialized message of a walk replay: topic, type, CDR bytes, log time (ns)."""

    topic: str
    type_name: str
    cdr: bytes
    log_ns: int


def replay_topics(prefix: str = "") -> tuple[str, str, str]:
    """``({prefix}/robot_description, {prefix}/joint_states, {prefix}/tf)``."""
    base = ("/" + prefix.strip("/")) if prefix.strip("/") else ""
    return f"{base}/robot_description", f"{base}/joint_states", f"{base}/tf"


def description_message(urdf_xml: str, stamp_ns: int, prefix: str = "") -> ReplayMessage:
    """The ``{prefix}/robot_description`` message (std_msgs/String: the URDF) at ``stamp_ns``."""
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    return ReplayMessage(
        replay_topics(prefix)[0], STRING_TYPE, serialize_message(String(data=urdf_xml)), stamp_ns
    )


def frame_messages(
    frame: WalkFrame, transforms: list[tuple[str, str, Pose]], stamp_ns: int, prefix: str = ""
) -> list[ReplayMessage]:
    """One frame's ``joint_states`` and ``tf`` (``transforms`` = :func:`frame_transforms` of it),
    header stamps and log times ``stamp_ns``."""
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    _, js_topic, tf_topic = replay_topics(prefix)
    js = JointState()
    js.header.stamp.sec, js.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    js.name = list(frame.joint_names)
    js.position = [float(v) for v in frame.positions]
    js.velocity = [float(v) for v in frame.velocities]
    js.effort = [float(v) for v in frame.efforts]
    return [
        ReplayMessage(js_topic, JOINT_STATE_TYPE, serialize_message(js), stamp_ns),
        ReplayMessage(tf_topic, TF_TYPE, tf_message_cdr(transforms, stamp_ns), stamp_ns),
    ]


def walk_transforms(urdf_xml: str, frames: list[WalkFrame]) -> list[list[tuple[str, str, Pose]]]:
    """Every frame's transforms (:func:`frame_transforms`), after checking the URDF and every
    frame: ValueError on bad input (nothing is returned half-built)."""
    root, parents = urdf_link_parents(urdf_xml)
    for frame in frames:
        _check(frame)
    transforms = [frame_transforms(frame, parents) for frame in frames]
    if frames and frames[0].root_link != root:
        _LOG.warning("frames use root link %r, the URDF's root is %r", frames[0].root_link, root)
    return transforms


def walk_replay_messages(
    urdf_xml: str, frames: list[WalkFrame], start_ns: int, prefix: str = ""
) -> list[ReplayMessage]:
    """The messages of one walk, in time order: ``robot_description`` at ``start_ns``, then per frame
    ``joint_states`` and ``tf`` at ``start_ns + t_s`` (ns since the epoch; header stamps too).
    ValueError on bad input (nothing is returned half-built)."""
    transforms = walk_transforms(urdf_xml, frames)
    out = [description_message(urdf_xml, start_ns, prefix)]
    for frame, frame_tf in zip(frames, transforms, strict=True):
        out += frame_messages(frame, frame_tf, int(start_ns + round(frame.t_s * 1e9)), prefix)
    return out


def write_walk_replay(
    recorder: Recorder, urdf_xml: str, frames: list[WalkFrame], start_ns: int, prefix: str = ""
) -> None:
    """Write one walk: topics ``{prefix}/robot_description``, ``{prefix}/joint_states``,
    ``{prefix}/tf``; message times ``start_ns + t_s`` (ns since the epoch).

    ValueError on bad input, before anything is written. Size: ~460 B per frame (zstd, 8 joints,
    9 links); pass every 3rd or 4th frame of a 100 Hz episode for a smaller log. Give successive
    replays non-overlapping ``start_ns`` (e.g. after the previous replay's end) so players and
    Foxglove show them one after the other."""
    messages = walk_replay_messages(urdf_xml, frames, start_ns, prefix)
    desc_topic, js_topic, tf_topic = replay_topics(prefix)
    recorder.add_topic(desc_topic, STRING_TYPE, [TRANSIENT_LOCAL_OFFER])
    recorder.add_topic(js_topic, JOINT_STATE_TYPE, [QosOffer()])
    recorder.add_topic(tf_topic, TF_TYPE, [TF_OFFER])
    for m in messages:
        recorder.write(m.topic, m.type_name, m.cdr, m.log_ns)
