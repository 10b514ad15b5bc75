"""Read a log folder as a rosbag2 bag with an independent reader (``rosbags`` and its Jazzy
typestore), and count the same messages from the files' own MCAP statistics (the ``mcap``
library's summary), for the bag tests."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import yaml
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def read_bag(folder: Path) -> tuple[Counter[str], int, list[str]]:
    """Messages per topic decoded by ``rosbags`` (every message deserialized), the bag's own
    message count, and the files its ``metadata.yaml`` lists."""
    decoded: Counter[str] = Counter()
    with AnyReader([folder], default_typestore=TYPESTORE) as reader:
        for connection, _, raw in reader.messages():
            reader.deserialize(raw, connection.msgtype)
            decoded[connection.topic] += 1
        count = reader.message_count
    meta = yaml.safe_load((folder / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return decoded, count, list(meta["relative_file_paths"])


def statistics_counts(files: list[Path]) -> Counter[str]:
    """Messages per topic from each file's MCAP summary statistics, summed over the files."""
    counts: Counter[str] = Counter()
    for path in files:
        with open(path, "rb") as fh:
            summary = make_reader(fh).get_summary()
        assert summary is not None and summary.statistics is not None, f"{path} has no summary"
        for channel_id, n in summary.statistics.channel_message_counts.items():
            counts[summary.channels[channel_id].topic] += n
    return counts
