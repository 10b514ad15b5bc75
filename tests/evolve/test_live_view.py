"""The evolve node's live view (``live_port``): a plain WebSocket client speaking the Foxglove
protocol gets the server info, the log's channels (topic, encoding, schema name and text), and
messages that decode to what the run recorded; a client that never reads does not slow or stop
the run, nor the other clients."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import REPO, executable
from foxglove_ws import watch
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory

sys.path.insert(0, str(REPO / "src" / "ppdw_evolve"))

from ppdw_evolve.mcap.reader import iter_raw_messages  # noqa: E402
from ppdw_evolve.store.results import ResultsStore  # noqa: E402

TINY = ["-p", "config:=configs/demo.yaml", "-p", "seeds:=2", "-p", "generations:=4", "-p", "population:=6",
        "-p", "duration_s:=1.5", "-p", "backend:=local", "-p", "workers:=1"]  # fmt: skip
GENERATIONS, SEEDS = 4, 2


def free_port() -> int:
    """A TCP port nobody listens on right now (the OS picks it)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def evolve(tmp: Path, port: int, *extra: str) -> subprocess.Popen:
    """The installed evolve node on the tiny config with the live view on ``port``."""
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", f"db:={tmp / 'run.sqlite'}",
           "-p", f"export_dir:={tmp / 'best'}", "-p", f"live_port:={port}", *extra]  # fmt: skip
    return subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def decoders(channels: dict[int, dict]) -> dict[str, object]:
    """topic -> decoder built from the advertised ros2msg schema (as Foxglove does)."""
    factory = DecoderFactory()
    out = {}
    for c in channels.values():
        schema = Schema(
            id=c["id"], name=c["schemaName"], encoding=c["schemaEncoding"], data=c["schema"].encode()
        )
        out[c["topic"]] = factory.decoder_for(c["encoding"], schema)
    return out


def canon(msg):
    """A decoded message as plain lists and dicts (CDR padding bytes are not content: rclpy leaves
    them uninitialized, so equal messages need not be equal bytes)."""
    if isinstance(msg, (list, tuple)):
        return [canon(v) for v in msg]
    if hasattr(type(msg), "__slots__"):
        return {name: canon(getattr(msg, name)) for name in type(msg).__slots__}
    return msg


@pytest.mark.timeout(180)
def test_live_view_streams_what_the_log_holds_and_a_stuck_client_slows_nothing(tmp_path):
    """One run, recorded, with two clients: one reads everything, one subscribes and never reads."""
    port = free_port()
    proc = evolve(tmp_path, port, "-p", "record:=true", "-p", f"record_dir:={tmp_path / 'logs'}")
    stop = threading.Event()
    stuck: dict = {}
    thread = threading.Thread(
        target=lambda: stuck.update(got=watch(f"ws://127.0.0.1:{port}", 150, False, stop))
    )
    thread.start()
    try:
        got = watch(f"ws://127.0.0.1:{port}", timeout_s=150)
        out, err = proc.communicate(timeout=60)
    finally:
        stop.set()
        thread.join(30)
        proc.kill()
    assert proc.returncode == 0, err
    assert got.closed, "the server did not stop with the node"
    assert f"live view: ws://127.0.0.1:{port}" in err
    assert got.server_info["op"] == "serverInfo"
    assert stuck["got"].channels, f"the stuck client never subscribed: {stuck['got'].error}"
    summary = run_summary(out)["live_view"]  # every generation committed and streamed
    assert summary["generations_streamed"] == SEEDS * GENERATIONS and summary["errors"] == 0
    with ResultsStore.open_readonly(tmp_path / "run.sqlite") as store:
        assert [store.last_generation(s) for s in range(SEEDS)] == [GENERATIONS - 1] * SEEDS

    log = list(iter_raw_messages(tmp_path / "logs" / "demo"))
    in_log = defaultdict(list)
    for raw in log:
        in_log[raw.topic].append(raw)
    advertised = {c["topic"]: (c["encoding"], c["schemaName"], c["schemaEncoding"], c["schema"])
                  for c in got.channels.values()}  # fmt: skip
    assert advertised == {topic: (raws[0].message_encoding, raws[0].type_name, raws[0].schema.encoding,
                                  raws[0].schema.data.decode()) for topic, raws in in_log.items()}  # fmt: skip

    live = defaultdict(list)
    for topic, log_ns, payload in got.messages:
        live[topic].append((log_ns, payload))
    decode = decoders(got.channels)

    def logged(topic: str) -> list:
        return [canon(decode[topic](raw.data)) for raw in in_log[topic]]

    def streamed(topic: str) -> list:
        return [canon(decode[topic](payload)) for _, payload in live[topic]]

    # every generation from the first one the client saw to the last, equal to what was logged
    live_progress = streamed("/evolve/progress")
    assert live_progress, "no progress message streamed"
    assert live_progress == logged("/evolve/progress")[-len(live_progress) :]
    last = {kv["key"]: kv["value"] for kv in live_progress[-1]["values"]}
    assert (last["seed"], last["generation"]) == (str(SEEDS - 1), str(GENERATIONS - 1))
    first = {kv["key"]: kv["value"] for kv in live_progress[0]["values"]}
    seen = {
        (s, g)
        for s in range(SEEDS)
        for g in range(GENERATIONS)
        if (s, g) >= (int(first["seed"]), int(first["generation"]))
    }

    def generation_of(result: dict) -> tuple[int, int]:
        doc = json.loads(result["data"])
        return doc["seed"], doc["generation"]

    live_results = streamed("/evolve/results")
    assert sorted(r["data"] for r in live_results) == sorted(
        r["data"] for r in logged("/evolve/results") if generation_of(r) in seen
    )
    n = len(live_progress)  # a late client first gets the last best again when it subscribes
    assert streamed("/evolve/best")[-n:] == logged("/evolve/best")[-n:]
    # the best walker: its body is one the log replays, its transforms name the log's frames
    urdfs = {
        decode["/replay/robot_description"](raw.data).data for raw in in_log["/replay/robot_description"]
    }
    live_urdfs = [decode["/replay/robot_description"](p).data for _, p in live["/replay/robot_description"]]
    assert live_urdfs and set(live_urdfs) <= urdfs
    frames = {(t.header.frame_id, t.child_frame_id) for raw in in_log["/replay/tf"]
              for t in decode["/replay/tf"](raw.data).transforms}  # fmt: skip
    assert live["/replay/tf"], "no transform streamed"
    for log_ns, payload in live["/replay/tf"]:
        tf = decode["/replay/tf"](payload)
        assert {(t.header.frame_id, t.child_frame_id) for t in tf.transforms} <= frames
        assert {t.header.stamp.sec * 1_000_000_000 + t.header.stamp.nanosec for t in tf.transforms} == {
            log_ns
        }
    stamps = [ns for ns, _ in live["/replay/joint_states"]]
    steps = np.diff(stamps)
    assert np.isclose(np.median(steps[steps > 0]), 0.04e9, rtol=1e-3)  # 25 Hz replay frames, as logged


def run_summary(stdout: str) -> dict:
    """The YAML summary evolve prints last."""
    return yaml.safe_load(stdout[stdout.index("config:") :])


@pytest.mark.timeout(120)
def test_live_view_thread_never_waits_for_a_stuck_client():
    """In process, with a 4-message outbox: thousands of messages to a client that never reads
    are dropped by the server, the view's thread streams every generation, and a reading client
    still gets the newest ones."""
    from ppdw_evolve.evolution.run import GenerationRecord
    from ppdw_evolve.live.view import LiveView
    from ppdw_sim.experiment.config import load_config

    config = load_config(REPO / "configs" / "demo.yaml").with_overrides(duration_s=0.5)
    rng = np.random.default_rng(1)
    loci = rng.integers(-100, 101, size=(6, 10)) / 100.0  # genomes live on the 0.01 grid
    port = free_port()
    view = LiveView(config, port, backlog=4, queue_size=1000)
    view.start()
    stop = threading.Event()
    stuck: dict = {}
    thread = threading.Thread(target=lambda: stuck.update(got=watch(view.url, 60, False, stop)))
    thread.start()
    try:
        deadline = time.monotonic() + 30
        while "/evolve/progress" not in view.stats.subscribed_topics and time.monotonic() < deadline:
            time.sleep(0.05)
        n = 300
        for g in range(n):
            results = [{"fitness": float(f)} for f in rng.uniform(-1, 1, 6)]
            view.on_generation(
                GenerationRecord(0, g, loci, results, loci[0].tolist(), {"fitness": 1.0}, 0, 0)
            )
        deadline = time.monotonic() + 60
        while (
            view.stats.generations_streamed + view.stats.generations_dropped < n
            and time.monotonic() < deadline
        ):
            time.sleep(0.05)
        assert view.stats.generations_streamed + view.stats.generations_dropped == n
        assert view.stats.generations_dropped == 0  # the queue (1000) never filled: the thread kept up
        assert view.stats.walkers == 1 and view.stats.errors == 0
        reader: dict = {}
        reading = threading.Thread(target=lambda: reader.update(got=watch(view.url, 10)))
        reading.start()
        time.sleep(3.0)  # let it subscribe and see the walker loop
    finally:
        view.close()
        stop.set()
        thread.join(30)
    reading.join(15)
    assert stuck["got"].channels
    assert any(topic == "/replay/tf" for topic, _, _ in reader["got"].messages)


def test_bad_live_port_is_refused(tmp_path):
    proc = subprocess.run([str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY,
                           "-p", f"db:={tmp_path / 'x.sqlite'}", "-p", "live_port:=70000"],
                          cwd=REPO, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert proc.returncode != 0
    assert "live_port must be 0 (off) or a TCP port 1..65535" in proc.stderr + proc.stdout
    assert "Traceback" not in proc.stderr


def test_a_taken_live_port_is_a_clear_error(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        proc = subprocess.run([str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY,
                               "-p", f"db:={tmp_path / 'x.sqlite'}", "-p", f"live_port:={port}"],
                              cwd=REPO, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert f"cannot listen on 127.0.0.1:{port}" in proc.stderr
    assert "Traceback" not in proc.stderr
