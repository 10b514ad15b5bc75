"""A run's results database as committed, append-only chunks, so a long run resumes on a fresh clone.

A paper-budget run takes more compute than one working session has, and a machine keeps no files
between sessions: only what is committed survives. :func:`append` writes the whole generations (and
the sessions and trials) of a database that its archive folder does not hold yet into one new
xz-compressed chunk; :func:`restore` rebuilds the database from the folder, after which the run
resumes as usual. Chunks never change once written, so each commit adds only the new rows.

Folder layout::

    manifest.json        format, the run's ``run`` and ``meta`` rows, and per chunk: file name,
                         SHA-256, row counts, per seed the generations it holds, last session / trial id
    chunk-0001.json.xz   {"tables": {table: {"columns": [...], "rows": [[...], ...]}}}

The restored database holds the same rows as the original (``ResultsStore.content()`` equal, sessions
and trials too). Values round-trip exactly: floats through JSON's shortest repr. No rclpy.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import lzma
import os
import sqlite3
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ppdw_evolve.atomic_file import fsync_dir, write_text_atomic
from ppdw_evolve.store.results import ResultsStore, StoreError

FORMAT = "ppdw-results-archive/1"
MANIFEST = "manifest.json"
GENERATION_TABLES = ("generation", "individual", "ga_state")
"""Tables whose rows belong to one (seed, generation) and are archived whole generations at a time."""
ID_TABLES = ("session", "trial")
"""Tables archived by their increasing ``id``."""
XZ_PRESET = 6


class ArchiveError(StoreError):
    """The archive folder cannot be used as asked (the message says why and what to do)."""


@dataclass(frozen=True)
class AppendOutcome:
    """What :func:`append` did: the chunk written (None if the archive was up to date) and its rows."""

    chunk: Path | None
    generations: int
    individuals: int


def _rows(conn: sqlite3.Connection, sql: str, args: tuple = ()) -> tuple[list[str], list[list[Any]]]:
    cur = conn.execute(sql, args)
    return [d[0] for d in cur.description], [list(r) for r in cur.fetchall()]


def read_manifest(folder: str | Path) -> dict | None:
    """The folder's manifest, or None if it has none yet (ArchiveError if it is not an archive's)."""
    path = Path(folder) / MANIFEST
    if not path.exists():
        return None
    try:
        manifest = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ArchiveError(f"{path}: cannot read the archive manifest: {exc}") from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise ArchiveError(f"{path}: not a {FORMAT} manifest (format {manifest.get('format')!r})")
    return manifest


def archived_generations(manifest: dict | None) -> dict[int, int]:
    """Per seed, the last generation the archive holds (its generations 0..last are all there)."""
    last: dict[int, int] = {}
    for chunk in (manifest or {}).get("chunks", []):
        for seed, (first, end) in chunk["generations"].items():
            seed = int(seed)
            if first != last.get(seed, -1) + 1:
                raise ArchiveError(f"archive chunk {chunk['file']}: seed {seed} starts at {first}, "
                                   f"expected {last.get(seed, -1) + 1}")  # fmt: skip
            last[seed] = end
    return last


def _run_rows(conn: sqlite3.Connection) -> dict:
    run = _rows(conn, "SELECT * FROM run")
    if not run[1]:
        raise ArchiveError("the database holds no run yet: nothing to archive")
    meta = _rows(conn, "SELECT * FROM meta ORDER BY key")
    return {"run": {"columns": run[0], "rows": run[1]}, "meta": {"columns": meta[0], "rows": meta[1]}}


def _last_id(manifest: dict | None, table: str) -> int:
    return max((c["last_id"][table] for c in (manifest or {}).get("chunks", [])), default=0)


def append(db: str | Path, folder: str | Path, preset: int = XZ_PRESET) -> AppendOutcome:
    """Write what ``db`` holds beyond the archive in ``folder`` as its next chunk (a new folder starts
    an archive). Reads one snapshot, so a run may be writing the database meanwhile. ArchiveError if
    the folder archives another run, or the database lacks generations the archive holds."""
    folder = Path(folder)
    manifest = read_manifest(folder)
    if not Path(db).exists():
        raise ArchiveError(f"{db} does not exist")
    with contextlib.closing(ResultsStore.open_readonly(db)) as store, store.read_snapshot() as conn:
        head = _run_rows(conn)
        if manifest is not None and manifest["run"] != head["run"]:
            raise ArchiveError(
                f"{folder} archives another run (started {manifest['run']['rows'][0][-1]}); "
                f"{db} started {head['run']['rows'][0][-1]}: use another folder"
            )
        done = archived_generations(manifest)
        in_db = dict(conn.execute("SELECT seed, MAX(generation) FROM generation GROUP BY seed").fetchall())
        for seed, last in done.items():
            if in_db.get(seed, -1) < last:
                raise ArchiveError(f"{db} holds seed {seed} to generation {in_db.get(seed)}, the archive to "
                                   f"{last}: restore the archive instead of archiving this database")  # fmt: skip
        ranges = {str(s): [done.get(s, -1) + 1, g] for s, g in sorted(in_db.items()) if g > done.get(s, -1)}
        tables: dict[str, dict] = {}
        for table in GENERATION_TABLES:
            order = "generation, idx" if table == "individual" else "generation"
            blocks = [_rows(conn, f"SELECT * FROM {table} WHERE seed=? AND generation BETWEEN ? AND ? "
                            f"ORDER BY {order}", (int(seed), first, last))
                      for seed, (first, last) in ranges.items()]  # fmt: skip
            rows = [row for _, block in blocks for row in block]
            if rows:
                tables[table] = {"columns": blocks[0][0], "rows": rows}
        present = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        last_id = {}
        for table in ID_TABLES:
            since = _last_id(manifest, table)
            columns, rows = (_rows(conn, f"SELECT * FROM {table} WHERE id>? ORDER BY id", (since,))
                             if table in present else ([], []))  # fmt: skip
            if rows:
                tables[table] = {"columns": columns, "rows": rows}
            last_id[table] = rows[-1][columns.index("id")] if rows else since
    if not tables:
        return AppendOutcome(None, 0, 0)
    chunks = list((manifest or {}).get("chunks", []))
    name = f"chunk-{len(chunks) + 1:04d}.json.xz"
    payload = lzma.compress(json.dumps({"tables": tables}, separators=(",", ":")).encode(), preset=preset)
    folder.mkdir(parents=True, exist_ok=True)
    _write_bytes_atomic(folder / name, payload)
    counts = {t: len(v["rows"]) for t, v in tables.items()}
    chunks.append({"file": name, "sha256": hashlib.sha256(payload).hexdigest(), "rows": counts,
                   "generations": ranges, "last_id": last_id})  # fmt: skip
    new_manifest = {"format": FORMAT, **head, "chunks": chunks}
    write_text_atomic(folder / MANIFEST, json.dumps(new_manifest, indent=1, sort_keys=True) + "\n")
    return AppendOutcome(folder / name, counts.get("generation", 0), counts.get("individual", 0))


def _write_bytes_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fsync_dir(path.parent)


def _chunk_bytes(folder: Path, chunk: dict) -> bytes:
    """The chunk file's bytes, checked against the manifest's SHA-256."""
    path = folder / chunk["file"]
    try:
        payload = path.read_bytes()
    except OSError as exc:
        raise ArchiveError(f"archive chunk {path} cannot be read: {exc}") from None
    if hashlib.sha256(payload).hexdigest() != chunk["sha256"]:
        raise ArchiveError(f"archive chunk {path} does not match its SHA-256 in {MANIFEST}: it was changed "
                           "or cut short (check it out again from git)")  # fmt: skip
    return payload


def _load_chunk(folder: Path, chunk: dict) -> dict:
    path = folder / chunk["file"]
    try:
        tables = json.loads(lzma.decompress(_chunk_bytes(folder, chunk)))["tables"]
    except (lzma.LZMAError, ValueError, KeyError) as exc:
        raise ArchiveError(f"archive chunk {path} cannot be decoded: {exc}") from None
    for table, count in chunk["rows"].items():
        if len(tables.get(table, {}).get("rows", ())) != count:
            raise ArchiveError(f"archive chunk {path}: {table} holds a different row count than its manifest")
    return tables


def _insert(conn: sqlite3.Connection, table: str, block: dict) -> None:
    cols = block["columns"]
    marks = ", ".join("?" * len(cols))
    conn.executemany(f"INSERT INTO {table} ({', '.join(cols)}) VALUES ({marks})", block["rows"])


def restore(folder: str | Path, db: str | Path) -> int:
    """Rebuild the archived run as the database ``db`` (which must not exist); returns the generations
    restored. Every chunk is checked against its SHA-256 before anything is written; the database
    appears only whole (built beside it, then renamed)."""
    folder, db = Path(folder), Path(db)
    manifest = read_manifest(folder)
    if manifest is None:
        raise ArchiveError(f"{folder} holds no {MANIFEST}: nothing to restore")
    if db.exists():
        raise ArchiveError(f"{db} exists: restore into a new path (or resume that database)")
    archived_generations(manifest)  # the chunks' generations follow each other
    for chunk in manifest["chunks"]:
        _chunk_bytes(folder, chunk)  # all checked before anything is written
    tmp = db.with_name(f".{db.name}.restoring")
    tmp.unlink(missing_ok=True)
    ResultsStore.create_empty(tmp)
    conn = sqlite3.connect(str(tmp), isolation_level=None)
    try:
        conn.execute("BEGIN IMMEDIATE")
        conn.execute("DELETE FROM meta")
        for table in ("meta", "run"):
            _insert(conn, table, manifest[table])
        generations = 0
        for chunk in manifest["chunks"]:
            tables = _load_chunk(folder, chunk)
            for table in (*GENERATION_TABLES, *ID_TABLES):
                if table in tables:
                    _insert(conn, table, tables[table])
            generations += len(tables.get("generation", {}).get("rows", ()))
        conn.execute("COMMIT")
        conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    except BaseException:
        conn.close()
        tmp.unlink(missing_ok=True)
        raise
    conn.close()
    for suffix in ("-wal", "-shm"):
        Path(f"{tmp}{suffix}").unlink(missing_ok=True)
    os.replace(tmp, db)
    fsync_dir(db.parent)
    return generations


@contextlib.contextmanager
def database_or_restored(db: str | Path | None, folder: str | Path | None) -> Iterator[Path]:
    """The run's database ``db`` if given (it must exist; it may be in progress), else ``folder``'s
    archive restored into a temporary database that is removed on exit. Raises StoreError."""
    if (db is None) == (folder is None):
        raise StoreError("give the run's database or its archive folder, not both or neither")
    if db is not None:
        if not Path(db).is_file():
            raise StoreError(f"{db}: no such database")
        yield Path(db)
        return
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "restored.sqlite"
        restore(folder, copy)
        yield copy
