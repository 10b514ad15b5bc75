"""Results that survive a crash: one SQLite database (WAL) per evolution run.

The tables are described in store/schema.py.

Each generation (its individuals, generation row and GA state) is committed in one transaction, so a
crash at any moment leaves only whole generations. Open with :meth:`ResultsStore.create` (refuses a
database that already holds a run), :meth:`ResultsStore.resume` (the stored config must equal the
requested one), :meth:`ResultsStore.open_for_run` (either, from a ``resume`` flag) or
:meth:`ResultsStore.open_readonly`.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import json
import logging
import math
import sqlite3
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ppdw_evolve.store.errors import (
    ConfigMismatchError,
    SchemaError,
    StoreError,
    StoreExistsError,
    StoreLockedError,
)
from ppdw_evolve.store.queries import ResultsQueries
from ppdw_evolve.store.run_config import code_version, config_diff, config_payload, with_new_defaults
from ppdw_evolve.store.run_lock import RunLock, RunLockedError
from ppdw_evolve.store.schema import (
    RESULT_COLUMNS,
    SCHEMA_VERSION,
    checked_version,
    create_tables,
    transaction,
)

__all__ = [  # the names the rest of ppdw imports from here
    "RESULT_COLUMNS",
    "SCHEMA_VERSION",
    "ConfigMismatchError",
    "ResultsStore",
    "SchemaError",
    "StoreError",
    "StoreExistsError",
    "StoreLockedError",
    "code_version",
]

log = logging.getLogger(__name__)


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds")


def _num(value: Any) -> Any:
    """A result value for an SQL column: numbers as float (NaN becomes NULL), strings/None as is."""
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, bool):
        return float(value)
    x = float(value)
    return None if math.isnan(x) else x


def _lock_run(path: Path) -> RunLock:
    """The run's writer lock (StoreLockedError if another process holds it)."""
    if path.parent and not path.parent.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
    try:
        return RunLock(path)
    except RunLockedError as exc:
        raise StoreLockedError(str(exc)) from None


class ResultsStore(ResultsQueries):
    """One results database; use the ``create`` / ``resume`` / ``open_readonly`` constructors."""

    def __init__(self, path: Path, conn: sqlite3.Connection, readonly: bool) -> None:
        """Wrap an open connection (use the class-method constructors instead)."""
        self.path = path
        self.readonly = readonly
        self._conn = conn
        self._lock: RunLock | None = None  # held by a run's writer (create / resume)

    # --------------------------------------------------------------------------- opening
    @classmethod
    def create(cls, path: str | Path, config: Any) -> ResultsStore:
        """A new run in ``path``; refuses (StoreExistsError) if the database already holds a run, and
        (StoreLockedError) while another process's run writes it."""
        lock = _lock_run(Path(path))
        try:
            store = cls._open_rw(Path(path))
        except BaseException:
            lock.release()
            raise
        store._lock = lock
        if store._has_run():
            info = store.run_info()
            n = store._conn.execute("SELECT COUNT(*) FROM generation").fetchone()[0]
            store.close()
            raise StoreExistsError(
                f"{path} already holds run '{info['config_name']}' (started {info['started_at']}, "
                f"{n} generations committed); resume it (resume:=true) or choose another db"
            )
        payload = config_payload(config)
        name, body, source = (
            payload.get(k, getattr(config, k, None)) for k in ("name", "body", "source_path")
        )
        version, now = code_version(), _now()
        row = (str(name), body, None if source is None else str(source), json.dumps(payload, sort_keys=True))
        with store._transaction():
            store._conn.execute("INSERT INTO run VALUES (1, ?, ?, ?, ?, ?, ?)", (*row, version, now))
            store._conn.execute(
                "INSERT INTO session (mode, code_version, started_at) VALUES ('new', ?, ?)", (version, now)
            )
        log.info("results database %s: new run '%s' (%s)", path, name, version)
        return store

    @classmethod
    def resume(cls, path: str | Path, config: Any) -> ResultsStore:
        """Continue the run in ``path``; ConfigMismatchError unless its config equals ``config``."""
        path = Path(path)
        if not path.exists():
            raise StoreError(f"cannot resume: {path} does not exist")
        lock = _lock_run(path)
        try:
            store = cls._open_rw(path)
        except BaseException:
            lock.release()
            raise
        store._lock = lock
        if not store._has_run():
            store.close()
            raise StoreError(f"cannot resume: {path} holds no run")
        requested = config_payload(config)
        diffs = config_diff(with_new_defaults(store.config_dict(), requested), requested)
        if diffs:
            store.close()
            raise ConfigMismatchError(
                f"cannot resume {path}: the requested config differs from the stored one in "
                + "; ".join(diffs[:10])
                + (f" and {len(diffs) - 10} more" if len(diffs) > 10 else "")
            )
        with store._transaction():
            store._conn.execute(
                "INSERT INTO session (mode, code_version, started_at) VALUES ('resume', ?, ?)",
                (code_version(), _now()),
            )
        log.info("results database %s: resuming run '%s'", path, store.run_info()["config_name"])
        return store

    @classmethod
    def open_for_run(cls, path: str | Path, config: Any, resume: bool) -> ResultsStore:
        """``resume`` if asked and there is a run to resume, else ``create`` (which refuses an existing run).

        With ``resume`` and no run yet (no file, or killed before the run row was written) a new run starts.
        """
        if resume and Path(path).exists():
            with contextlib.closing(cls._open_rw(Path(path))) as probe:
                has_run = probe._has_run()
            if has_run:
                return cls.resume(path, config)
        if resume:
            log.info("results database %s: nothing to resume, starting a new run", path)
        return cls.create(path, config)

    @classmethod
    def open_readonly(cls, path: str | Path) -> ResultsStore:
        """Open for reading (reports, export); StoreError if missing or not a results database."""
        path = Path(path)
        if not path.is_file():
            raise StoreError(f"results database {path} does not exist")
        conn = sqlite3.connect(f"file:{path.resolve()}?mode=ro", uri=True)
        store = cls(path, conn, readonly=True)
        store._check_schema(allow_empty=False)
        if not store._has_run():
            store.close()
            raise StoreError(f"{path} holds no run")
        return store

    @classmethod
    def open_for_trials(cls, path: str | Path) -> ResultsStore:
        """Open an existing run's database to add trials (migrating a schema-1 file); StoreError if
        missing or holding no run."""
        path = Path(path)
        if not path.is_file():
            raise StoreError(f"results database {path} does not exist")
        store = cls._open_rw(path)
        if not store._has_run():
            store.close()
            raise StoreError(f"{path} holds no run")
        return store

    @classmethod
    def create_empty(cls, path: str | Path) -> None:
        """Write an empty results database of this schema at ``path`` (no run, no lock kept): the
        starting point of store/archive.py's restore."""
        cls._open_rw(Path(path)).close()

    @classmethod
    def _open_rw(cls, path: Path) -> ResultsStore:
        if path.parent and not path.parent.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
        conn = sqlite3.connect(str(path), timeout=30.0, isolation_level=None)
        store = cls(path, conn, readonly=False)
        try:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=FULL")
            if store._check_schema(allow_empty=True) is None:
                create_tables(conn)
        except BaseException:
            conn.close()
            raise
        return store

    def _check_schema(self, allow_empty: bool) -> int | None:
        """The schema version (migrating an older one when writable); None for an empty database (only
        if ``allow_empty``). Closes the store and raises SchemaError for a file it cannot read."""
        try:
            return checked_version(self._conn, self.path, readonly=self.readonly, allow_empty=allow_empty)
        except BaseException:
            self.close()
            raise

    def _transaction(self) -> contextlib.AbstractContextManager[None]:
        """BEGIN IMMEDIATE ... COMMIT, or ROLLBACK on any exception."""
        return transaction(self._conn)

    def _has_run(self) -> bool:
        return self._conn.execute("SELECT COUNT(*) FROM run").fetchone()[0] > 0

    def close(self) -> None:
        """Close the connection and give up the run's lock (idempotent)."""
        self._conn.close()
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    def __enter__(self) -> ResultsStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # --------------------------------------------------------------------------- writing
    def commit_generation(
        self,
        seed: int,
        generation: int,
        loci: np.ndarray,
        results: Sequence[dict],
        *,
        parents: Sequence[int] | None = None,
        copied: Sequence[bool] | None = None,
        ga_state: dict | None = None,
        evals: int | None = None,
        wall_time_s: float | None = None,
    ) -> None:
        """Write one whole generation of one seed atomically (all rows or none).

        ``generation`` must follow the seed's last committed one (0 for a new seed).
        """
        if self.readonly:
            raise StoreError(f"{self.path} is open read-only")
        loci = np.asarray(loci, dtype=np.float64)
        if loci.ndim != 2 or loci.shape[0] != len(results):
            raise ValueError(f"commit_generation: {loci.shape} loci for {len(results)} results")
        fitness = np.array([float(r["fitness"]) for r in results])
        conn = self._conn
        with self._transaction():
            last = self.last_generation(seed)
            expected = 0 if last is None else last + 1
            if generation != expected:
                raise StoreError(f"seed {seed}: committing generation {generation}, expected {expected}")
            rows = [
                (seed, generation, i, None if parents is None else int(parents[i]),
                 None if copied is None else int(bool(copied[i])), json.dumps(genome.tolist()),
                 *(_num(res.get(c)) for c in RESULT_COLUMNS), json.dumps(res, sort_keys=True))
                for i, (genome, res) in enumerate(zip(loci, results, strict=True))
            ]  # fmt: skip
            marks = ", ".join("?" * (6 + len(RESULT_COLUMNS) + 1))
            conn.executemany(f"INSERT INTO individual VALUES ({marks})", rows)
            stats = (float(fitness.max()), float(fitness.mean()), float(fitness.min()))
            n_evals = len(results) if evals is None else int(evals)
            conn.execute(
                "INSERT INTO generation VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                (seed, generation, *stats, n_evals, wall_time_s, _now()),
            )
            if ga_state is not None:
                conn.execute(
                    "INSERT INTO ga_state VALUES (?, ?, ?)",
                    (seed, generation, json.dumps(ga_state, sort_keys=True)),
                )

    # --------------------------------------------------------------------------- trials
    def add_trial(self, seed: int, distance_m: float, seconds: float, notes: str = "") -> dict:
        """Store a measured run of seed's built walker (its best so far); StoreError for bad input."""
        if not math.isfinite(distance_m):
            raise StoreError(f"--distance-m must be a finite number (m), got {distance_m}")
        if not (math.isfinite(seconds) and seconds > 0):
            raise StoreError(f"--seconds must be a positive number (s), got {seconds}")
        best = self.best_individual(seed)
        if best is None:
            raise StoreError(
                f"{self.path} has no committed generation for seed {seed} (it has {self.seeds()})"
            )
        row = (seed, best["generation"], best["index"], float(distance_m), float(seconds), str(notes), _now())
        with self._transaction():
            self._conn.execute(
                "INSERT INTO trial (seed, generation, idx, distance_m, seconds, notes, recorded_at) "
                "VALUES (?, ?, ?, ?, ?, ?, ?)",
                row,
            )
        return dict(
            zip(
                ("seed", "generation", "index", "distance_m", "seconds", "notes", "recorded_at"),
                row,
                strict=True,
            )
        )
