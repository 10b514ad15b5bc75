"""Walk replays: robot_description, joint_states and /tf a 3D panel can animate (pure, no graph)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages
from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.schema import parse_offered_qos_profiles
from ppdw_evolve.mcap.walk_replay import WalkFrame, urdf_link_parents, write_walk_replay
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

pytestmark = pytest.mark.timeout(30)

LEGS = ["fl", "fr", "hl", "hr"]
HIPS = {"fl": (0.3, 0.15, 0.0), "fr": (0.3, -0.15, 0.0), "hl": (-0.3, 0.15, 0.0), "hr": (-0.3, -0.15, 0.0)}
START_NS = 1_800_000_000_123_000_000


def walker_urdf() -> str:
    links = ["body"] + [f"{leg}_{part}" for leg in LEGS for part in ("thigh", "shin")]
    joints = []
    for leg in LEGS:
        x, y, z = HIPS[leg]
        joints.append((f"{leg}_hip", "body", f"{leg}_thigh", f"{x} {y} {z}"))
        joints.append((f"{leg}_knee", f"{leg}_thigh", f"{leg}_shin", "0 0 -0.3"))
    body = "".join(f'<link name="{n}"/>' for n in links)
    body += "".join(
        f'<joint name="{j}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
        f'<origin xyz="{o}"/><axis xyz="0 1 0"/></joint>'
        for j, p, c, o in joints
    )
    return f'<?xml version="1.0"?><robot name="walker">{body}</robot>'


def quat(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.r_[a * math.sin(angle / 2), math.cos(angle / 2)]


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    (ax, ay, az, aw), (bx, by, bz, bw) = a, b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def matrix(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    x, y, z, w = q / np.linalg.norm(q)
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = r, p
    return t


def walk_frames(n: int) -> list[WalkFrame]:
    frames = []
    for k in range(n):
        t = k * 0.01
        body_p, body_q = np.array([0.5 * t, 0.02 * t, 0.45]), quat((0, 0, 1), 0.3 * t)
        poses = {"body": (body_p, body_q)}
        names, angles = [], []
        for i, leg in enumerate(LEGS):
            hip, knee = 0.4 * math.sin(6 * t + i), -0.6 + 0.3 * math.cos(6 * t + i)
            names += [f"{leg}_hip", f"{leg}_knee"]
            angles += [hip, knee]
            world_body = matrix(body_p, body_q)
            thigh_q = qmul(body_q, quat((0, 1, 0), hip))
            thigh_p = (world_body @ np.r_[HIPS[leg], 1.0])[:3]
            shin_q = qmul(thigh_q, quat((0, 1, 0), knee))
            shin_p = (matrix(thigh_p, thigh_q) @ np.r_[0.0, 0.0, -0.3, 1.0])[:3]
            poses[f"{leg}_thigh"], poses[f"{leg}_shin"] = (thigh_p, thigh_q), (shin_p, shin_q)
        frames.append(
            WalkFrame(
                t_s=t,
                joint_names=names,
                positions=angles,
                velocities=[0.1] * 8,
                efforts=[float(i) for i in range(8)],
                link_poses={k_: (tuple(p), tuple(q)) for k_, (p, q) in poses.items()},
                root_link="body",
            )
        )
    return frames


def test_walk_replay_tf_reproduces_link_poses(tmp_path: Path) -> None:
    urdf, frames = walker_urdf(), walk_frames(50)
    path = tmp_path / "replay.mcap"
    with Recorder(path) as rec:
        write_walk_replay(rec, urdf, frames, START_NS, prefix="/best")
    msgs = list(read_ros2_messages(str(path)))
    by_topic: dict[str, list] = {}
    for m in msgs:
        by_topic.setdefault(m.channel.topic, []).append(m)
    assert set(by_topic) == {"/best/robot_description", "/best/joint_states", "/best/tf"}
    (desc,) = by_topic["/best/robot_description"]
    assert desc.ros_msg.data == urdf and desc.log_time_ns == START_NS
    (offer,) = parse_offered_qos_profiles(desc.channel.metadata["offered_qos_profiles"])
    assert offer.durability == "transient_local"
    assert by_topic["/best/tf"][0].schema.name == "tf2_msgs/msg/TFMessage"
    assert len(by_topic["/best/tf"]) == len(by_topic["/best/joint_states"]) == 50
    _, parents = urdf_link_parents(urdf)
    for frame, tf, js in zip(frames, by_topic["/best/tf"], by_topic["/best/joint_states"], strict=True):
        stamp = START_NS + round(frame.t_s * 1e9)
        assert tf.log_time_ns == js.log_time_ns == stamp
        assert list(js.ros_msg.name) == frame.joint_names and list(js.ros_msg.effort) == frame.efforts
        assert np.allclose(js.ros_msg.position, frame.positions)
        transforms = {}
        for t in tf.ros_msg.transforms:
            assert t.header.stamp.sec * 1_000_000_000 + t.header.stamp.nanosec == stamp
            tr, ro = t.transform.translation, t.transform.rotation
            transforms[t.child_frame_id] = (
                t.header.frame_id,
                matrix(np.array([tr.x, tr.y, tr.z]), np.array([ro.x, ro.y, ro.z, ro.w])),
            )
        assert transforms["body"][0] == "world" and len(transforms) == 9
        for link, (p, q) in frame.link_poses.items():
            world, name = np.eye(4), link
            while name != "world":  # compose the chain up to the world frame
                parent, t_parent_child = transforms[name]
                assert parent == parents.get(name, "world")
                world, name = t_parent_child @ world, parent
            assert np.allclose(world, matrix(np.array(p), np.array(q)), atol=1e-9)


def test_joint_states_deserialize_with_rclpy(tmp_path: Path) -> None:
    path = tmp_path / "replay.mcap"
    frames = walk_frames(3)
    with Recorder(path) as rec:
        write_walk_replay(rec, walker_urdf(), frames, START_NS)
    with open(path, "rb") as fh:
        raw = [m for _, ch, m in make_reader(fh).iter_messages(topics=["/joint_states"])]
    msg = deserialize_message(raw[2].data, JointState)
    assert list(msg.velocity) == frames[2].velocities
    assert msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec == START_NS + 20_000_000


def test_bad_walk_input_is_rejected(tmp_path: Path) -> None:
    frames = walk_frames(2)
    frames[1].positions = frames[1].positions[:3]
    with Recorder(tmp_path / "bad.mcap") as rec:
        with pytest.raises(ValueError, match="positions"):
            write_walk_replay(rec, walker_urdf(), frames, START_NS)
        with pytest.raises(ValueError, match="root"):
            write_walk_replay(rec, '<robot name="x"><link name="a"/><link name="b"/></robot>', [], START_NS)
        with pytest.raises(ValueError, match="XML"):
            write_walk_replay(rec, "<robot", [], START_NS)
        rootless = walk_frames(3)
        del rootless[2].link_poses["body"]
        with pytest.raises(ValueError, match="root link"):
            write_walk_replay(rec, walker_urdf(), rootless, START_NS)
        assert rec.message_count == 0
