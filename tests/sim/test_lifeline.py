"""ppdw_sim.lifeline: a parent killed with SIGKILL leaves none of its children running.

The parent is a small script with a spawn process pool (2 workers and the resource tracker) and a
``subprocess.Popen`` child; it is killed with SIGKILL and its descendants, collected from /proc
before the kill, must all end. Without the lifeline the same tree survives (the control case), so
the check can fail.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest
from conftest import REPO
from proc_tree import descendants, kill_all, survivors

PARENT = textwrap.dedent(
    """
    import concurrent.futures as cf, multiprocessing, os, subprocess, sys, threading, time
    from ppdw_sim import lifeline

    MODE = sys.argv[1]

    def init(parent_pid):
        if MODE == "poll":  # no pidfd: the getppid() polling fallback
            lifeline._open_pidfd = lambda pid: None
        if MODE != "none":
            lifeline.watch_parent(parent_pid, poll_s=0.1)

    if __name__ == "__main__":
        pool = cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"),
                                      initializer=init, initargs=(os.getpid(),))
        # the first tasks come from a thread that ends: the workers must outlive that thread
        t = threading.Thread(target=lambda: list(pool.map(time.sleep, [0.2, 0.2])))
        t.start(); t.join(); time.sleep(0.3)
        assert list(pool.map(abs, [-1, -2])) == [1, 2]
        hook = None if MODE == "none" else lifeline.die_with_parent()
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"], preexec_fn=hook)
        print("ready", flush=True)
        time.sleep(600)
    """
)


@pytest.mark.timeout(90)
@pytest.mark.parametrize("mode", ["pidfd", "poll", "none"])
def test_children_end_with_a_killed_parent(tmp_path, mode):
    script = tmp_path / "parent.py"
    script.write_text(PARENT)
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(REPO / "src" / "ppdw_sim"), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.Popen([sys.executable, str(script), mode], env=env, stdout=subprocess.PIPE, text=True)
    tree = []
    try:
        assert proc.stdout.readline().strip() == "ready"
        tree = descendants(proc.pid)
        assert len(tree) >= 4, tree  # resource tracker, 2 pool workers, the Popen child
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
        left = survivors(tree, wait_s=10.0 if mode != "none" else 2.0)
        if mode == "none":  # the control: without the lifeline the children outlive the kill
            assert len(left) == len(tree), left
        else:
            assert not left, "\n".join(left)
    finally:
        if proc.poll() is None:
            proc.kill()
        kill_all(tree)
