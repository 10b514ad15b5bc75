"""kill -9 of the installed `evolve` while it evaluates leaves none of its processes running, on
every backend: the local pool's workers and resource tracker, the ros backend's sim nodes, the
embedded Dask LocalCluster's worker processes. The descendants are collected from /proc before
the kill (tests/proc_tree.py)."""

from __future__ import annotations

import signal
import subprocess
import threading
import time

import pytest
from conftest import REPO, executable
from proc_tree import descendants, kill_all, survivors

RUN = ["-p", "config:=configs/demo.yaml", "-p", "seeds:=2", "-p", "generations:=50", "-p", "population:=6",
       "-p", "duration_s:=1.5", "-p", "workers:=2"]  # fmt: skip
MIN_CHILDREN = {"local": 3, "ros": 2, "dask": 2}  # pool workers + tracker; sim nodes; Dask workers


@pytest.mark.timeout(180)
@pytest.mark.parametrize("backend", ["local", "ros", "dask"])
def test_kill9_of_evolve_leaves_no_process(tmp_path, backend):
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *RUN, "-p", f"backend:={backend}",
           "-p", f"db:={tmp_path / 'run.sqlite'}", "-p", f"export_dir:={tmp_path / 'best'}"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
    reader.start()
    tree = []
    try:
        deadline = time.monotonic() + 120
        while proc.poll() is None and time.monotonic() < deadline and not any(" gen " in x for x in lines):
            time.sleep(0.05)  # a generation is done: every evaluating process runs
        assert proc.poll() is None, "".join(lines)
        tree = descendants(proc.pid)
        assert len(tree) >= MIN_CHILDREN[backend], (tree, "".join(lines))
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
        left = survivors(tree, wait_s=15.0)
        assert not left, "outlived kill -9 of evolve:\n" + "\n".join(left)
    finally:
        if proc.poll() is None:
            proc.kill()
        kill_all(tree)
