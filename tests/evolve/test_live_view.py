"""The evolve node's live view (``live_port``): a plain WebSocket client speaking the Foxglove
protocol gets the server info (capabilities ``time`` and ``parameters``), the server's clock,
the log's channels (topic, encoding, schema name and text), and messages that decode to what the
run recorded; every walk is shown to its end; ``live_seed`` (a parameter) picks the seed; a
client that never reads does not slow or stop the run, nor the other clients."""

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
from foxglove_ws import LEGACY_SUBPROTOCOL, SUBPROTOCOL, handshake, watch
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory
from rclpy.serialization import deserialize_message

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
    assert {"time", "parameters"} <= set(got.server_info["capabilities"])
    check_clock(got)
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

    live_results = {r["data"] for r in streamed("/evolve/results")}  # paced: after their progress
    assert len(live_results) == len(streamed("/evolve/results"))
    assert live_results <= {r["data"] for r in logged("/evolve/results")}
    assert {r["data"] for r in logged("/evolve/results") if generation_of(r) in seen} <= live_results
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
    # every walk is shown to its end: each loop but the last (cut by the end of the run) is one
    # whole replay of the log, and a walker changes only between loops
    walks = [positions(decode["/replay/joint_states"](raw.data) for raw in group)
             for group in split_loops(in_log["/replay/joint_states"], lambda raw: raw.log_time_ns)]  # fmt: skip
    starts = {ns for ns, _ in live["/replay/robot_description"]}
    loops = [positions(decode["/replay/joint_states"](p) for _, p in group)
             for group in split_loops(live["/replay/joint_states"], lambda m: m[0], starts)]  # fmt: skip
    assert loops  # how many depends on the run's speed (2 s per loop); the in-process test below has several
    for loop in loops[:-1]:
        assert loop in walks, "a walk was cut short or is not one the log replays"
    assert any(walk[: len(loops[-1])] == loops[-1] for walk in walks)


def positions(joint_states) -> list[tuple[float, ...]]:
    """The joint positions of a sequence of JointState messages."""
    return [tuple(js.position) for js in joint_states]


def split_loops(messages: list, stamp, starts: set[int] = frozenset()) -> list[list]:
    """Messages of a walk replay cut into loops: a stamp in ``starts`` (the log times of the
    ``robot_description`` that begins each loop) or a gap of more than 0.1 s (25 Hz frames within
    a loop, 0.5 s or more between loops and replays) starts a new one; a late client's repeat of
    the pose on screen (a stamp not after the last one) is left out."""
    loops: list[list] = []
    last = None
    for m in messages:
        t = stamp(m)
        if last is not None and t <= last:
            continue
        if last is None or t - last > 100_000_000 or t in starts:
            loops.append([])
        loops[-1].append(m)
        last = t
    return loops


def check_clock(got) -> None:
    """The server's clock: times arrive all along (each step of the view, >= 10 Hz), never go
    back, and no message is stamped after the latest one (players stamp with it)."""
    assert got.times, "no server time received"
    assert got.times == sorted(got.times)
    span_s = (got.times[-1] - got.times[0]) / 1e9
    assert len(got.times) >= 8 * span_s
    assert max(log_ns for _, log_ns, _ in got.messages) <= got.times[-1]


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
        wait_for(lambda: view.stats.walkers == 1)  # re-simulated after the generations are streamed
        assert view.stats.errors == 0
        # a new client subscribes and sees the walker loop. With a 4-message outbox the server may
        # drop a client whose control queue (advertise, time, status) fills before it reads, as it
        # drops the stuck one; apps reconnect, and so does this reader, until it sees the walker.
        deadline, tries, seen = time.monotonic() + 45, 0, False
        while not seen and time.monotonic() < deadline:
            got = watch(view.url, 5)
            tries += 1
            seen = any(topic == "/replay/tf" for topic, _, _ in got.messages)
        assert seen, f"no /replay/tf in {tries} connections (last: closed={got.closed}, error={got.error})"
    finally:
        view.close()
        stop.set()
        thread.join(30)
    assert stuck["got"].channels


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


def test_both_subprotocol_offers_of_current_apps_connect_the_legacy_one_alone_is_refused():
    """foxglove-sdk 0.30 accepts only ``foxglove.sdk.v1``; Lichtblick >= 1.22.1 offers both names,
    Foxglove's app the new one; a client offering only ``foxglove.websocket.v1`` (the default of
    ``@foxglove/ws-protocol``, Lichtblick <= 1.22.0) gets HTTP 400 (docs/foxglove.md)."""
    from ppdw_evolve.live.view import LiveView
    from ppdw_sim.experiment.config import load_config

    view = LiveView(load_config(REPO / "configs" / "demo.yaml"), free_port(), linger_s=0)
    view.start()
    try:
        assert handshake(view.url, [SUBPROTOCOL]) == (101, SUBPROTOCOL)
        assert handshake(view.url, [LEGACY_SUBPROTOCOL, SUBPROTOCOL]) == (101, SUBPROTOCOL)
        assert handshake(view.url, [LEGACY_SUBPROTOCOL]) == (400, None)
    finally:
        view.close()


def record(seed: int, generation: int, loci: np.ndarray, best: int, fitness: float):
    """A committed generation whose best so far is ``loci[best]`` (found now) with ``fitness``."""
    from ppdw_evolve.evolution.run import GenerationRecord

    results = [{"fitness": fitness if i == best else 0.0} for i in range(len(loci))]
    return GenerationRecord(seed, generation, loci, results, loci[best].tolist(), {"fitness": fitness},
                            generation, best)  # fmt: skip


def wait_for(condition, timeout_s: float = 30.0) -> None:
    """Poll until ``condition()`` (the view's thread works at its own pace)."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "timed out waiting for the live view"
        time.sleep(0.02)


@pytest.mark.timeout(120)
def test_a_newer_best_waits_for_the_walk_to_end_and_live_seed_picks_the_seed():
    """In process, two seeds: the run's best (seed 0) walks first; seed 0's newer best starts only
    when that walk has ended; a client sets ``live_seed`` to 1 and seed 1's walker shows at once,
    not seed 0's better one; a bad value is refused with a status line and changes nothing."""
    from ppdw_evolve.live.view import LiveView
    from ppdw_evolve.mcap.run_recorder import walk_frames
    from ppdw_sim.experiment.config import load_config

    config = load_config(REPO / "configs" / "demo.yaml").with_overrides(duration_s=0.6, seeds=2)
    loci = np.random.default_rng(3).integers(-100, 101, size=(3, 10)) / 100.0
    walk = {name: [tuple(f.positions) for f in walk_frames(config, loci[i].tolist(), 4)[1]]
            for name, i in (("A", 0), ("A2", 1), ("B", 2))}  # fmt: skip
    view = LiveView(config, free_port(), linger_s=0.5)
    view.start()
    got: dict = {}
    reader = threading.Thread(target=lambda: got.update(r=watch(view.url, 60)))
    reader.start()

    def control(*requests: dict) -> list[dict]:
        """Send requests from a second client; its replies (parameterValues, status)."""
        return watch(view.url, 1.5, requests=[(0.1 * i, r) for i, r in enumerate(requests)]).ops

    def walker() -> str:
        return view.controls.values()["live_walker"]

    try:
        wait_for(lambda: "/replay/joint_states" in view.stats.subscribed_topics)
        view.on_generation(record(0, 0, loci, 0, 2.0))  # A: the run's best
        view.on_generation(record(1, 0, loci, 2, 1.0))  # B
        wait_for(lambda: walker().startswith("seed=0 generation=0"))
        view.on_generation(record(0, 1, loci, 1, 3.0))  # A2 while A walks: waits for its end
        wait_for(lambda: walker().startswith("seed=0 generation=1"))
        time.sleep(0.3)  # A2 walks
        ops = control({"op": "setParameters", "parameters": [{"name": "live_seed", "value": 1}], "id": "set"})
        assert {
            "op": "parameterValues",
            "parameters": [{"name": "live_seed", "value": 1}],
            "id": "set",
        } in ops
        wait_for(lambda: walker().startswith("seed=1"))
        ops = control({"op": "setParameters", "parameters": [{"name": "live_seed", "value": 7}], "id": "bad"},
                      {"op": "getParameters", "parameterNames": [], "id": "get"})  # fmt: skip
        time.sleep(1.5)  # B walks a whole loop
    finally:
        view.close()
        reader.join(30)
    replies = {op.get("id"): op for op in ops if op["op"] == "parameterValues"}
    assert replies["bad"]["parameters"] == [{"name": "live_seed", "value": 1}]  # unchanged
    values = {p["name"]: p["value"] for p in replies["get"]["parameters"]}
    assert values == {"live_seed": 1, "live_walker": "seed=1 generation=0 fitness=1.0", "seeds": [0, 1]}
    status = [op["message"] for op in ops if op["op"] == "status"]
    assert status == [
        "live view: live_seed must be -1 (the run's best) or one of the run's seeds [0, 1], got 7"
    ]
    r = got["r"]
    check_clock(r)
    from sensor_msgs.msg import JointState

    js = [(ns, p) for topic, ns, p in r.messages if topic == "/replay/joint_states"]
    starts = {ns for topic, ns, _ in r.messages if topic == "/replay/robot_description"}
    loops = [positions(deserialize_message(p, JointState) for _, p in group)
             for group in split_loops(js, lambda m: m[0], starts)]  # fmt: skip
    names = []
    for loop in loops:
        fits = [n for n, w in walk.items() if w[: len(loop)] == loop]  # every walk starts at rest:
        assert fits, "a loop that is no walker's walk"  # a short loop may fit several walks
        name = names[-1][0] if names and names[-1][0] in fits else fits[0]
        names.append((name, loop == walk[name]))
    shown = [n for i, (n, _) in enumerate(names) if i == 0 or names[i - 1][0] != n]
    assert shown == ["A", "A2", "B"]  # seed 0's better A2 never replaced B: one seed at a time
    a_loops = [whole for n, whole in names if n == "A"]
    assert a_loops and all(a_loops)  # A walked to its end before A2 started
    cut = [i for i, (n, whole) in enumerate(names) if not whole]
    assert all(names[i][0] == "A2" and names[i + 1][0] == "B" for i in cut if i + 1 < len(names))
    assert any(whole for n, whole in names if n == "B")
