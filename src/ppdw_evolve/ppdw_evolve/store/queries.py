"""Reading a results database: the run, its generations, individuals, GA states and trials.

:class:`ResultsQueries` is the read side of :class:`ppdw_evolve.store.results.ResultsStore`; it needs
only an open connection (``_conn``) and the database's ``path``.
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

import numpy as np

from ppdw_evolve.store.errors import StoreError
from ppdw_evolve.store.schema import RESULT_COLUMNS, VOLATILE_COLUMNS


class ResultsQueries:
    """Queries on one results database's connection (every method reads; none writes)."""

    path: Path
    _conn: sqlite3.Connection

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

    def generation_best_results(self) -> Iterator[tuple[int, int, dict]]:
        """``(seed, generation, result)`` of each committed generation's best individual (highest fitness;
        ties: lowest index), in key order."""
        rows = self._conn.execute(
            "SELECT seed, generation, result FROM (SELECT seed, generation, result, ROW_NUMBER() OVER "
            "(PARTITION BY seed, generation ORDER BY fitness DESC, idx ASC) AS rank FROM individual) "
            "WHERE rank = 1 ORDER BY seed, generation"
        )
        for seed, generation, result in rows:
            yield seed, generation, json.loads(result)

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
