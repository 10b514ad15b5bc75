"""``ros2 run ppdw_evolve mcap_info logs/run.mcap``: summary of a recording like ``ros2 bag info``.

Works on finished files (read from the summary section) and on unfinished ones (recorder killed:
the complete chunks are scanned). A split recording is given by its output name or any part, an
evolve run's log by its folder. ``--repair`` first makes every unfinished file complete again
(``ppdw_evolve.mcap.repair``: re-indexed with its summary, rewritten atomically) and, for a folder,
writes its rosbag2 ``metadata.yaml`` (``ppdw_evolve.mcap.bag``; what ``ros2 bag reindex`` does), so
``ros2 bag info`` and the ``rosbags`` reader open the folder as one bag.
"""

from __future__ import annotations

import argparse
import datetime as dt
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_evolve.mcap.bag import write_bag_metadata
from ppdw_evolve.mcap.reader import FileInfo, part_paths, scan
from ppdw_evolve.mcap.repair import repair_all

_LOG = logging.getLogger("mcap_info")


def human_size(n_bytes: int) -> str:
    """``1536`` -> ``"1.5 KiB"`` (as ros2 bag info prints sizes)."""
    size = float(n_bytes)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if size < 1024 or unit == "GiB":
            return f"{size:.0f} {unit}" if unit == "B" else f"{size:.1f} {unit}"
        size /= 1024
    return f"{size:.1f} GiB"


def _time(ns: int) -> str:
    stamp = dt.datetime.fromtimestamp(ns / 1e9).astimezone()
    ms = f"{(ns // 1_000_000) % 1000:03d}"
    return f"{stamp.strftime('%b %d %Y %H:%M:%S')}.{ms} ({ns // 1_000_000_000}.{ms})"


def format_info(infos: Sequence[FileInfo]) -> str:
    """The report for the parts of one recording."""
    counts: dict[tuple[str, str, str], int] = {}
    for info in infos:
        for ch in info.channels:
            key = (ch.topic, ch.type_name, ch.message_encoding)
            counts[key] = counts.get(key, 0) + ch.count
    with_msgs = [i for i in infos if i.message_count]
    start = min((i.start_ns for i in with_msgs), default=0)
    end = max((i.end_ns for i in with_msgs), default=0)
    total = sum(i.message_count for i in infos)
    distro = next((i.ros_distro for i in infos if i.ros_distro), "unknown")
    compression = sorted(set().union(*(i.compression for i in infos))) or ["none"]
    label = "Files:"
    lines = [""]
    for info in infos:
        lines.append(f"{label:<19}{info.path}")
        label = ""
    lines += [
        f"{'Bag size:':<19}{human_size(sum(i.size_bytes for i in infos))}",
        f"{'Storage id:':<19}mcap",
        f"{'ROS Distro:':<19}{distro}",
        f"{'Duration:':<19}{(end - start) / 1e9:.3f}s",
        f"{'Start:':<19}{_time(start)}",
        f"{'End:':<19}{_time(end)}",
        f"{'Messages:':<19}{total}",
        f"{'Chunks:':<19}{sum(i.chunk_count for i in infos)} ({', '.join(compression)})",
    ]
    label = "Topic information:"
    for (topic, type_name, encoding), count in counts.items():
        lines.append(
            f"{label:<19}Topic: {topic} | Type: {type_name} | Count: {count} | "
            f"Serialization Format: {encoding}"
        )
        label = ""
    if not counts:
        lines.append(f"{label:<19}(none)")
    unindexed = [i for i in infos if not i.indexed]
    if not unindexed:
        lines.append(f"{'Index:':<19}complete")
    for info in unindexed:
        lines.append(
            f"{'Index:':<19}{info.path.name}: NOT indexed, {info.error}; "
            f"{info.chunk_count} complete chunks read (mcap_info --repair makes it complete)"
        )
    return "\n".join(lines) + "\n"


def main(args: list[str] | None = None) -> None:
    """Entry point; exit code 2 if a file is missing or not MCAP."""
    logging.basicConfig(level=logging.WARNING, format="[%(levelname)s] [%(name)s]: %(message)s")
    parser = argparse.ArgumentParser(prog="mcap_info", description="Summarize MCAP recordings.")
    parser.add_argument(
        "paths", nargs="+", help="MCAP file(s), the output name of a split recording, or a run's log folder"
    )
    parser.add_argument(
        "--repair", action="store_true",
        help="first rewrite unfinished files complete (summary and indexes; an evolve log keeps whole "
        "generations); for a folder, then write its rosbag2 metadata.yaml",
    )  # fmt: skip
    parsed = parser.parse_args(sys.argv[1:] if args is None else args)
    code = 0
    for path in parsed.paths:
        try:
            parts = part_paths(path)
            if parsed.repair:
                for result in repair_all(parts):
                    sys.stdout.write(result.line() + "\n")
                if Path(path).is_dir():
                    sys.stdout.write(f"wrote {write_bag_metadata(path, parts)} ({len(parts)} files)\n")
            infos = [scan(p) for p in parts]
        except (OSError, ValueError) as exc:
            _LOG.error("%s: %s", path, exc)
            code = 2
            continue
        sys.stdout.write(format_info(infos))
    sys.exit(code)


if __name__ == "__main__":
    main()
