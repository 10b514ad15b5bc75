"""The ``sim`` nodes the ``ros`` backend drives: the installed executable, the processes an evolve
process starts for itself, and what the backend knows of each node (:class:`SimWorker`).

Spawned nodes run in namespaces ``/ppdw_eval_<evolve pid>_<i>`` (so another evolve process on the
machine leaves them alone, :func:`started_by_another_evolve`) and get SIGKILL from the kernel if the
evolve process dies, through PR_SET_PDEATHSIG (``ppdw_sim.lifeline.die_with_parent``). SIGKILL, not
SIGTERM: a node that serves one evolve process has nothing to finish once it is gone, and rclpy's
SIGTERM handling can miss a signal (a sim node was seen to stay in its wait set after one, once in
about 40 kills under load), so its end must not depend on a handler.
"""

from __future__ import annotations

import logging
import os
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

from ppdw_sim.lifeline import die_with_parent

from ppdw_evolve.evaluation.base import EvaluationError
from ppdw_evolve.evaluation.tasks import TaskKey

log = logging.getLogger(__name__)


def sim_executable() -> Path:
    """The installed `sim` executable (what `ros2 run ppdw_sim sim` starts)."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        path = Path(get_package_prefix("ppdw_sim")) / "lib" / "ppdw_sim" / "sim"
    except PackageNotFoundError:
        raise EvaluationError("ppdw_sim is not installed: source ros_ws/install/setup.bash") from None
    if not path.exists():
        raise EvaluationError(f"{path} missing: build the workspace")
    return path


SPAWN_PREFIX = "ppdw_eval_"


def started_by_another_evolve(fqn: str, own_pid: int | None = None) -> bool:
    """True for a sim node another evolve process started for itself (/ppdw_eval_<pid>_<i>/sim)."""
    first = fqn.strip("/").split("/")[0]
    if not first.startswith(SPAWN_PREFIX):
        return False
    pid = first[len(SPAWN_PREFIX) :].split("_")[0]
    return pid.isdigit() and int(pid) != (os.getpid() if own_pid is None else own_pid)


def spawn_sims(n: int, config_path: str, procs: list[subprocess.Popen]) -> dict[str, subprocess.Popen]:
    """Start ``n`` sim nodes on ``config_path``, one namespace each; returns fully qualified node
    name -> process, and appends each process to ``procs`` as soon as it runs."""
    exe = sim_executable()
    tag = f"{SPAWN_PREFIX}{os.getpid()}"
    out: dict[str, subprocess.Popen] = {}
    for i in range(n):
        ns = f"/{tag}_{i}"
        cmd = [str(exe), "--ros-args", "-r", f"__ns:={ns}", "-p", f"config:={config_path}",
               "-p", "joint_state_rate:=0.0", "--log-level", "warn"]  # fmt: skip
        proc = subprocess.Popen(cmd, preexec_fn=die_with_parent(signal.SIGKILL), stdin=subprocess.DEVNULL)
        procs.append(proc)
        out[f"{ns}/sim"] = proc
    log.info("started %d sim node(s): %s", n, ", ".join(out))
    return out


def stop_sims(procs: list[subprocess.Popen], grace_s: float = 5.0) -> None:
    """Stop ``procs``: SIGINT, then SIGKILL for those still running after ``grace_s`` (s) in all."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    deadline = time.monotonic() + grace_s
    for p in procs:
        try:
            p.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


@dataclass
class SimWorker:
    """One sim node: its fully qualified name, clients, and what it is doing."""

    fqn: str
    client: object
    process: subprocess.Popen | None = None
    in_flight: list[tuple[int, TaskKey]] = field(default_factory=list)
    """(task id, (loci, condition set)) sent to it: the running one first, then its queued ones."""
    requests: list[set[int]] = field(default_factory=list)
    """The task ids of each request sent to it whose tasks are not all answered (at most per_node)."""
    since: float = 0.0  # when its first in-flight task started (sent to an idle node, or the last result)
    alive: bool = True
    ready: bool = False
    retry_at: float = 0.0  # after a "busy" refusal, wait before sending again
