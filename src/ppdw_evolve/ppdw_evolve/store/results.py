"""Results that survive a crash: one SQLite database (WAL) per evolution run.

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
import subprocess
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ppdw_evolve.store.run_lock import RunLock, RunLockedError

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
IGNORED_CONFIG_KEYS = frozenset({"source_path"})
"""Config keys not compared on resume (where the YAML file lives is not what the experiment is)."""
VOLATILE_COLUMNS = {"run": ("started_at",), "generation": ("wall_time_s", "committed_at")}
"""Columns that legitimately differ between an uninterrupted and a resumed run."""

_SCHEMA = f"""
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
_TRIAL_TABLE = """
CREATE TABLE trial (
    id INTEGER PRIMARY KEY AUTOINCREMENT, seed INTEGER NOT NULL, generation INTEGER NOT NULL,
    idx INTEGER NOT NULL, distance_m REAL NOT NULL, seconds REAL NOT NULL, notes TEXT NOT NULL,
    recorded_at TEXT NOT NULL);
"""
_SCHEMA += _TRIAL_TABLE
MIGRATIONS = {1: _TRIAL_TABLE}
"""SQL that takes a database from schema version N to N + 1."""


class StoreError(Exception):
    """A results database cannot be used as asked (the message says why and what to do)."""


class StoreExistsError(StoreError):
    """The database already holds a run and resume was not requested."""


class ConfigMismatchError(StoreError):
    """Resume was requested with a config different from the stored one."""


class StoreLockedError(StoreError):
    """Another process's run is writing the database (store/run_lock.py)."""


class SchemaError(StoreError):
    """The file is not a ppdw results database of this schema version."""


def code_version() -> str:
    """``git describe --always --dirty --tags`` of this source tree, else the package version."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "describe", "--always", "--dirty", "--tags"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        )
        if out.stdout.strip():
            return "git:" + out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    try:
        from importlib.metadata import version

        return "ppdw_evolve " + version("ppdw_evolve")
    except Exception:  # noqa: BLE001 - any metadata failure means "unknown"
        return "unknown"


def config_payload(config: Any) -> dict:
    """The JSON-safe config dict of an ExperimentConfig (``to_dict()``) or of a plain dict."""
    d = config if isinstance(config, dict) else config.to_dict()
    return json.loads(json.dumps(d, sort_keys=True))


def _diff(a: Any, b: Any, path: str = "") -> list[str]:
    """Dotted paths where two JSON values differ (ignoring :data:`IGNORED_CONFIG_KEYS` at top level)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[str] = []
        for key in sorted(set(a) | set(b)):
            if not path and key in IGNORED_CONFIG_KEYS:
                continue
            sub = f"{path}.{key}" if path else str(key)
            if key not in a or key not in b:
                out.append(
                    f"{sub} (stored {a.get(key, '<missing>')!r}, requested {b.get(key, '<missing>')!r})"
                )
            else:
                out.extend(_diff(a[key], b[key], sub))
        return out
    return [] if a == b else [f"{path} (stored {a!r}, requested {b!r})"]


def _with_new_defaults(stored: dict, requested: dict) -> dict:
    """The stored config with the keys it lacks but the requested one has (keys added to
    ExperimentConfig since it was written, e.g. ``actuator``, ``kit``) at their defaults, so a run
    written before them still resumes; as stored where it is not an ExperimentConfig."""
    try:
        from ppdw_sim.experiment.config import config_from_dict

        defaults = config_payload(config_from_dict(stored))
    except Exception:  # noqa: BLE001 - not (or no longer) an ExperimentConfig: compare as stored
        return stored

    def fill(have: Any, new: Any, want: Any) -> Any:
        if not (isinstance(have, dict) and isinstance(new, dict) and isinstance(want, dict)):
            return have
        out = dict(have)
        for key in want:
            if key not in have and key in new:
                out[key] = new[key]
            elif key in have:
                out[key] = fill(have[key], new.get(key), want[key])
        return out

    return fill(stored, defaults, requested)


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


class ResultsStore:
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
        diffs = _diff(_with_new_defaults(store.config_dict(), requested), requested)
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
                conn.executescript(
                    f"BEGIN IMMEDIATE;{_SCHEMA}INSERT INTO meta VALUES ('schema_version', '{SCHEMA_VERSION}');COMMIT;"
                )
        except BaseException:
            conn.close()
            raise
        return store

    def _check_schema(self, allow_empty: bool) -> int | None:
        """The schema version; None for an empty database (only if ``allow_empty``)."""
        try:
            tables = {r[0] for r in self._conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        except sqlite3.DatabaseError as exc:
            self.close()
            raise SchemaError(f"{self.path} is not an SQLite database: {exc}") from exc
        if not tables and allow_empty:
            return None
        if "meta" not in tables:
            self.close()
            raise SchemaError(f"{self.path} is not a ppdw results database (no meta table)")
        row = self._conn.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()
        known = [str(v) for v in range(1, SCHEMA_VERSION + 1)]
        if row is None or row[0] not in known:
            found = "none" if row is None else row[0]
            self.close()
            raise SchemaError(
                f"{self.path} has results schema version {found}; this ppdw_evolve reads versions "
                f"1-{SCHEMA_VERSION} (use the matching ppdw version, or start a new database)"
            )
        version = int(row[0])
        if version < SCHEMA_VERSION and not self.readonly:
            with self._transaction():
                for v in range(version, SCHEMA_VERSION):
                    for statement in MIGRATIONS[v].split(";"):
                        if statement.strip():
                            self._conn.execute(statement)
                self._conn.execute(
                    "UPDATE meta SET value=? WHERE key='schema_version'", (str(SCHEMA_VERSION),)
                )
            log.info("results database %s: schema %d -> %d", self.path, version, SCHEMA_VERSION)
            version = SCHEMA_VERSION
        return version

    @contextlib.contextmanager
    def _transaction(self) -> Iterator[None]:
        """BEGIN IMMEDIATE ... COMMIT, or ROLLBACK on any exception."""
        self._conn.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self._conn.execute("ROLLBACK")
            raise
        self._conn.execute("COMMIT")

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

    # --------------------------------------------------------------------------- reading
    @contextlib.contextmanager
    def read_snapshot(self) -> Iterator[sqlite3.Connection]:
        """The connection inside one read transaction: every query sees the same committed
        generations, while a run may commit more meanwhile (store/archive.py)."""
        self._conn.execute("BEGIN")
        try:
            yield self._conn
        finally:
            self._conn.execute("COMMIT")

    def run_info(self) -> dict:
        """The run row: config_name, body, config_source, config (dict), code_version, started_at."""
        row = self._conn.execute(
            "SELECT config_name, body, config_source, config_json, code_version, started_at FROM run"
        ).fetchone()
        if row is None:
            raise StoreError(f"{self.path} holds no run")
        keys = ("config_name", "body", "config_source", "config", "code_version", "started_at")
        info = dict(zip(keys, row, strict=True))
        info["config"] = json.loads(info["config"])
        return info

    def config_dict(self) -> dict:
        """The stored config (the ``to_dict()`` it was created with)."""
        return self.run_info()["config"]

    def seeds(self) -> list[int]:
        """Seeds with at least one committed generation, ascending."""
        return [r[0] for r in self._conn.execute("SELECT DISTINCT seed FROM generation ORDER BY seed")]

    def last_generation(self, seed: int) -> int | None:
        """The seed's last committed generation index, None if it has none."""
        row = self._conn.execute("SELECT MAX(generation) FROM generation WHERE seed=?", (seed,)).fetchone()
        return row[0]

    def population(self, seed: int, generation: int) -> tuple[np.ndarray, list[dict]]:
        """Loci (population, n_loci) and result dicts of one committed generation, by index."""
        rows = self._conn.execute(
            "SELECT loci, result FROM individual WHERE seed=? AND generation=? ORDER BY idx",
            (seed, generation),
        ).fetchall()
        if not rows:
            raise StoreError(f"{self.path}: no generation {generation} for seed {seed}")
        return np.array([json.loads(r[0]) for r in rows], dtype=np.float64), [json.loads(r[1]) for r in rows]

    def generation_rows(self, seed: int | None = None) -> list[dict]:
        """Generation rows (seed, generation, best/mean/worst_fitness, evals, wall_time_s, committed_at)."""
        cur = self._conn.execute(
            "SELECT * FROM generation"
            + ("" if seed is None else " WHERE seed=?")
            + " ORDER BY seed, generation",
            () if seed is None else (seed,),
        )
        names = [d[0] for d in cur.description]
        return [dict(zip(names, r, strict=True)) for r in cur]

    def individual_columns(
        self, columns: Sequence[str], generations: Iterable[int] | None = None
    ) -> Iterator[tuple]:
        """``(seed, generation, idx, *columns)`` of every committed individual, in key order; with
        ``generations``, only those generations' individuals (filtered in SQL: no other row reaches Python).

        ``columns``: any of ``loci``, ``parent``, ``copied``, ``result`` and :data:`RESULT_COLUMNS`
        (a light read for per-generation summaries of large databases).
        """
        allowed = ("loci", "parent", "copied", "result", *RESULT_COLUMNS)
        bad = [c for c in columns if c not in allowed]
        if bad:
            raise StoreError(f"individual_columns: unknown column(s) {bad}; allowed: {list(allowed)}")
        cols = "".join(f", {c}" for c in columns)
        sql = f"SELECT seed, generation, idx{cols} FROM individual"
        if generations is None:
            yield from self._conn.execute(f"{sql} ORDER BY 1, 2, 3")
            return
        wanted = sorted({int(g) for g in generations})
        yield from self._conn.execute(
            f"{sql} WHERE generation IN ({', '.join('?' * len(wanted))}) ORDER BY 1, 2, 3", wanted
        )

    def ga_state(self, seed: int, generation: int) -> dict | None:
        """The GA state stored with a generation, None if there is none."""
        row = self._conn.execute(
            "SELECT state FROM ga_state WHERE seed=? AND generation=?", (seed, generation)
        ).fetchone()
        return None if row is None else json.loads(row[0])

    def best_individual(self, seed: int, up_to_generation: int | None = None) -> dict | None:
        """Best individual of a seed over all generations, or over generations <= ``up_to_generation``
        (the best so far after it); ties: earliest generation, lowest index.

        Returns ``{"seed", "generation", "index", "loci", "result"}`` or None if the seed has none.
        """
        limit = "" if up_to_generation is None else " AND generation<=?"
        row = self._conn.execute(
            f"SELECT generation, idx, loci, result FROM individual WHERE seed=?{limit} "
            "ORDER BY fitness DESC, generation ASC, idx ASC LIMIT 1",
            (seed,) if up_to_generation is None else (seed, up_to_generation),
        ).fetchone()
        if row is None:
            return None
        loci, result = json.loads(row[2]), json.loads(row[3])
        return {"seed": seed, "generation": row[0], "index": row[1], "loci": loci, "result": result}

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

    def trials(self) -> list[dict]:
        """Every stored trial in the order recorded (none in a schema-1 database)."""
        tables = {r[0] for r in self._conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if "trial" not in tables:
            return []
        keys = ("seed", "generation", "index", "distance_m", "seconds", "notes", "recorded_at")
        rows = self._conn.execute(
            "SELECT seed, generation, idx, distance_m, seconds, notes, recorded_at FROM trial ORDER BY id"
        ).fetchall()
        return [dict(zip(keys, r, strict=True)) for r in rows]

    def content(self) -> dict[str, list[tuple]]:
        """Every table's rows in key order without :data:`VOLATILE_COLUMNS` or sessions (for comparisons)."""
        out: dict[str, list[tuple]] = {}
        for table in ("meta", "run", "generation", "individual", "ga_state"):
            cols = [r[1] for r in self._conn.execute(f"PRAGMA table_info({table})")]
            keep = [c for c in cols if c not in VOLATILE_COLUMNS.get(table, ())]
            order = ", ".join(str(i + 1) for i in range(min(3, len(keep))))
            out[table] = self._conn.execute(
                f"SELECT {', '.join(keep)} FROM {table} ORDER BY {order}"
            ).fetchall()
        return out
