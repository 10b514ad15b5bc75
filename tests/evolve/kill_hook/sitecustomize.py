"""Test hook: SIGKILL the process at a chosen point of an evolve run (tests only).

Put this folder first on PYTHONPATH and set ``PPDW_TEST_KILL``; markers = ``/evolve/progress``
messages written by this process so far:

* ``commit:K``: at the start of the K-th ``ResultsStore.commit_generation`` (mid-generation: the
  generation is evaluated, not committed);
* ``log:N``: at the first ``Recorder.write`` after N markers (a generation committed, none of it logged);
* ``replay:N:J``: at the J-th ``/replay/joint_states`` write after N markers, after a flush (half a
  generation on disk, without its marker);
* ``marker:N``: right after the N-th marker is written, before the flush.
"""

from __future__ import annotations

import os
import signal
import sys


def _die() -> None:
    sys.stderr.flush()
    os.kill(os.getpid(), signal.SIGKILL)


def _install(spec: str) -> None:
    from ppdw_evolve.mcap.recorder import Recorder
    from ppdw_evolve.store.results import ResultsStore

    point, *args = spec.split(":")
    n = [int(a) for a in args]
    state = {"commits": 0, "markers": 0, "replay": 0}
    if point == "commit":
        commit = ResultsStore.commit_generation

        def commit_generation(self, *a, **kw):
            state["commits"] += 1
            if state["commits"] == n[0]:
                _die()
            return commit(self, *a, **kw)

        ResultsStore.commit_generation = commit_generation  # type: ignore[method-assign]
        return
    write = Recorder.write

    def recorder_write(self, topic, *a, **kw):
        if point == "log" and state["markers"] == n[0]:
            _die()
        if point == "replay" and state["markers"] == n[0] and topic == "/replay/joint_states":
            state["replay"] += 1
            if state["replay"] == n[1]:
                self.flush()
                _die()
        write(self, topic, *a, **kw)
        if topic == "/evolve/progress":
            state["markers"] += 1
            if point == "marker" and state["markers"] == n[0]:
                _die()

    Recorder.write = recorder_write  # type: ignore[method-assign]


if os.environ.get("PPDW_TEST_KILL"):
    try:
        _install(os.environ["PPDW_TEST_KILL"])
    except ImportError as exc:  # a process without ppdw_evolve (e.g. a sim node): nothing to hook
        print(f"kill_hook: not installed ({exc})", file=sys.stderr)
