"""The evaluator interface: a population of genomes in, one result dict per genome out.

An evaluation function is any picklable (module-level) ``fn(config, loci: list[float]) -> dict``
returning the JSON-safe result dict (at least ``fitness``); by default
``ppdw_sim.evaluate.evaluate_loci``. Results are placed by genome index, so they are the same bit
for bit whatever the backend or worker count, provided ``fn`` is deterministic.

Backends: ``local.LocalEvaluator`` (process pool), ``dask_backend.DaskEvaluator`` (``distributed``
tasks), ``ros.RosEvaluator`` (sim nodes in the ROS graph); ``backends.make_evaluator`` picks one.

Robust fitness: ``evaluate(genomes, conditions)`` with a list of perturbed conditions
(``ppdw_sim.experiment.perturbation.Condition``, the same for every genome of the call) evaluates each genome
nominally and under each condition (``fn(config, loci, condition=c)``) and returns
``ppdw_sim.evaluate.evaluate_robust``'s combined result; ``conditions=None`` is the nominal call.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ppdw_evolve.evaluation.batch import Batch

EvalFn = Callable[[Any, list[float]], dict]
"""``fn(config, loci) -> result dict``; must be picklable (a module-level function)."""


class EvaluationError(RuntimeError):
    """An evaluation failed; the message names the genome index."""


def default_eval_fn() -> EvalFn:
    """``ppdw_sim.evaluate.evaluate_loci`` (imported lazily: this module does not need pybullet)."""
    from ppdw_sim.evaluate import evaluate_loci

    return evaluate_loci


def robust_task(fn: EvalFn, config: Any, loci: list[float], conditions: Sequence[Any]) -> dict:
    """One genome under the nominal world and each condition (picklable; runs in a worker)."""
    from ppdw_sim.evaluate import evaluate_robust

    return evaluate_robust(config, loci, conditions, fn=fn)


MAX_TASK_GENOMES = 8
"""At most this many genomes per pool / Dask task (one ``evaluate_batch`` call each)."""
TASKS_PER_WORKER = 8
"""At least this many tasks per worker and batch where there are genomes for it (load balance)."""


def task_slices(n: int, workers: int) -> list[slice]:
    """Contiguous slices of n genomes, one per task: few genomes per task where the population is
    small for the workers (so no worker waits on another's long tail), up to MAX_TASK_GENOMES where
    it is large (one message per task instead of per genome: the pool's round trip costs ~0.1 ms,
    Dask's more)."""
    size = max(1, min(MAX_TASK_GENOMES, n // (TASKS_PER_WORKER * max(1, workers))))
    return [slice(i, min(n, i + size)) for i in range(0, n, size)]


def batch_task(
    fn: EvalFn, config: Any, loci: list[list[float]], conditions: Sequence[Any] | None
) -> list[dict]:
    """The genomes of one task through ``ppdw_sim.evaluate.evaluate_batch`` (picklable; runs in a
    worker); a failure is a BatchItemError naming the genome's index in the task."""
    from ppdw_sim.evaluate import evaluate_batch

    cond = None if conditions is None else list(conditions)
    return evaluate_batch(((config, g, cond) for g in loci), fn=fn)


def item_error(exc: BaseException) -> tuple[int, BaseException]:
    """(index in its task, the original error) of a task's failure (a BatchItemError), else (0, exc)."""
    index, error = getattr(exc, "index", None), getattr(exc, "error", None)
    if isinstance(index, int) and isinstance(error, BaseException):
        return index, error
    return 0, exc


def genome_lists(genomes: np.ndarray) -> list[list[float]]:
    """``genomes`` as one list of float loci per genome (ValueError unless 2-D)."""
    arr = np.asarray(genomes, dtype=np.float64)
    if arr.ndim != 2:
        raise ValueError(f"genomes must be 2-D (population, n_loci), got shape {arr.shape}")
    return arr.tolist()


def check_results(results: Sequence[Any], n: int) -> list[dict]:
    """``results`` as a list after checking there are ``n`` dicts, each with a ``fitness`` (EvaluationError)."""
    if len(results) != n:
        raise EvaluationError(f"got {len(results)} results for {n} genomes")
    for i, r in enumerate(results):
        if not isinstance(r, dict) or "fitness" not in r:
            raise EvaluationError(f"genome {i}: result is not a dict with 'fitness': {r!r:.200}")
    return list(results)


def check_workers(workers: Any) -> None:
    """ValueError unless ``workers`` is an integer >= 1 (an evaluator's worker count)."""
    if int(workers) != workers or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")


class Evaluator(ABC):
    """Evaluates genomes; ``evaluate`` returns one result dict per genome in input order.

    Several batches may be in flight at once: ``submit`` each, then ``wait_first`` returns one that
    is done. The defaults evaluate lazily, one batch at a time in submission order, through
    ``evaluate``; backends with parallel workers override them so batches overlap.
    """

    workers: int = 1

    @abstractmethod
    def evaluate(self, genomes: np.ndarray, conditions: Sequence[Any] | None = None) -> list[dict]:
        """Results of ``genomes`` (shape (n, n_loci)), in input order; with ``conditions``, the
        robust results over them (module docstring)."""

    def submit(self, genomes: np.ndarray, conditions: Sequence[Any] | None = None) -> Batch:
        """Start evaluating ``genomes`` (under ``conditions``, as ``evaluate``); returns their
        :class:`Batch` (default: evaluated in ``wait_first``)."""
        genome_lists(genomes)  # shape check now, not when the batch is waited for
        return Batch(genomes, conditions=conditions)

    def wait_first(self, batches: Sequence[Batch]) -> Batch:
        """Block until one of ``batches`` is done and return it (EvaluationError if a genome failed)."""
        for b in batches:
            if b.done:
                return b
        first = batches[0]
        out = (
            self.evaluate(first.genomes)
            if first.conditions is None
            else self.evaluate(first.genomes, first.conditions)
        )
        first.results = check_results(out, len(first.genomes))
        return first

    def _evaluate_as_batch(self, genomes: np.ndarray, conditions: Sequence[Any] | None) -> list[dict]:
        """``evaluate`` for a backend whose work runs in ``submit``/``wait_first``: one batch, waited
        for; cancelled if the wait fails or is interrupted (Ctrl-C), so no worker keeps computing it."""
        batch = self.submit(genomes, conditions)
        try:
            return self.wait_first([batch]).results or []
        except BaseException:
            self.cancel([batch])
            raise

    def cancel(self, batches: Sequence[Batch]) -> None:  # noqa: B027 - optional hook, default no-op
        """Drop batches whose results are no longer wanted (best effort)."""

    def warm_up(self) -> None:  # noqa: B027 - optional hook, default no-op
        """Start every worker and load the evaluation function (so timing excludes start-up)."""

    def close(self) -> None:  # noqa: B027 - optional hook, default no-op
        """Release processes/connections (idempotent)."""

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
