"""An export folder belongs to one run, and each seed's files in it come from one export.

The rule of the run's log folders (:mod:`ppdw_evolve.mcap.run_recorder`), for exports: a folder
of ``best_seed<N>.*`` files (genome, bridge params, build plan) holds ``ppdw_export.json``, the
run it belongs to (config name, the run's start from its database, a hash of the run's stored
config, the database path) and the files each seed's last export wrote. An export of another run
(or of a folder holding ``best_seed`` files without that record) is refused, before anything is
written, with the fix in one line. An export of the same run (a resume, ``export --servo`` after
``evolve``) writes its files into a hidden staging folder first, then moves them in; for each seed
it exports, if the seed's genome changed (a resumed run found a better walker), every older
``best_seed<N>.*`` file of that seed it did not write again is removed: the seed's whole set is
replaced, so a genome never sits beside another genome's params file or build plan. With the
genome unchanged the seed's other files still fit it and stay (``--servo maestro``, then
``--servo ssc32``: both params files). Seeds it does not export keep their files. No rclpy.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import hashlib
import json
import os
import re
import shutil
from collections.abc import Iterator
from pathlib import Path

from ppdw_evolve.atomic_file import write_text_atomic
from ppdw_evolve.store.results import StoreError

MARKER = "ppdw_export.json"
STAGING = ".ppdw_export.partial"
SEED_FILE = re.compile(r"^best_seed(\d+)\.")
IDENTITY_KEYS = ("config_name", "run_started_at", "config_sha256")
"""What makes two exports the same run (the database path may differ: a moved or copied db)."""


class ExportFolderError(StoreError):
    """The export folder belongs to another run; the message says the fix."""


def run_identity(run_info: dict, database: str | Path) -> dict[str, str]:
    """The identity of a run (``ResultsStore.run_info()``) that its export folder records."""
    config = json.dumps(run_info["config"], sort_keys=True).encode()
    return {
        "config_name": str(run_info["config_name"]),
        "run_started_at": str(run_info["started_at"]),
        "config_sha256": hashlib.sha256(config).hexdigest(),
        "database": str(database),
    }


def read_marker(folder: str | Path) -> dict | None:
    """The folder's ``ppdw_export.json``, or None if it has none (an unreadable one counts as none)."""
    try:
        doc = json.loads((Path(folder) / MARKER).read_text())
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) else None


def seed_files(folder: Path) -> dict[int, list[str]]:
    """The ``best_seed<N>.*`` files in ``folder`` by seed."""
    out: dict[int, list[str]] = {}
    if folder.is_dir():
        for p in sorted(folder.iterdir()):
            if p.is_file() and (m := SEED_FILE.match(p.name)):
                out.setdefault(int(m.group(1)), []).append(p.name)
    return out


def check_export_folder(folder: str | Path, identity: dict[str, str] | None, option: str) -> str | None:
    """Why ``folder`` cannot take this run's export, or None. ``identity``: the run's
    (:func:`run_identity`), None for a new run (whose database does not exist yet: the folder must
    hold no export); ``option`` names the setting that picks another folder (``export_dir:=DIR``)."""
    root = Path(folder)
    marker = read_marker(root)
    fix = f"export elsewhere ({option}) or delete {root}"
    if marker is None:
        files = seed_files(root)
        if not files:
            return None
        count = sum(len(v) for v in files.values())
        return (f"{root} holds {count} best_seed files of an unknown run (no {MARKER}: written by "
                f"hand or by an earlier version); {fix}")  # fmt: skip
    if identity is not None and all(marker.get(k) == identity[k] for k in IDENTITY_KEYS):
        return None
    return (f"{root} holds the export of another run ({marker.get('config_name', '?')}, started "
            f"{marker.get('run_started_at', '?')}, database {marker.get('database', '?')}); {fix}")  # fmt: skip


@contextlib.contextmanager
def export_set(folder: str | Path, identity: dict[str, str], seeds: list[int], option: str) -> Iterator[Path]:
    """Write one export of ``seeds`` into ``folder``: yields a staging folder to write the files in
    (named ``best_seed<N>.*``), then records the run and the sets in ``ppdw_export.json``, moves
    the files in and removes the stale ones (see the module docstring). ExportFolderError (nothing
    written) if the folder is another run's; on an error inside the block the folder is left as it
    was. A kill during the moves leaves a mix that the run's next export replaces."""
    root = Path(folder)
    problem = check_export_folder(root, identity, option)
    if problem:
        raise ExportFolderError(problem)
    root.mkdir(parents=True, exist_ok=True)
    staging = root / STAGING
    shutil.rmtree(staging, ignore_errors=True)  # a leftover of an export that was killed
    staging.mkdir()
    try:
        yield staging
        _commit(root, staging, identity, seeds)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _commit(root: Path, staging: Path, identity: dict[str, str], seeds: list[int]) -> None:
    new = seed_files(staging)
    stray = sorted(set(new) - set(seeds)) + sorted(
        p.name for p in staging.iterdir() if not SEED_FILE.match(p.name)
    )
    if stray:
        raise StoreError(f"export wrote files of no exported seed: {stray}")
    old = seed_files(root)
    stale: list[str] = []
    sets: dict[int, list[str]] = {}
    for seed in seeds:
        written = new.get(seed, [])
        others = [n for n in old.get(seed, []) if n not in written]
        if _same_genome(root, staging, seed):
            sets[seed] = sorted(written + others)  # same walker: its other files still fit it
        else:
            sets[seed], stale = sorted(written), stale + others
    marker = read_marker(root) or {}
    files = {str(k): v for k, v in (marker.get("files") or {}).items() if int(k) not in seeds}
    files.update({str(s): names for s, names in sets.items()})
    doc = {**identity, "exported_at": dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds"),
           "files": dict(sorted(files.items(), key=lambda kv: int(kv[0])))}  # fmt: skip
    write_text_atomic(root / MARKER, json.dumps(doc, indent=2) + "\n")  # the folder is this run's first
    for names in new.values():
        for name in names:
            os.replace(staging / name, root / name)
    for name in stale:
        (root / name).unlink(missing_ok=True)


def _same_genome(root: Path, staging: Path, seed: int) -> bool:
    """True if the seed's genome file in ``root`` is byte-identical to the new one."""
    name = f"best_seed{seed}.json"
    try:
        return (root / name).read_bytes() == (staging / name).read_bytes()
    except OSError:
        return False
