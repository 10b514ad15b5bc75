"""One writer per run: an exclusive lock on ``<db>.lock`` while an evolve run writes its database.

A POSIX record lock (``fcntl.lockf``): another process asking for it is refused at once with the
holder's PID; the kernel releases it when the holder exits, however it exits (kill -9 included),
so a crashed run never leaves the database locked. Within one process the lock is re-entrant
(POSIX record locks belong to the process), so only a second *process* is refused.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path


class RunLockedError(Exception):
    """Another process holds the run's lock (the message names it and what to do)."""


class RunLock:
    """Hold ``<db>.lock`` until :meth:`release` (or the process ends)."""

    def __init__(self, db: Path) -> None:
        self.path = db.with_name(db.name + ".lock")
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.read(fd, 32).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise RunLockedError(
                f"{db} is being written by another run (process {holder}); stop that run first, "
                "or give this one another db"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd: int | None = fd

    def release(self) -> None:
        """Give the lock up (idempotent)."""
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
