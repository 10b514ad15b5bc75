"""The results database's tables, the SQL that migrates an older schema, and the version check that
applies it (store/results.py opens and writes the database).

Tables (schema version :data:`SCHEMA_VERSION`, kept in ``meta``):

* ``run`` (one row): config name, body, config source path, full config JSON, code version, start time.
* ``session``: one row per open for writing (new or resume) with its code version and time.
* ``generation``: per (seed, generation): best/mean/worst fitness (m), evaluations run, wall time (s).
* ``individual``: per (seed, generation, idx): loci JSON, parent index and copy flag, the main result
  columns (fitness, distance_m, energy_paper_j, ...), and the whole result dict as JSON.
* ``ga_state``: per (seed, generation): JSON the GA needs to check a resume (digest of the next
  population).
* ``trial`` (schema 2): measured runs of a built walker (``trial`` CLI): seed, the walker it was
  (generation, index of that seed's best when recorded), distance (m), duration (s), notes, time.
  A schema-1 database opens as it is for reading (no trials) and gains the table when opened for
  writing (:data:`MIGRATIONS`).
"""

from __future__ import annotations

import contextlib
import logging
import sqlite3
from collections.abc import Iterator
from pathlib import Path

from ppdw_evolve.store.errors import SchemaError

log = logging.getLogger(__name__)

SCHEMA_VERSION = 2
RESULT_COLUMNS = (
    "fitness",
    "distance_m",
    "energy_paper_j",
    "efficiency_paper_j_per_m",
    "mechanical_energy_j",
    "cost_of_transport",
    "walking_cycle_s",
    "angular_velocity_rad_s",
    "terminated",
    "sim_time_s",
)
"""Result keys that also get their own column in ``individual`` (all keys are in ``result`` JSON)."""
VOLATILE_COLUMNS = {"run": ("started_at",), "generation": ("wall_time_s", "committed_at")}
"""Columns that legitimately differ between an uninterrupted and a resumed run."""

SCHEMA_SQL = f"""
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE run (
    id INTEGER PRIMARY KEY CHECK (id = 1), config_name TEXT NOT NULL, body TEXT, config_source TEXT,
    config_json TEXT NOT NULL, code_version TEXT NOT NULL, started_at TEXT NOT NULL);
CREATE TABLE session (
    id INTEGER PRIMARY KEY AUTOINCREMENT, mode TEXT NOT NULL, code_version TEXT NOT NULL,
    started_at TEXT NOT NULL);
CREATE TABLE generation (
    seed INTEGER NOT NULL, generation INTEGER NOT NULL, best_fitness REAL NOT NULL,
    mean_fitness REAL NOT NULL, worst_fitness REAL NOT NULL, evals INTEGER NOT NULL,
    wall_time_s REAL, committed_at TEXT NOT NULL, PRIMARY KEY (seed, generation));
CREATE TABLE individual (
    seed INTEGER NOT NULL, generation INTEGER NOT NULL, idx INTEGER NOT NULL, parent INTEGER,
    copied INTEGER, loci TEXT NOT NULL, {", ".join(c + (" TEXT" if c == "terminated" else " REAL") for c in RESULT_COLUMNS)},
    result TEXT NOT NULL, PRIMARY KEY (seed, generation, idx));
CREATE TABLE ga_state (
    seed INTEGER NOT NULL, generation INTEGER NOT NULL, state TEXT NOT NULL,
    PRIMARY KEY (seed, generation));
"""
TRIAL_TABLE_SQL = """
CREATE TABLE trial (
    id INTEGER PRIMARY KEY AUTOINCREMENT, seed INTEGER NOT NULL, generation INTEGER NOT NULL,
    idx INTEGER NOT NULL, distance_m REAL NOT NULL, seconds REAL NOT NULL, notes TEXT NOT NULL,
    recorded_at TEXT NOT NULL);
"""
SCHEMA_SQL += TRIAL_TABLE_SQL
MIGRATIONS = {1: TRIAL_TABLE_SQL}
"""SQL that takes a database from schema version N to N + 1."""


@contextlib.contextmanager
def transaction(conn: sqlite3.Connection) -> Iterator[None]:
    """BEGIN IMMEDIATE ... COMMIT on ``conn`` (opened with isolation_level=None), or ROLLBACK on any exception."""
    conn.execute("BEGIN IMMEDIATE")
    try:
        yield
    except BaseException:
        conn.execute("ROLLBACK")
        raise
    conn.execute("COMMIT")


def create_tables(conn: sqlite3.Connection) -> None:
    """Write this schema's tables and version into the empty database behind ``conn``."""
    conn.executescript(
        f"BEGIN IMMEDIATE;{SCHEMA_SQL}INSERT INTO meta VALUES ('schema_version', '{SCHEMA_VERSION}');COMMIT;"
    )


def checked_version(conn: sqlite3.Connection, path: Path, *, readonly: bool, allow_empty: bool) -> int | None:
    """The schema version of the database behind ``conn`` (``path`` names it in messages), after
    migrating an older one to :data:`SCHEMA_VERSION` unless ``readonly``; None for an empty database
    (only if ``allow_empty``). SchemaError for a file that is not a results database of a known version.
    """
    try:
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    except sqlite3.DatabaseError as exc:
        raise SchemaError(f"{path} is not an SQLite database: {exc}") from exc
    if not tables and allow_empty:
        return None
    if "meta" not in tables:
        raise SchemaError(f"{path} is not a ppdw results database (no meta table)")
    row = conn.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()
    known = [str(v) for v in range(1, SCHEMA_VERSION + 1)]
    if row is None or row[0] not in known:
        found = "none" if row is None else row[0]
        raise SchemaError(
            f"{path} has results schema version {found}; this ppdw_evolve reads versions "
            f"1-{SCHEMA_VERSION} (use the matching ppdw version, or start a new database)"
        )
    version = int(row[0])
    if version < SCHEMA_VERSION and not readonly:
        with transaction(conn):
            for v in range(version, SCHEMA_VERSION):
                for statement in MIGRATIONS[v].split(";"):
                    if statement.strip():
                        conn.execute(statement)
            conn.execute("UPDATE meta SET value=? WHERE key='schema_version'", (str(SCHEMA_VERSION),))
        log.info("results database %s: schema %d -> %d", path, version, SCHEMA_VERSION)
        version = SCHEMA_VERSION
    return version
