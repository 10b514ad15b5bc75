"""What a Foxglove client can read and set on the live view: WebSocket parameters (the server's
``parameters`` capability; Foxglove's and Lichtblick's *Parameters* panel lists and edits them).

* ``live_seed`` (integer, settable): which seed's best walker the 3D panel shows; -1 = the run's
  best walker so far, whichever seed (:mod:`ppdw_evolve.live.choice`).
* ``live_walker`` (string, read only): the walker on screen, ``seed=S generation=G fitness=F``.
* ``seeds`` (integer list, read only): the run's seeds, the valid ``live_seed`` values besides -1.

:class:`Controls` holds the values; its methods are called on the SDK's threads (a client's
get/set) and on the view's thread (what is on screen), so they only read and write plain values
under a lock and never call the server (the view's thread publishes the changes).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

LIVE_SEED, LIVE_WALKER, SEEDS = "live_seed", "live_walker", "seeds"
READ_ONLY = (LIVE_WALKER, SEEDS)


class Controls:
    """The live view's parameters. ``check(value)`` says why a ``live_seed`` is invalid (None if
    valid); ``on_change()`` is called (on the caller's thread) after a valid ``live_seed`` is set."""

    def __init__(self, seeds: list[int], live_seed: int, check: Callable[[object], str | None],
                 on_change: Callable[[], None]) -> None:  # fmt: skip
        self.seeds = sorted(seeds)
        self._check = check
        self._on_change = on_change
        self._lock = threading.Lock()
        self._live_seed = live_seed
        self._walker = "none yet"
        self._refused: list[str] = []

    @property
    def live_seed(self) -> int:
        with self._lock:
            return self._live_seed

    def set_walker(self, text: str) -> None:
        """What is on screen now (the view's thread)."""
        with self._lock:
            self._walker = text

    def values(self) -> dict[str, Any]:
        """Every parameter's value now."""
        with self._lock:
            return {LIVE_SEED: self._live_seed, LIVE_WALKER: self._walker, SEEDS: list(self.seeds)}

    def get(self, names: list[str]) -> dict[str, Any]:
        """The values of ``names`` (all when empty; unknown names are left out)."""
        values = self.values()
        return {n: v for n, v in values.items() if not names or n in names}

    def set(self, requested: dict[str, Any]) -> dict[str, Any]:
        """Apply a client's request; returns the values of the requested names afterwards (a
        refused value comes back unchanged, and the reason is queued for :meth:`take_refusals`)."""
        changed = False
        for name, value in requested.items():
            if name == LIVE_SEED:
                if isinstance(value, float) and value.is_integer():
                    value = int(value)  # a JSON number typed in a panel may arrive as 1.0
                problem = self._check(value)
                with self._lock:
                    if problem:
                        self._refused.append(problem)
                    elif value != self._live_seed:
                        self._live_seed, changed = value, True
            elif name in READ_ONLY:
                with self._lock:
                    self._refused.append(f"{name} is read only")
            else:
                with self._lock:
                    self._refused.append(
                        f"no parameter {name!r}; the live view has {LIVE_SEED}, {', '.join(READ_ONLY)}"
                    )
        if changed:
            self._on_change()
        values = self.values()
        return {n: values[n] for n in requested if n in values}

    def take_refusals(self) -> list[str]:
        """The reasons of refused requests since the last call (the view publishes them as status)."""
        with self._lock:
            out, self._refused = self._refused, []
        return out
