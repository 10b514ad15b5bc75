"""Evaluate a population of genomes: one interface, several backends, identical results.

* :class:`~ppdw_evolve.evaluation.base.Evaluator`: the interface, its errors and helpers (``base``).
* :class:`LocalEvaluator`: a process pool of ``workers`` processes (``local``; ``workers=1`` runs
  in-process).
* :class:`DaskEvaluator`: ``distributed`` tasks on an embedded LocalCluster or a given scheduler
  (``dask_backend``).
* ``ppdw_evolve.evaluation.ros.RosEvaluator``: sim nodes in the ROS graph (imports rclpy, so it is
  not re-exported here).

:func:`make_evaluator` builds a ``local`` or ``dask`` one by name. The names above are re-exported
here: ``from ppdw_evolve.evaluation.backends import LocalEvaluator`` keeps working.
"""

from __future__ import annotations

from typing import Any

from ppdw_evolve.evaluation.base import (
    EvalFn,
    EvaluationError,
    Evaluator,
    check_results,
    default_eval_fn,
    genome_lists,
    robust_task,
)
from ppdw_evolve.evaluation.dask_backend import JOBQUEUE_WAIT_S, DaskEvaluator
from ppdw_evolve.evaluation.local import LocalEvaluator

__all__ = [
    "JOBQUEUE_WAIT_S",
    "DaskEvaluator",
    "EvalFn",
    "EvaluationError",
    "Evaluator",
    "LocalEvaluator",
    "check_results",
    "default_eval_fn",
    "genome_lists",
    "make_evaluator",
    "robust_task",
]


def make_evaluator(
    backend: str,
    config: Any,
    eval_fn: EvalFn | None = None,
    workers: int = 1,
    scheduler_address: str | None = None,
) -> Evaluator:
    """A ``local`` or ``dask`` evaluator (the ``ros`` backend lives in ``evaluation.ros``)."""
    if backend == "local":
        return LocalEvaluator(config, eval_fn, workers)
    if backend == "dask":
        return DaskEvaluator(config, eval_fn, workers, scheduler_address or None)
    raise ValueError(
        f"unknown evaluator backend {backend!r}: expected 'local' or 'dask' (or 'ros' via evaluation.ros)"
    )
