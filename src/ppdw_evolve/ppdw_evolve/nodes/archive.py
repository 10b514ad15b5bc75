"""``ros2 run ppdw_evolve archive {append,restore,show}``: a run's results database as committed,
append-only chunks (store/archive.py), so a run longer than a working session resumes on a fresh clone.

* ``append --db DB --dir DIR``: write what DB holds beyond the archive as its next chunk (safe while the
  run writes DB); commit the new chunk and manifest.
* ``restore --dir DIR --db DB``: rebuild the database (DB must not exist), then resume the run on it.
* ``show --dir DIR``: per seed, the generations the archive holds. No ROS needed.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from ppdw_evolve.store import archive
from ppdw_evolve.store.results import StoreError


def _show(folder: Path) -> str:
    manifest = archive.read_manifest(folder)
    if manifest is None:
        return f"{folder}: no archive yet"
    last = archive.archived_generations(manifest)
    size = sum(
        (folder / c["file"]).stat().st_size for c in manifest["chunks"] if (folder / c["file"]).exists()
    )
    ends = sorted(set(last.values()))
    spread = f"generations 0-{ends[0]}" + (f" to 0-{ends[-1]}" if len(ends) > 1 else "")
    rows = sum(c["rows"].get("individual", 0) for c in manifest["chunks"])
    return (f"{folder}: {len(manifest['chunks'])} chunks, {size / 1e6:.1f} MB, {len(last)} seeds at {spread}, "
            f"{rows} individuals")  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; returns the exit status (0 ok, 2 bad archive, database or arguments)."""
    parser = argparse.ArgumentParser(prog="archive", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name, text in (("append", "archive what DB holds beyond DIR"), ("restore", "rebuild DB from DIR")):
        p = sub.add_parser(name, help=text)
        p.add_argument("--db", required=True, help="the run's SQLite results database")
        p.add_argument("--dir", required=True, help="the archive folder (e.g. results/archive/<run>)")
    sub.add_parser("show", help="what the archive holds").add_argument("--dir", required=True)
    args = parser.parse_args(argv)
    folder = Path(args.dir)
    try:
        if args.command == "append":
            out = archive.append(args.db, folder)
            if out.chunk is None:
                print(f"archive: {folder} already holds everything in {args.db}")
            else:
                size = out.chunk.stat().st_size / 1e6
                print(f"archive: {out.chunk} ({out.generations} generations, {out.individuals} individuals, "
                      f"{size:.1f} MB)")  # fmt: skip
        elif args.command == "restore":
            n = archive.restore(folder, args.db)
            print(f"archive: restored {args.db} from {folder} ({n} generations); resume the run on it")
        print(_show(folder))
    except (OSError, StoreError) as exc:
        print(f"archive: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
