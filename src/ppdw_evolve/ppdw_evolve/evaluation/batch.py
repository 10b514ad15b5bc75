"""Batches of genomes in flight: the handle :meth:`Evaluator.submit` returns, and the bookkeeping
backends with futures use to find the first finished batch without polling every future.

Pure (numpy only).
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np


class Batch:
    """Genomes submitted together (``Evaluator.submit``); ``results`` is set once all are done.

    ``handle`` belongs to the backend (its futures / task indices); ``tag`` to the caller;
    ``conditions`` are the perturbed conditions every genome of the batch is evaluated under (robust
    fitness; None: nominal).
    """

    def __init__(
        self,
        genomes: np.ndarray,
        handle: Any = None,
        tag: Any = None,
        conditions: Sequence[Any] | None = None,
    ) -> None:
        self.genomes = np.asarray(genomes, dtype=np.float64)
        self.handle = handle
        self.tag = tag
        self.conditions = None if conditions is None else list(conditions)
        self.results: list[dict] | None = [] if len(self.genomes) == 0 else None
        self.left = len(self.genomes)
        """Futures not finished yet (kept by :class:`FutureTracker`)."""
        self.failed = False
        """A future of this batch finished with an error (kept by :class:`FutureTracker`)."""
        self.starts: list[int] | None = None
        """The first genome of each future's task (backends whose tasks hold several genomes)."""

    @property
    def done(self) -> bool:
        """True once ``results`` holds one result dict per genome."""
        return self.results is not None


class FutureTracker:
    """Counts each batch's finished futures from their done callbacks (any thread).

    ``failed(future)`` says whether a finished future holds an error (its backend's way).
    """

    def __init__(self, failed: Callable[[Any], bool]) -> None:
        self._failed = failed
        self._cond = threading.Condition()

    def track(self, batch: Batch, futures: list) -> Batch:
        """Make ``futures`` (one per genome, in order) the batch's handle and count them as they finish."""
        batch.handle = futures
        batch.left = len(futures)

        def finished(future: Any) -> None:
            bad = self._failed(future)
            with self._cond:
                batch.left -= 1
                batch.failed = batch.failed or bad
                self._cond.notify_all()

        for f in futures:
            f.add_done_callback(finished)
        return batch

    def wait_first(self, batches: Sequence[Batch], timeout_s: float | None = None) -> Batch | None:
        """The first of ``batches`` that is done, has every future finished, or has a failed one
        (None after ``timeout_s``)."""

        def ready() -> Batch | None:
            return next((b for b in batches if b.done or b.left <= 0 or b.failed), None)

        with self._cond:
            self._cond.wait_for(lambda: ready() is not None, timeout=timeout_s)
            return ready()
