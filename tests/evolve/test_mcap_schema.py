"""ros2msg schema text and QoS YAML exactly as rosbag2 writes them (pure, no ROS graph)."""

from __future__ import annotations

import pytest
import yaml
from ppdw_evolve.mcap.schema import (
    TRANSIENT_LOCAL_OFFER,
    QosOffer,
    bag_metadata_yaml,
    canonical_type_name,
    msg_dependencies,
    offered_qos_profiles_yaml,
    parse_offered_qos_profiles,
    ros2msg_schema,
)

pytestmark = pytest.mark.timeout(30)

SEP = "=" * 80

# Written out by hand from the installed sensor_msgs/std_msgs/builtin_interfaces .msg files and
# rosbag2's layout: top-level text, then for each dependency "\n" + 80 '=' + "\nMSG: pkg/Type\n" + text.
JOINT_STATE_HEADER_PART = (
    "std_msgs/Header header\n"
    "\n"
    "string[] name\n"
    "float64[] position\n"
    "float64[] velocity\n"
    "float64[] effort\n"
    "\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\n"
    "# Standard metadata for higher-level stamped data types.\n"
    "# This is generally used to communicate timestamped data\n"
    "# in a particular coordinate frame.\n"
    "\n"
    "# Two-integer timestamp that is expressed as seconds and nanoseconds.\n"
    "builtin_interfaces/Time stamp\n"
    "\n"
    "# Transform frame with which this data is associated.\n"
    "string frame_id\n"
    "\n"
    "================================================================================\n"
    "MSG: builtin_interfaces/Time\n"
    "# This message communicates ROS Time defined here:\n"
    "# https://design.ros2.org/articles/clock_and_time.html\n"
    "\n"
    "# The seconds component, valid over all int32 values.\n"
    "int32 sec\n"
    "\n"
    "# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component. \n"
    "# e.g.\n"
    "# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}\n"
    "# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}\n"
    "uint32 nanosec\n"
)
JOINT_STATE_FIRST_LINE = (
    "# This is a message that holds data to describe the state of a set of torque controlled joints.\n"
)


def test_joint_state_schema_is_rosbag2_concatenation() -> None:
    schema = ros2msg_schema("sensor_msgs/msg/JointState")
    assert schema.startswith(JOINT_STATE_FIRST_LINE)
    assert schema.endswith(JOINT_STATE_HEADER_PART)
    # the comment block of JointState.msg (18 lines + blank) sits between the two
    middle = schema[len(JOINT_STATE_FIRST_LINE) : -len(JOINT_STATE_HEADER_PART)]
    assert all(line.startswith("#") or line == "" for line in middle.split("\n"))
    assert schema.count(SEP) == 2
    assert ros2msg_schema("sensor_msgs/JointState") == schema  # short and long names alike


def test_tf_message_schema_hand_written_with_sorted_depth_first_dependencies() -> None:
    schema = ros2msg_schema("tf2_msgs/msg/TFMessage")
    assert schema.startswith(
        f"geometry_msgs/TransformStamped[] transforms\n\n{SEP}\nMSG: geometry_msgs/TransformStamped\n"
    )
    headers = [line for line in schema.split("\n") if line.startswith("MSG: ")]
    # TransformStamped's deps sorted: geometry_msgs/Transform (-> Quaternion, Vector3), then std_msgs/Header (-> Time)
    assert headers == [
        "MSG: geometry_msgs/TransformStamped",
        "MSG: geometry_msgs/Transform",
        "MSG: geometry_msgs/Quaternion",
        "MSG: geometry_msgs/Vector3",
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
    ]
    assert f"\n{SEP}\nMSG: geometry_msgs/Vector3\n" in schema


def test_each_dependency_appears_once() -> None:
    schema = ros2msg_schema("visualization_msgs/msg/MarkerArray")
    headers = [line for line in schema.split("\n") if line.startswith("MSG: ")]
    assert len(headers) == len(set(headers))
    assert "MSG: std_msgs/Header" in headers and "MSG: builtin_interfaces/Duration" in headers


def test_dependency_parsing_follows_rosbag2_rules() -> None:
    text = (
        "# Header header  (a comment, not a field)\n"
        "uint8 KIND_A=1\n"
        "Transform transform\n"
        "  geometry_msgs/Point[] points\n"
        "std_msgs/ColorRGBA[<=3] colors\n"
        "string<=8 short_name\n"
        "float64[9] covariance\n"
    )
    assert msg_dependencies(text, "geometry_msgs") == [
        "geometry_msgs/Point",
        "geometry_msgs/Transform",
        "std_msgs/ColorRGBA",
    ]


def test_bad_or_unknown_type_names() -> None:
    with pytest.raises(ValueError):
        canonical_type_name("JointState")
    with pytest.raises(LookupError):
        ros2msg_schema("no_such_msgs/msg/Nothing")
    assert canonical_type_name("std_msgs/String") == "std_msgs/msg/String"


def test_offered_qos_profiles_yaml_layout_and_round_trip() -> None:
    text = offered_qos_profiles_yaml([TRANSIENT_LOCAL_OFFER])
    assert text == (
        "- history: keep_last\n"
        "  depth: 1\n"
        "  reliability: reliable\n"
        "  durability: transient_local\n"
        "  deadline:\n"
        "    sec: 9223372036\n"
        "    nsec: 854775807\n"
        "  lifespan:\n"
        "    sec: 9223372036\n"
        "    nsec: 854775807\n"
        "  liveliness: automatic\n"
        "  liveliness_lease_duration:\n"
        "    sec: 9223372036\n"
        "    nsec: 854775807\n"
        "  avoid_ros_namespace_conventions: false\n"
    )
    offers = [TRANSIENT_LOCAL_OFFER, QosOffer(history="unknown", depth=0, reliability="best_effort")]
    assert parse_offered_qos_profiles(offered_qos_profiles_yaml(offers)) == offers
    # rosbag2 metadata version <= 8 stored enums as integers
    old = "- history: 1\n  depth: 5\n  reliability: 2\n  durability: 1\n  liveliness: 1\n"
    (offer,) = parse_offered_qos_profiles(old)
    assert (offer.history, offer.reliability, offer.durability) == (
        "keep_last",
        "best_effort",
        "transient_local",
    )


def test_bag_metadata_yaml_has_distro_and_counts() -> None:
    text = bag_metadata_yaml(
        [{"path": "run_0.mcap", "count": 3, "start": 10, "end": 40}],
        [
            {
                "name": "/a",
                "type": "std_msgs/msg/String",
                "qos_yaml": offered_qos_profiles_yaml([QosOffer()]),
                "type_hash": "RIHS01_x",
                "count": 3,
            }
        ],
        "jazzy",
    )
    meta = yaml.safe_load(text)
    assert meta["version"] == 9 and meta["ros_distro"] == "jazzy" and meta["storage_identifier"] == "mcap"
    assert meta["duration"] == {"nanoseconds": 30}
    assert meta["topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"][0]["depth"] == 10
    assert meta["files"][0]["message_count"] == 3
