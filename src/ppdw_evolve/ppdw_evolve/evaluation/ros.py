"""The `ros` backend: genomes go to `sim` nodes as their `genome` parameter, results come back on
each node's `~/result`.

Nodes named `sim` already in the graph are used, except the ones another evolve process started
for itself (namespace ``/ppdw_eval_<its pid>_<i>``: two runs on one machine never share nodes);
with none, `workers` installed `sim` executables are started, each in its own namespace, and
stopped on close (they also get SIGKILL if this process
dies, through PR_SET_PDEATHSIG). Genomes go out in requests of up to ``batch_genomes`` (the
node's `genomes` parameter; fewer when few are queued, so every node gets some: one request per
few genomes instead of one per genome, whose round trip costs ~3 ms here, more than a MuJoCo
episode), and each node holds up to ``per_node`` requests at once (the one it runs and one queued,
so the round trip of a result overlaps the next episode; its `queue` is set for that);
several batches (``submit``) share the nodes in submission order. A node that disappears or passes
`episode_timeout_s` has its running and queued genomes re-queued on other nodes; a genome a node
refuses for any reason other than "busy" raises :class:`EvaluationError` with that reason.

With perturbed conditions (robust fitness) each genome goes out with the node's `conditions`
parameter (their JSON list; "" = nominal) in the same request, and a result counts only if it
echoes the same `condition_set`. Each batch (``submit``) carries its own conditions (concurrent
seeds: different sets on the same nodes); queued and re-dispatched genomes keep theirs.

The caller owns the rclpy node and must spin it in another thread while `evaluate` runs. The
node processes live in ``sim_processes``, the bookkeeping of genomes in flight in ``tasks``.
"""

from __future__ import annotations

import json
import logging
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
from rcl_interfaces.srv import SetParameters
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from std_msgs.msg import String

from ppdw_evolve.evaluation.base import EvaluationError, Evaluator
from ppdw_evolve.evaluation.batch import Batch
from ppdw_evolve.evaluation.sim_processes import SimWorker, spawn_sims, started_by_another_evolve, stop_sims
from ppdw_evolve.evaluation.tasks import TaskTable

log = logging.getLogger(__name__)
RECORD_ONLY_KEYS = ("loci", "config", "episode", "condition_set")


def condition_set_json(conditions: list | None) -> str:
    """The sim node's `conditions` parameter for a list of conditions ("" for None: nominal)."""
    if conditions is None:
        return ""
    return json.dumps([c if isinstance(c, dict) else c.to_dict() for c in conditions], sort_keys=True)


class RosEvaluator(Evaluator):
    """Evaluate genomes on the sim nodes of a ROS graph (see module docstring)."""

    def __init__(
        self,
        node: Node,
        config_path: str,
        workers: int,
        episode_timeout_s: float = 120.0,
        discover_s: float = 1.5,
        startup_timeout_s: float = 60.0,
        per_node: int = 2,
        batch_genomes: int = 8,
    ) -> None:
        """``per_node``: requests a node holds at once (the one it runs and one queued keep it busy
        while a result travels back); ``batch_genomes``: genomes per request at most."""
        self.node = node
        self.config_path = str(Path(config_path).resolve())
        self.workers = workers
        self.timeout_s = episode_timeout_s
        self._cv = threading.Condition()
        self._sims: dict[str, SimWorker] = {}
        self._procs: list[subprocess.Popen] = []
        self.per_node = int(per_node)
        self.batch_genomes = max(1, int(batch_genomes))
        self._error: str | None = None
        self._book = TaskTable()  # every genome submitted and not collected, and its result
        self._subs = []
        found: dict[str, subprocess.Popen | None] = dict.fromkeys(self._discover(discover_s))
        if found:
            log.info("using %d sim node(s) found in the graph: %s", len(found), ", ".join(found))
        else:
            found = spawn_sims(workers, self.config_path, self._procs)
        for fqn, proc in found.items():
            self._attach(fqn, proc)
        self._wait_ready(startup_timeout_s)

    # ------------------------------------------------------------------ graph
    def _discover(self, wait_s: float) -> list[str]:
        """Sim nodes in the graph, waiting up to wait_s for the first and 0.5 s more for the others."""
        deadline = time.monotonic() + wait_s
        while True:
            names = sorted(
                (ns.rstrip("/") + "/" + name)
                for name, ns in self.node.get_node_names_and_namespaces()
                if name == "sim" and not started_by_another_evolve(ns.rstrip("/") + "/" + name)
            )
            if names and deadline - time.monotonic() > 0.5:
                deadline = time.monotonic() + 0.5
            if time.monotonic() > deadline:
                return names
            time.sleep(0.1)

    def _attach(self, fqn: str, proc: subprocess.Popen | None) -> None:
        client = self.node.create_client(SetParameters, f"{fqn}/set_parameters")
        worker = SimWorker(fqn, client, proc)
        self._sims[fqn] = worker
        sub = self.node.create_subscription(
            String, f"{fqn}/result", lambda msg, w=worker: self._on_result(w, msg), QoSProfile(depth=100)
        )
        self._subs.append(sub)

    def _wait_ready(self, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        for w in self._sims.values():
            while not w.client.wait_for_service(timeout_sec=0.2):
                if w.process is not None and w.process.poll() is not None:
                    raise EvaluationError(f"sim {w.fqn} exited with code {w.process.returncode} at start")
                if time.monotonic() > deadline:
                    raise EvaluationError(f"sim {w.fqn}: no parameter service after {timeout_s:.0f} s")
        # A service can be visible to us before the server has matched our response reader, so an
        # answer may be lost: re-send the (idempotent) config until every node has acknowledged it.
        while True:
            for w in self._sims.values():
                if not w.ready:
                    self._send_config(w)
            with self._cv:
                done = self._cv.wait_for(
                    lambda: all(w.ready for w in self._sims.values()) or self._error, 2.0
                )
                if self._error:
                    raise EvaluationError(self._error)
            if done:
                return
            if time.monotonic() > deadline:
                raise EvaluationError("sim nodes did not accept the config in time")

    def _send_config(self, w: SimWorker) -> None:
        queue = self.per_node * self.batch_genomes - 1  # the running genome + every other one sent
        params = [
            Parameter("config", Parameter.Type.STRING, self.config_path),
            Parameter("queue", Parameter.Type.INTEGER, queue),
        ]
        self._set(w, params, self._on_config)

    def _set(self, w: SimWorker, params: list[Parameter], done) -> None:
        req = SetParameters.Request(parameters=[p.to_parameter_msg() for p in params])
        future = w.client.call_async(req)
        future.add_done_callback(lambda f, w=w: done(w, f))

    def _on_config(self, w: SimWorker, future) -> None:
        with self._cv:
            res = future.result()
            if res is None or not res.results[0].successful:
                reason = res.results[0].reason if res else "no answer"
                if "busy" in reason:  # a node that joined mid-episode: try again shortly
                    threading.Timer(0.2, self._send_config, args=(w,)).start()
                    return
                self._error = f"sim {w.fqn} refused config {self.config_path}: {reason}"
            else:
                w.ready = True
            self._cv.notify_all()

    # ------------------------------------------------------------------ evaluation
    def _on_sent(self, w: SimWorker, tasks: list[int], future) -> None:
        with self._cv:
            res = future.result()  # one result per parameter: conditions, then genome(s)
            failed = [r for r in res.results if not r.successful] if res is not None else None
            if failed == []:
                return
            reason = failed[0].reason if failed else "no answer"
            sent = set(tasks)
            w.in_flight = [(t, k) for t, k in w.in_flight if t not in sent]
            w.requests = [r for r in w.requests if not r <= sent]
            if "busy" in reason:  # its queue is full (an older node, or a late result): retry soon
                self._book.requeue(tasks)
                w.retry_at = time.monotonic() + 0.05
            else:
                self._error = f"sim {w.fqn} refused a genome: {reason}"
            self._cv.notify_all()

    def _on_result(self, w: SimWorker, msg: String) -> None:
        with self._cv:
            try:
                record = json.loads(msg.data)
            except json.JSONDecodeError:
                log.warning("sim %s: unparsable result ignored", w.fqn)
                return
            key = (tuple(record.get("loci") or ()), str(record.get("condition_set", "")))
            if "error" in record:
                self._error = f"sim {w.fqn} failed on a genome: {record['error']}"
            else:  # the answer for its genome, or a late one for a genome re-queued elsewhere
                result = {k: v for k, v in record.items() if k not in RECORD_ONLY_KEYS}
                self._book.record(key, result)  # also identical genomes (results are deterministic)
            done = next((i for i, (_, k) in enumerate(w.in_flight) if k == key), None)
            if done is not None:
                del w.in_flight[done]
            w.since = time.monotonic()
            self._cv.notify_all()

    def _requeue(self, w: SimWorker) -> None:
        self._book.requeue([task for task, _ in w.in_flight])
        w.in_flight = []
        w.requests = []

    @staticmethod
    def _open_requests(w: SimWorker) -> int:
        """Requests of ``w`` with a task still in flight (answered ones are forgotten)."""
        flying = {t for t, _ in w.in_flight}
        w.requests = [r for r in w.requests if r & flying]
        return len(w.requests)

    def _request_size(self) -> int:
        """Genomes for the next request: batch_genomes, fewer when the queue would not give every
        live node a full request or two (so no node waits while another holds the last genomes)."""
        nodes = max(1, sum(1 for w in self._sims.values() if w.alive and w.ready))
        return max(1, min(self.batch_genomes, self._book.queued() // (2 * nodes)))

    def _check_health(self) -> None:
        graph = self.node.get_node_names_and_namespaces()
        live = {ns.rstrip("/") + "/" + n for n, ns in graph}
        if not self._procs:  # using the graph's sim nodes: take on ones that appear later too
            joined = (f for f in live if f.endswith("/sim") and f not in self._sims)
            for fqn in sorted(f for f in joined if not started_by_another_evolve(f)):
                log.info("sim node %s joined", fqn)
                self._attach(fqn, None)
                self._send_config(self._sims[fqn])
        now = time.monotonic()
        for w in self._sims.values():
            dead = (w.process is not None and w.process.poll() is not None) or (
                w.process is None and w.fqn not in live
            )
            if dead and w.alive:
                log.warning("sim %s is gone; re-queueing its %d genome(s)", w.fqn, len(w.in_flight))
                w.alive = False
            timed_out = bool(w.in_flight) and now - w.since > self.timeout_s
            if w.in_flight and (not w.alive or timed_out):
                if timed_out and w.alive:
                    # Re-queue; the node stays in use (a lost request or a slow episode is not death)
                    # but waits a moment so that another idle node takes the genomes first.
                    log.warning("sim %s passed episode_timeout_s; its %d genome(s) re-queued", w.fqn,
                                len(w.in_flight))  # fmt: skip
                    w.retry_at = now + 1.0
                self._requeue(w)

    def _dispatch(self) -> None:
        """Give every ready node up to ``per_node`` requests of genomes that share a condition set
        (under the lock)."""
        now = time.monotonic()
        for w in self._sims.values():
            while w.alive and w.ready and self._open_requests(w) < self.per_node and now >= w.retry_at:
                batch = self._book.next_queued_batch(self._request_size())
                if not batch:
                    break
                if not w.in_flight:
                    w.since = now
                w.in_flight.extend(batch)
                tasks = [t for t, _ in batch]
                w.requests.append(set(tasks))
                cset = batch[0][1][1]
                if len(batch) == 1:
                    genomes = Parameter("genome", Parameter.Type.DOUBLE_ARRAY, list(batch[0][1][0]))
                else:
                    flat = [x for _, (loci, _) in batch for x in loci]
                    genomes = Parameter("genomes", Parameter.Type.DOUBLE_ARRAY, flat)
                params = [Parameter("conditions", Parameter.Type.STRING, cset), genomes]
                self._set(w, params, lambda wk, f, ts=tasks: self._on_sent(wk, ts, f))

    def submit(self, genomes: np.ndarray, conditions: list | None = None) -> Batch:
        """Queue one task per genome under ``conditions`` (sent to the nodes by ``wait_first``)."""
        rows = np.asarray(genomes, dtype=float)
        if rows.ndim != 2:
            raise ValueError(f"genomes must be 2-D (population, n_loci), got shape {rows.shape}")
        cset = condition_set_json(conditions)
        ids = []
        with self._cv:
            for row in rows.tolist():
                ids.append(self._book.add((tuple(row), cset)))
            self._dispatch()
        return Batch(rows, handle=ids, conditions=conditions)

    def wait_first(self, batches) -> Batch:
        """The first batch whose genomes all have results (blocks; dispatches and checks health)."""
        last_health = 0.0
        while True:
            with self._cv:
                if self._error:
                    raise EvaluationError(self._error)
                for b in batches:
                    if b.done:
                        return b
                    results = self._book.collect(b.handle)
                    if results is not None:
                        b.results = results
                        return b
                if not any(w.alive for w in self._sims.values()):
                    raise EvaluationError("every sim node is gone")
                self._dispatch()
                self._cv.wait(timeout=0.2)
            if time.monotonic() - last_health > 0.5:
                with self._cv:
                    self._check_health()
                last_health = time.monotonic()
            if not self.node.context.ok():
                raise KeyboardInterrupt

    def cancel(self, batches) -> None:
        """Drop the batches' tasks (those already on a node finish; their results are ignored)."""
        with self._cv:
            for b in batches:
                self._book.drop(b.handle or [])

    def evaluate(self, genomes: np.ndarray, conditions: list | None = None) -> list[dict]:
        """Results in input order (robust ones with ``conditions``); blocks until every genome has one."""
        return self._evaluate_as_batch(genomes, conditions)

    def close(self) -> None:
        """Stop the sim processes this evaluator started (SIGINT, then SIGKILL)."""
        stop_sims(self._procs)
        self._procs.clear()
