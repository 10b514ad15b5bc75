"""The ``local`` backend: a process pool of ``workers`` processes on this machine (``workers=1``
runs in-process).

The pool's worker functions are module-level so that the ``spawn`` start method can pickle them;
each worker process holds the config and evaluation function from its initializer, and ends as
soon as this process is gone, even after a kill -9 (``ppdw_sim.lifeline.watch_parent``; the pool's
resource tracker then ends too).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from ppdw_sim.lifeline import watch_parent

from ppdw_evolve.evaluation.base import (
    EvalFn,
    EvaluationError,
    Evaluator,
    batch_task,
    check_results,
    check_workers,
    default_eval_fn,
    genome_lists,
    item_error,
    task_slices,
)
from ppdw_evolve.evaluation.batch import Batch, FutureTracker

_WORKER_STATE: dict[str, Any] = {}


def _init_worker(config: Any, fn: EvalFn, parent_pid: int) -> None:
    watch_parent(parent_pid)
    _WORKER_STATE["config"] = config
    _WORKER_STATE["fn"] = fn


def _eval_in_worker(loci: list[list[float]], conditions: Sequence[Any] | None = None) -> list[dict]:
    """One task's genomes (base.batch_task) with the worker's config and function."""
    return batch_task(_WORKER_STATE["fn"], _WORKER_STATE["config"], loci, conditions)


def _worker_pid(delay_s: float) -> int:
    time.sleep(delay_s)
    return os.getpid()


def _failed(future: cf.Future) -> bool:
    """A finished future holds an error (not a result, not a cancellation)."""
    return not future.cancelled() and future.exception() is not None


class LocalEvaluator(Evaluator):
    """A pool of ``workers`` processes (``spawn`` start method by default); in-process if workers=1."""

    def __init__(
        self,
        config: Any,
        eval_fn: EvalFn | None = None,
        workers: int = 1,
        *,
        in_process_single: bool = True,
        start_method: str = "spawn",
    ) -> None:
        """Evaluate with ``eval_fn(config, loci)``; the pool starts lazily on the first call."""
        check_workers(workers)
        self.config = config
        self.eval_fn = eval_fn or default_eval_fn()
        self.workers = int(workers)
        self._in_process = self.workers == 1 and in_process_single
        self._start_method = start_method
        self._pool: cf.ProcessPoolExecutor | None = None
        self._tracker = FutureTracker(_failed)

    def _get_pool(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            self._pool = cf.ProcessPoolExecutor(
                max_workers=self.workers,
                mp_context=multiprocessing.get_context(self._start_method),
                initializer=_init_worker,
                initargs=(self.config, self.eval_fn, os.getpid()),
            )
        return self._pool

    def warm_up(self) -> None:
        """Start all ``workers`` processes now (each imports the evaluation function)."""
        if self._in_process:
            return
        pool = self._get_pool()
        pids: set[int] = set()
        for _ in range(20):
            pids.update(f.result() for f in [pool.submit(_worker_pid, 0.05) for _ in range(self.workers)])
            if len(pids) >= self.workers:
                return

    def evaluate(self, genomes: np.ndarray, conditions: Sequence[Any] | None = None) -> list[dict]:
        """Results in input order; EvaluationError names the first failing genome."""
        loci = genome_lists(genomes)
        if not self._in_process:
            return self._evaluate_as_batch(genomes, conditions)
        try:
            out = batch_task(self.eval_fn, self.config, loci, conditions)
        except Exception as exc:
            i, cause = item_error(exc)
            raise EvaluationError(f"genome {i} failed: {cause!r}") from cause
        return check_results(out, len(loci))

    def submit(self, genomes: np.ndarray, conditions: Sequence[Any] | None = None) -> Batch:
        """Pool tasks of a few genomes each (base.task_slices), queued behind earlier batches
        (in-process: run in ``wait_first``)."""
        loci = genome_lists(genomes)
        if self._in_process or not loci:
            return Batch(genomes, conditions=conditions)
        pool = self._get_pool()
        slices = task_slices(len(loci), self.workers)
        futures = [pool.submit(_eval_in_worker, loci[s], conditions) for s in slices]
        batch = self._tracker.track(Batch(genomes, conditions=conditions), futures)
        batch.starts = [s.start for s in slices]
        return batch

    def wait_first(self, batches: Sequence[Batch]) -> Batch:
        """The first batch whose genomes are all evaluated; EvaluationError on a failed genome."""
        if self._in_process:
            return super().wait_first(batches)
        batch = self._tracker.wait_first(batches)
        assert batch is not None
        if batch.done:
            return batch
        if batch.failed:
            # name the lowest-numbered failing genome, whichever worker finished first: wait for the
            # genomes before the first failure found (queued ones run; they are ahead in the pool)
            first_bad = next(
                (i for i, f in enumerate(batch.handle) if f.done() and _failed(f)), len(batch.handle)
            )
            cf.wait(batch.handle[:first_bad])
        results: list[Any] = []
        for start, fut in zip(batch.starts, batch.handle, strict=True):
            if batch.failed and not fut.done():
                continue  # after the first failure: not needed
            try:
                results.extend(fut.result())
            except cf.process.BrokenProcessPool as exc:
                self.close()  # the next call starts a fresh pool
                raise EvaluationError(f"a local worker process died while evaluating genome {start}") from exc
            except Exception as exc:
                i, cause = item_error(exc)
                raise EvaluationError(f"genome {start + i} failed: {cause!r}") from cause
        batch.results = check_results(results, len(batch.genomes))
        return batch

    def cancel(self, batches: Sequence[Batch]) -> None:
        """Cancel the batches' queued tasks (running ones finish, their results are dropped)."""
        for b in batches:
            for fut in b.handle or []:
                fut.cancel()

    def close(self) -> None:
        """Stop the worker processes (pending evaluations are cancelled)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
