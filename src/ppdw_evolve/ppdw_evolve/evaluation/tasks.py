"""The ``ros`` backend's book of genomes in flight: one task per submitted genome, the queue of
tasks waiting for a sim node, and the results collected so far.

A task is keyed by what a sim node's result echoes, ``(loci, condition set)``; a result counts for
every uncollected task with that key (identical genomes share it: results are deterministic), and
a late one for a task already collected or cancelled is ignored. Not thread-safe: the evaluator
calls it under its lock.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

TaskKey = tuple[tuple[float, ...], str]
"""(loci, condition set JSON; "" = nominal): what a sim node's result echoes."""


class TaskTable:
    """Tasks by id, their queue (submission order, re-queued ones first) and their results."""

    def __init__(self) -> None:
        self._tasks: dict[int, TaskKey] = {}  # every task not collected
        self._by_key: dict[TaskKey, list[int]] = {}
        self._results: dict[int, dict] = {}  # task id -> result
        self._queue: list[int] = []  # task ids waiting for a node
        self._next_id = 0

    def add(self, key: TaskKey) -> int:
        """A new task for ``key`` at the back of the queue; returns its id."""
        task, self._next_id = self._next_id, self._next_id + 1
        self._tasks[task] = key
        self._by_key.setdefault(key, []).append(task)
        self._queue.append(task)
        return task

    def pending(self, task: int) -> bool:
        """True while ``task`` is neither collected, cancelled, nor has its result."""
        return task in self._tasks and task not in self._results

    def next_queued(self) -> tuple[int, TaskKey] | None:
        """Pop the first queued task still pending (id and key), or None when none is left."""
        while self._queue:
            task = self._queue.pop(0)
            if self.pending(task):
                return task, self._tasks[task]
        return None

    def queued(self) -> int:
        """Tasks waiting for a node (pending ones)."""
        return sum(1 for t in self._queue if self.pending(t))

    def next_queued_batch(self, k: int) -> list[tuple[int, TaskKey]]:
        """Pop up to k queued pending tasks that share the first one's condition set (one request to
        a node); tasks with another set keep their place in the queue."""
        first = self.next_queued()
        if first is None:
            return []
        out, kept = [first], []
        cset = first[1][1]
        while self._queue and len(out) < k:
            task = self._queue.pop(0)
            if not self.pending(task):
                continue
            if self._tasks[task][1] == cset:
                out.append((task, self._tasks[task]))
            else:
                kept.append(task)
        self._queue[:0] = kept
        return out

    def requeue(self, tasks: Sequence[int]) -> None:
        """Put the pending ones of ``tasks`` back at the front of the queue, in their order."""
        for task in reversed(tasks):
            if self.pending(task):
                self._queue.insert(0, task)

    def record(self, key: TaskKey, result: dict) -> None:
        """``result`` for every uncollected task with ``key`` (a task keeps its first result)."""
        for task in self._by_key.get(key, ()):
            self._results.setdefault(task, dict(result))

    def collect(self, tasks: Sequence[int]) -> list[dict] | None:
        """The results of ``tasks`` in order, forgetting the tasks; None unless all have one."""
        if not all(t in self._results for t in tasks):
            return None
        out = [self._results[t] for t in tasks]
        self.forget(tasks)
        return out

    def drop(self, tasks: Iterable[int]) -> None:
        """Cancel ``tasks``: out of the queue and forgotten (their late results are ignored)."""
        gone = set(tasks)
        self._queue = [t for t in self._queue if t not in gone]
        self.forget(gone)

    def forget(self, tasks: Iterable[int]) -> None:
        """Remove ``tasks`` and their results."""
        for task in tasks:
            key = self._tasks.pop(task, None)
            self._results.pop(task, None)
            if key is not None:
                left = [t for t in self._by_key.get(key, []) if t != task]
                if left:
                    self._by_key[key] = left
                else:
                    self._by_key.pop(key, None)
