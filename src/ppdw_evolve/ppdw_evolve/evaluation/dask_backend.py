"""The ``dask`` backend: ``distributed`` tasks of a few genomes each (base.task_slices), on an embedded LocalCluster, a
running scheduler, or a batch-queue cluster (SLURM / PBS through ``jobqueue``).

Not named ``dask.py``: a module named like the ``dask`` package shadows it wherever this directory
is on ``sys.path``.
"""

from __future__ import annotations

import logging
import uuid
from collections.abc import Sequence
from typing import Any

import numpy as np

from ppdw_evolve.evaluation.base import (
    EvalFn,
    EvaluationError,
    Evaluator,
    check_results,
    check_workers,
    default_eval_fn,
    genome_lists,
    item_error,
    task_slices,
)
from ppdw_evolve.evaluation.batch import Batch, FutureTracker
from ppdw_evolve.evaluation.tls import plain_tcp_warning

log = logging.getLogger(__name__)

FAILED = ("error", "cancelled")
"""Future states that end a task (as distributed's own gather reads them): "lost" is not one, the
scheduler computes a result lost with its worker again."""


def task_failed(future: Any) -> bool:
    """Whether a finished task's future ended it (:data:`FAILED`; the tracker's predicate)."""
    return future.status in FAILED


JOBQUEUE_WAIT_S = 6 * 3600.0
"""How long a batch-queue cluster may take to start its first worker job (s)."""


class DaskEvaluator(Evaluator):
    """``distributed`` tasks (a few genomes each) on an embedded LocalCluster, ``scheduler_address``, or a
    batch-queue cluster (``cluster``: a :class:`~ppdw_evolve.evaluation.jobqueue.ClusterSpec`).

    ``security`` (a ``distributed.security.Security``) is the client's TLS for a tls://
    ``scheduler_address``; with ``cluster``, the scheduler's and its workers' (None: temporary
    credentials, :func:`~ppdw_evolve.evaluation.tls.temporary_security`). A plain tcp://
    scheduler on another host gets a one-line warning (:func:`~ppdw_evolve.evaluation.tls.plain_tcp_warning`).

    Every task first checks that its worker runs the same code and config as this process
    (:func:`~ppdw_evolve.evaluation.cluster.code_fingerprint`); ``warm_up`` checks every connected
    worker and refuses the run with the difference.
    """

    def __init__(
        self,
        config: Any,
        eval_fn: EvalFn | None = None,
        workers: int = 1,
        scheduler_address: str | None = None,
        *,
        cluster: Any = None,
        security: Any = None,
        connect_timeout_s: float = 10.0,
        workers_timeout_s: float = 120.0,
    ) -> None:
        """Start (or connect to) the cluster and broadcast the config to its workers."""
        from distributed import Client, LocalCluster

        from ppdw_evolve.evaluation import cluster as clusters

        check_workers(workers)
        self.config = config
        self.eval_fn = eval_fn or default_eval_fn()
        self.workers_timeout_s = float(workers_timeout_s)
        self._cluster = None
        self._client = None
        self._min_workers: int | None = None
        self._fingerprint = clusters.code_fingerprint(self.eval_fn, config)
        if scheduler_address:
            self._client = clusters.connect(scheduler_address, connect_timeout_s, security)
            warning = plain_tcp_warning(scheduler_address)
            if warning:
                log.warning("%s", warning)
            self.workers = max(1, len(self._client.scheduler_info(n_workers=-1).get("workers", {})))
        elif cluster is not None:
            from ppdw_evolve.evaluation.jobqueue import start_jobqueue_cluster

            self._cluster = start_jobqueue_cluster(cluster, security)
            self._client = Client(self._cluster)
            self.workers = int(cluster.jobs * cluster.processes)
            self._min_workers = 1  # start with the first job; the others join as the queue runs them
            self.workers_timeout_s = max(self.workers_timeout_s, JOBQUEUE_WAIT_S)
        else:
            self._cluster = LocalCluster(
                n_workers=int(workers),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.WARNING,
                # No dashboard; its bare HTTP server on a free loopback port (not 8787, maybe taken).
                scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            )
            self._client = Client(self._cluster)
            self.workers = int(workers)
        self._tracker = FutureTracker(task_failed)
        self._config_future = self._client.scatter(config, broadcast=True, hash=False)
        log.info("dask evaluator: %d workers at %s", self.workers, self._client.scheduler.address)

    def warm_up(self) -> None:
        """Wait for the workers, then refuse the run if one runs other code or config (EvaluationError)."""
        from ppdw_evolve.evaluation import cluster as clusters

        wanted = self.workers if self._min_workers is None else self._min_workers
        if self._min_workers is not None:
            log.info("dask: waiting for the first of %d batch-queue workers", self.workers)
        try:
            self._client.wait_for_workers(wanted, timeout=self.workers_timeout_s)
        except TimeoutError:
            raise EvaluationError(
                f"dask: fewer than {wanted} workers joined {self._client.scheduler.address} "
                f"within {self.workers_timeout_s:.0f} s"
            ) from None
        problem = clusters.check_workers(self._client, self.eval_fn, self.config, self._fingerprint)
        if problem:
            raise EvaluationError(problem)

    def evaluate(self, genomes: np.ndarray, conditions: Sequence[Any] | None = None) -> list[dict]:
        """Results in input order; EvaluationError names the first failing genome."""
        return self._evaluate_as_batch(genomes, conditions)

    def submit(self, genomes: np.ndarray, conditions: Sequence[Any] | None = None) -> Batch:
        """Tasks of a few genomes each (base.task_slices; Dask runs earlier submissions first);
        ``conditions`` go with each."""
        from ppdw_evolve.evaluation.cluster import evaluate_checked_batch

        loci = genome_lists(genomes)
        if not loci:
            return Batch(genomes, conditions=conditions)
        slices = task_slices(len(loci), self.workers)
        n, tag = len(slices), uuid.uuid4().hex
        conds = [None if conditions is None else list(conditions)] * n
        futures = self._client.map(
            evaluate_checked_batch, [self.eval_fn] * n, [self._fingerprint] * n, [self._config_future] * n,
            [loci[s] for s in slices], conds, key=[f"ppdw-eval-{tag}-{s.start}" for s in slices], pure=False,
        )  # fmt: skip
        batch = self._tracker.track(Batch(genomes, conditions=conditions), futures)
        batch.starts = [s.start for s in slices]
        return batch

    def wait_first(self, batches: Sequence[Batch]) -> Batch:
        """The first batch whose genomes are all evaluated; EvaluationError on a failed genome."""
        batch = self._tracker.wait_first(batches)
        assert batch is not None
        if batch.done:
            return batch
        if batch.failed:
            self._raise_failure(batch)
        try:  # a result lost with its worker is computed again: gather waits for it
            results = [r for task in self._client.gather(batch.handle) for r in task]
        except Exception as exc:  # noqa: BLE001 - a task failed after all: name its genome
            self._raise_failure(batch)
            raise EvaluationError(f"dask: gathering results failed: {exc!r}") from exc
        batch.results = check_results(results, len(batch.genomes))
        return batch

    def _raise_failure(self, batch: Batch) -> None:
        """EvaluationError naming the first genome of the batch whose task errored or was cancelled
        (nothing if none has: a task whose result was lost with its worker runs again)."""
        bad = next(
            ((s, f) for s, f in zip(batch.starts, batch.handle, strict=True) if f.status in FAILED), None
        )
        if bad is None:
            return
        start, future = bad
        if future.status == "error":
            i, exc = item_error(future.exception())
            raise EvaluationError(f"genome {start + i} failed: {exc!r}")
        raise EvaluationError(f"genome {start} failed: {f'task {future.status}'!r}")

    def cancel(self, batches: Sequence[Batch]) -> None:
        """Cancel the batches' tasks."""
        futures = [f for b in batches for f in (b.handle or [])]
        if futures and self._client is not None:
            self._client.cancel(futures)

    def close(self) -> None:
        """Close the client and, if embedded, the cluster."""
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None
