"""The evolve job behind the node: settings -> config, store, evaluator, run loop, export.

No rclpy import here; the ROS backend gets the caller's node.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from ppdw_evolve.evaluation.base import EvaluationError, Evaluator
from ppdw_evolve.evaluation.tls import ROLES, TlsError
from ppdw_evolve.evolution.progress import format_progress
from ppdw_evolve.evolution.run import generation_record, run_evolution
from ppdw_evolve.evolution.settings import JobError, JobSettings, check_settings, effective_config
from ppdw_evolve.store.export import export_best
from ppdw_evolve.store.export_folder import check_export_folder, run_identity
from ppdw_evolve.store.results import ResultsStore, StoreError

log = logging.getLogger("ppdw_evolve")
EXPORT_OPTION = "export_dir:=DIR"
__all__ = ["EXPORT_OPTION", "EvolveJob", "JobError", "JobSettings", "check_settings", "effective_config"]


class EvolveJob:
    """One evolution run; `run()` returns a summary dict, `close()` releases everything."""

    def __init__(
        self,
        settings: JobSettings,
        node: Any = None,
        publish_progress: Callable | None = None,
        publish_best: Callable | None = None,
        on_generation: Callable | None = None,
    ) -> None:
        self.s = settings
        self.node = node
        self.publish_progress = publish_progress
        self.publish_best = publish_best
        self.extra_on_generation = on_generation
        self.config = effective_config(settings)
        self.db = Path(settings.db or f"results/{self.config.name}.sqlite")
        # beside the database, named after it: one run's database, one export folder
        self.export_dir = (
            Path(settings.export_dir) if settings.export_dir else self.db.with_name(f"{self.db.stem}_best")
        )
        self.seeds = list(range(settings.seed_offset, settings.seed_offset + self.config.ga.seeds))
        self.store: ResultsStore | None = None
        self.evaluator: Evaluator | None = None
        self.recorder = None
        self.live = None

    def _open_store(self) -> ResultsStore:
        self.db.parent.mkdir(parents=True, exist_ok=True)
        try:
            return ResultsStore.open_for_run(self.db, self.config, self.s.resume)
        except StoreError as exc:
            raise JobError(str(exc)) from None

    def _config_file(self) -> Path:
        """The effective config as YAML beside the db (what the sim nodes load)."""
        path = self.db.with_suffix(".config.yaml")
        data = self.config.to_dict()
        data.pop("source_path", None)
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    def _make_evaluator(self) -> Evaluator:
        s = self.s
        if s.backend == "ros":
            from ppdw_evolve.evaluation.ros import RosEvaluator

            if self.node is None:
                raise JobError("the ros backend needs a ROS node")
            return RosEvaluator(
                self.node, str(self._config_file()), s.workers, s.episode_timeout_s, s.discover_s
            )
        if s.backend == "local":
            from ppdw_evolve.evaluation.local import LocalEvaluator

            return LocalEvaluator(self.config, workers=s.workers)
        if s.backend == "dask":
            from ppdw_evolve.evaluation.dask_backend import DaskEvaluator
            from ppdw_evolve.evaluation.jobqueue import ClusterConfigError, load_cluster_spec

            spec = None
            if s.cluster:
                try:
                    spec = load_cluster_spec(s.cluster)
                except ClusterConfigError as exc:
                    raise JobError(str(exc)) from None
            files = check_settings(s)
            security = None if files is None else files.security(ROLES if spec is not None else ("client",))
            try:
                return DaskEvaluator(self.config, workers=s.workers, scheduler_address=s.scheduler_address or None,
                                     cluster=spec, security=security)  # fmt: skip
            except (TlsError, ClusterConfigError) as exc:
                raise JobError(str(exc)) from None
        raise JobError(f"unknown backend {s.backend!r}")

    def _progress(self, info) -> None:
        line = format_progress(info)
        print(line, flush=True)
        if self.publish_progress:
            self.publish_progress(info, line)

    def _on_generation(self, record) -> None:
        if self.publish_best:
            self.publish_best(record.seed, record.best_generation, float(record.best_result["fitness"]),
                              list(record.best_loci))  # fmt: skip
        if self.recorder is not None:
            self.recorder.on_generation(self.config, record)
        if self.live is not None:
            self.live.on_generation(record)  # never blocks: a bounded queue, the view's own thread
        if self.extra_on_generation:
            self.extra_on_generation(record)

    def _stored_run(self) -> dict | None:
        """The database's run row (``run_info``), None if there is no database or no run in it."""
        if not self.db.exists():
            return None
        try:
            with ResultsStore.open_readonly(self.db) as store:
                return store.run_info()
        except StoreError:
            return None

    def _check_folders(self) -> None:
        """Before anything is created: refuse a log or export folder that holds another run's files
        (a new run needs folders without a run's files; a resume, folders of its own run)."""
        from ppdw_evolve.mcap.run_recorder import check_log_folder

        info = self._stored_run()
        if info is not None and not self.s.resume:
            return  # the store refuses this run (resume it, or another db): its message says so
        if self.s.record:
            problem = check_log_folder(Path(self.s.record_dir), self.config.name,
                                       info["started_at"] if info else None)  # fmt: skip
            if problem:
                raise JobError(f"record: {problem}")
        identity = run_identity(info, self.db) if info else None
        problem = check_export_folder(self.export_dir, identity, EXPORT_OPTION)
        if problem:
            raise JobError(f"export: {problem}")

    def _open_log(self) -> None:
        """Open the run's log and re-record what the database holds but the log does not."""
        from ppdw_evolve.mcap.run_recorder import RunRecorder

        assert self.store is not None
        try:
            self.recorder = RunRecorder(
                Path(self.s.record_dir), self.config.name, run_started_at=self.store.run_info()["started_at"],
                database=str(self.db), all_episodes=self.s.record_all_episodes,
            )  # fmt: skip
        except ValueError as exc:
            raise JobError(f"record: {exc}") from None
        for repaired in self.recorder.repaired:
            log.warning("log: %s", repaired.line())
        logged = self.recorder.logged
        twice = sorted(k for k, n in logged.items() if n > 1)
        if twice:
            log.warning("log %s holds generations more than once: %s", self.recorder.folder, twice)
        missing = [(r["seed"], r["generation"]) for r in self.store.generation_rows()
                   if (r["seed"], r["generation"]) not in logged]  # fmt: skip
        for seed, generation in missing:
            self.recorder.on_generation(
                self.config, generation_record(self.store, seed, generation), recovered=True
            )
        if missing:
            log.warning("log %s: re-recorded %d committed generations that were missing (recovered): %s",
                        self.recorder.folder, len(missing), ", ".join(f"{s}:{g}" for s, g in missing))  # fmt: skip

    def _start_live(self) -> None:
        """The Foxglove live view (``live_port``), before the first generation."""
        from ppdw_evolve.live.view import LiveError, LiveView

        try:
            self.live = LiveView(self.config, self.s.live_port, seeds=self.seeds, live_seed=self.s.live_seed)
            self.live.start()
        except (LiveError, ValueError) as exc:
            self.live = None
            raise JobError(str(exc)) from None
        log.info(
            "live view: %s (Foxglove: Open connection > Foxglove WebSocket; layout: "
            "docs/foxglove/ppdw_run_layout.json)",
            self.live.url,
        )

    def _stop_live(self) -> dict | None:
        """Stop the live view; its counters for the summary."""
        if self.live is None:
            return None
        live, self.live = self.live, None
        live.close()
        s = live.stats
        return {"url": live.url, "generations_streamed": s.generations_streamed,
                "generations_dropped": s.generations_dropped, "walkers": s.walkers,
                "messages": s.messages_logged, "errors": s.errors}  # fmt: skip

    def run(self) -> dict:
        """Evolve every seed; returns where the results are and the best fitness per seed."""
        check_settings(self.s)
        self._check_folders()
        started = time.perf_counter()
        if self.s.live_port:
            self._start_live()
        try:
            if self.s.backend != "ros":  # reach the workers before anything is written
                self.evaluator = self._make_evaluator()
                self.evaluator.warm_up()  # start / check the workers before the first timed generation
            self.store = self._open_store()
            if self.evaluator is None:  # ros: the sim nodes load the config file written beside the db
                self.evaluator = self._make_evaluator()
                self.evaluator.warm_up()
            if self.s.record:
                self._open_log()
            stop = (lambda: not self.node.context.ok()) if self.node is not None else None
            outcome = run_evolution(
                self.config, self.evaluator, self.store, self.seeds,
                progress=self._progress, on_generation=self._on_generation, stop_flag=stop,
                concurrent_seeds=self.s.concurrent_seeds,
            )  # fmt: skip
        except EvaluationError as exc:
            raise JobError(f"evaluation failed: {exc}") from None
        live = self._stop_live()
        if outcome.stopped:
            raise KeyboardInterrupt
        self.store.close()
        self.store = None
        try:
            files = export_best(self.db, self.export_dir, option=EXPORT_OPTION)
        except StoreError as exc:
            raise JobError(f"export: {exc}") from None
        summary = {
            "config": self.config.name,
            "backend": self.s.backend,
            "workers": self.s.workers,
            "database": str(self.db),
            "best_genomes": [str(f) for f in files],
            "best_fitness": {s: (b["result"]["fitness"] if b else None) for s, b in outcome.best.items()},
            "wall_time_s": round(time.perf_counter() - started, 1),
        }
        if self.recorder is not None:
            self.recorder.close()
            summary["log"] = str(self.recorder.folder)
            summary["log_files"] = [str(p) for p in self.recorder.paths()]
            self.recorder = None
        if live is not None:
            summary["live_view"] = live
        return summary

    def close(self) -> None:
        """Stop evaluators (and their sim processes), close the store and the log."""
        self._stop_live()
        for thing in (self.evaluator, self.recorder, self.store):
            if thing is not None:
                try:
                    thing.close()
                except Exception as exc:  # keep closing the rest
                    log.warning("close failed: %r", exc)
        self.evaluator = self.recorder = self.store = None
