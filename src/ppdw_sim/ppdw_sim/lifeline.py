"""Child processes that end with their parent, even when the parent is killed with SIGKILL.

Two ways, for the two kinds of children:

* a child this process starts with ``subprocess.Popen`` (the evolve node's ``sim`` nodes, the
  servo demo's nodes): ``preexec_fn=die_with_parent(sig)`` asks the kernel (Linux ``prctl``
  PR_SET_PDEATHSIG) to send it ``sig`` (default SIGTERM) when its parent dies. SIGTERM relies on
  the child's handler (rclpy's, for a node), which can miss it; SIGKILL cannot be missed. The kernel sends it when the
  *thread* that started the child ends, so start such children from a thread that lives as long
  as they should (the main thread);
* a child whose start another library controls (a ``multiprocessing`` pool worker, whose parent
  is whichever thread submitted first): call :func:`watch_parent` in the child (the pool's
  initializer). A daemon thread waits on a pidfd of the parent (Linux >= 5.3; elsewhere it polls
  ``os.getppid()``) and ends the process with ``os._exit`` when the parent is gone.

The multiprocessing resource tracker ends by itself once every process holding its pipe (the
parent and the workers) has ended. Where neither mechanism exists both fail soft: nothing is set
up, and :func:`die_with_parent`'s hook and :func:`watch_parent` return without error.
"""

from __future__ import annotations

import ctypes
import os
import select
import signal
import threading
import time
from collections.abc import Callable

PR_SET_PDEATHSIG = 1
ORPHAN_EXIT_CODE = 70
"""Exit status of a watched child whose parent died (os._exit: no cleanup, the parent is gone)."""

try:  # loaded here, not in the child: between fork and exec only the prctl call runs
    _LIBC: ctypes.CDLL | None = ctypes.CDLL("libc.so.6", use_errno=True)
except OSError:
    _LIBC = None


def pdeathsig_available() -> bool:
    """True where :func:`die_with_parent`'s hook sets a parent-death signal (Linux glibc)."""
    return _LIBC is not None


def die_with_parent(sig: int = signal.SIGTERM) -> Callable[[], None]:
    """A ``preexec_fn`` for ``subprocess.Popen``: the child gets ``sig`` when this process dies.

    If this process died between the fork and the ``prctl`` call, the child exits at once.
    """
    parent = os.getpid()

    def hook() -> None:  # runs in the child between fork and exec: no locks, no logging
        if _LIBC is None:
            return
        _LIBC.prctl(PR_SET_PDEATHSIG, int(sig))
        if os.getppid() != parent:
            os._exit(ORPHAN_EXIT_CODE)

    return hook


def _open_pidfd(pid: int) -> int | None:
    try:
        return os.pidfd_open(pid)
    except (AttributeError, OSError):  # not Linux >= 5.3, or not allowed
        return None


def watch_parent(parent_pid: int, poll_s: float = 0.5) -> threading.Thread:
    """In a child process: end it (``os._exit``) as soon as ``parent_pid`` is no longer its parent.

    Returns the daemon watcher thread; if the parent is already gone the process exits at once.
    ``poll_s`` (s) is the polling period where no pidfd is available.
    """
    fd = _open_pidfd(parent_pid)
    if os.getppid() != parent_pid:  # gone before the watch started (or the pidfd is another's)
        os._exit(ORPHAN_EXIT_CODE)

    def wait_pidfd() -> None:
        assert fd is not None
        poller = select.poll()
        poller.register(fd, select.POLLIN)
        while not poller.poll():
            pass
        os._exit(ORPHAN_EXIT_CODE)

    def poll_ppid() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        os._exit(ORPHAN_EXIT_CODE)

    thread = threading.Thread(
        target=poll_ppid if fd is None else wait_pidfd, name="ppdw-parent-watch", daemon=True
    )
    thread.start()
    return thread
