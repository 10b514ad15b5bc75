"""store/run_lock.py: a second process's run on a database that a run is writing is refused with a
clear error and writes nothing; a killed holder leaves the database free."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest
from ppdw_evolve.store.results import ResultsStore, StoreLockedError
from test_evaluators_fakes import FakeConfig

HOLD = textwrap.dedent(
    """
    import sys, time
    sys.path[:0] = {paths!r}
    from ppdw_evolve.store.results import ResultsStore
    from test_evaluators_fakes import FakeConfig
    store = ResultsStore.open_for_run({db!r}, FakeConfig(), resume=True)
    print("holding", flush=True)
    time.sleep(60)
    """
)


def _holder(db):
    paths = [p for p in sys.path if p]
    code = HOLD.format(paths=paths, db=str(db))
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "holding"
    return proc


def test_a_second_run_is_refused_while_another_process_writes(tmp_path):
    db = tmp_path / "run.sqlite"
    ResultsStore.create(db, FakeConfig()).close()
    before = db.read_bytes()
    proc = _holder(db)
    try:
        for opener in (lambda: ResultsStore.resume(db, FakeConfig()),
                       lambda: ResultsStore.open_for_run(db, FakeConfig(), resume=True)):  # fmt: skip
            with pytest.raises(
                StoreLockedError, match=rf"being written by another run \(process {proc.pid}\)"
            ):
                opener()
        with ResultsStore.open_readonly(db) as store:  # readers are never refused
            assert store.run_info()["config_name"] == "fake"
    finally:
        os.kill(proc.pid, signal.SIGKILL)  # as a crash: the kernel drops the lock
        proc.wait(timeout=10)
    with ResultsStore.resume(db, FakeConfig()) as store:
        assert len(store.generation_rows()) == 0
    assert db.read_bytes()[:100] == before[:100]


def test_the_same_process_can_reopen_and_close_gives_the_lock_up(tmp_path):
    db = tmp_path / "run.sqlite"
    store = ResultsStore.create(db, FakeConfig())
    store.close()
    store.close()  # idempotent
    with ResultsStore.resume(db, FakeConfig()):
        pass
    proc = _holder(db)  # after close, another process gets it
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
