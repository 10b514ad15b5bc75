"""Spreading a burst of messages over time: pure logic, times from the caller (ns).

A generation's ``/evolve/results`` (one message per genome) are ready all at once; sent at once,
a client that just connected sees a topic at hundreds of Hz (Lichtblick then raises its "High
frequency topics" alert: more than 60 messages per second since the connection started). A
:class:`Pacer` releases them one every ``interval_s`` (10 Hz by default) instead, and faster
only when the backlog would take longer at that pace than the time left until ``max_lag_s``
after the last push (then the backlog is spread evenly over that time): nothing is dropped, and
every item is out within ``max_lag_s`` of its push, so a fast run never falls ever further behind.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from typing import Generic, TypeVar

T = TypeVar("T")


class Pacer(Generic[T]):
    """A FIFO released at a bounded rate (see the module docstring). ValueError on bad timings."""

    def __init__(self, interval_s: float = 0.1, max_lag_s: float = 3.0) -> None:
        if not interval_s > 0 or not max_lag_s >= interval_s:
            raise ValueError(
                f"need interval_s > 0 and max_lag_s >= interval_s, got {interval_s}, {max_lag_s}"
            )
        self.interval_ns = int(round(interval_s * 1e9))
        self.max_lag_ns = int(round(max_lag_s * 1e9))
        self._queue: deque[T] = deque()
        self._next_ns = 0
        self._deadline_ns = 0

    def __len__(self) -> int:
        return len(self._queue)

    def push(self, items: Iterable[T], now_ns: int) -> None:
        """Queue ``items`` (in order); the first goes at once if the pacer has been idle."""
        if not self._queue:
            self._next_ns = max(self._next_ns, now_ns)
        self._queue.extend(items)
        self._deadline_ns = max(self._deadline_ns, now_ns + self.max_lag_ns)

    def _step_ns(self, now_ns: int) -> int:
        """The gap before the next release: the pace, or less when the backlog would not be out
        by the deadline at the pace."""
        left_ns = self._deadline_ns - now_ns
        if len(self._queue) * self.interval_ns <= left_ns:
            return self.interval_ns
        return max(1, left_ns // max(1, len(self._queue)))

    def next_due_ns(self) -> int | None:
        """When the next item may go (None: nothing queued)."""
        return self._next_ns if self._queue else None

    def due(self, now_ns: int) -> list[T]:
        """The items whose time has come. A caller that comes late gets at most about two items
        at the pace: the time it lost is not made up in one burst."""
        out: list[T] = []
        while self._queue and now_ns >= self._next_ns:
            out.append(self._queue.popleft())
            step = self._step_ns(now_ns)
            self._next_ns = max(self._next_ns, now_ns - step) + step
        return out

    def drain(self) -> list[T]:
        """Everything queued, at once (the view is closing)."""
        out = list(self._queue)
        self._queue.clear()
        return out
