"""The evolve node over a real ROS graph: backends agree bit for bit, crashes resume exactly,
sim nodes may die, bad input is refused, and no sim process outlives the node."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from conftest import REPO, executable

sys.path.insert(0, str(REPO / "src" / "ppdw_evolve"))

from ppdw_evolve.store.results import ResultsStore  # noqa: E402

TINY = ["-p", "config:=configs/demo.yaml", "-p", "seeds:=2", "-p", "generations:=3", "-p", "population:=6",
        "-p", "duration_s:=1.5"]  # fmt: skip


def evolve_cmd(db: Path, *extra: str) -> list[str]:
    """Command line of the installed evolve node."""
    return [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", f"db:={db}",
            "-p", f"export_dir:={db.parent / 'best'}", *extra]  # fmt: skip


def run_evolve(db: Path, *extra: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """Run evolve to completion."""
    return subprocess.run(evolve_cmd(db, *extra), cwd=REPO, capture_output=True, text=True, timeout=timeout)


def content(db: Path) -> dict:
    """Every committed row except timestamps and the run's code version/start."""
    with ResultsStore.open_readonly(db) as store:
        return store.content()


def sim_processes() -> list[int]:
    """PIDs of installed sim executables started by evolve nodes of this test session."""
    out = subprocess.run(
        ["pgrep", "-f", "lib/ppdw_sim/sim .*__ns:=/ppdw_eval_"], capture_output=True, text=True
    )
    pids = [int(p) for p in out.stdout.split()]
    mine = []
    for pid in pids:
        try:
            env = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
        except OSError:
            continue
        if f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}".encode() in env:
            mine.append(pid)
    return mine


def wait_no_sims(timeout_s: float = 10.0) -> list[int]:
    """Wait until no sim of ours runs; returns the survivors."""
    deadline = time.monotonic() + timeout_s
    while (left := sim_processes()) and time.monotonic() < deadline:
        time.sleep(0.2)
    return left


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict:
    """The tiny run on the local backend with one worker, one seed at a time: the reference every
    other run (all seeds in flight, the default) must equal."""
    db = tmp_path_factory.mktemp("ref") / "run.sqlite"
    proc = run_evolve(db, "-p", "backend:=local", "-p", "workers:=1", "-p", "concurrent_seeds:=1")
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return content(db)


def stop_paused_sim(proc: subprocess.Popen, wait_s: float) -> None:
    """Resume a sim node the test may have paused with SIGSTOP, Ctrl-C it, and kill it if it lingers."""
    proc.send_signal(signal.SIGCONT)
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(wait_s)
    except subprocess.TimeoutExpired:
        proc.kill()


@pytest.mark.timeout(180)
@pytest.mark.parametrize(
    "backend,workers", [("ros", 2), ("ros", 1), ("local", 2), ("dask", 2)], ids=lambda v: str(v)
)
def test_backends_bit_identical(tmp_path, reference, backend, workers):
    db = tmp_path / "run.sqlite"
    proc = run_evolve(db, "-p", f"backend:={backend}", "-p", f"workers:={workers}")
    assert proc.returncode == 0, proc.stderr + proc.stdout
    got = content(db)
    assert got["individual"] == reference["individual"]
    assert got["generation"] == reference["generation"]
    assert "seed 1 gen 3/3" in proc.stdout and "evals/s" in proc.stdout
    best = sorted((tmp_path / "best").glob("best_seed*.json"))
    assert [p.name for p in best] == ["best_seed0.json", "best_seed1.json"]
    assert not wait_no_sims()


@pytest.mark.timeout(240)
def test_kill9_then_resume_equals_uninterrupted(tmp_path, reference):
    db = tmp_path / "run.sqlite"
    record = ("-p", "record:=true", "-p", f"record_dir:={tmp_path / 'logs'}")
    proc = subprocess.Popen(evolve_cmd(db, "-p", "backend:=ros", "-p", "workers:=2", *record), cwd=REPO,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        deadline = time.monotonic() + 90
        committed = 0
        while committed < 2 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
            if db.exists():
                try:
                    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as conn:
                        committed = conn.execute("SELECT COUNT(*) FROM generation").fetchone()[0]
                except sqlite3.Error:
                    pass
        assert proc.poll() is None, "run finished before it could be killed"
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert committed >= 2
    assert not wait_no_sims(), "sim processes outlived a kill -9 of the evolve node"
    again = run_evolve(db, "-p", "backend:=ros", "-p", "workers:=2", *record)
    assert again.returncode != 0 and "resume" in (again.stderr + again.stdout)
    resumed = run_evolve(db, "-p", "backend:=ros", "-p", "workers:=2", "-p", "resume:=true", *record)
    assert resumed.returncode == 0, resumed.stderr + resumed.stdout
    got = content(db)
    assert got["individual"] == reference["individual"]
    assert got["generation"] == reference["generation"]
    assert got["ga_state"] == reference["ga_state"]
    # the run's log: both processes' files, indexed, each committed generation marked exactly once
    from ppdw_evolve.mcap.reader import iter_decoded, part_paths, scan

    folder = tmp_path / "logs" / "demo"
    files = part_paths(folder)
    names = [f.name for f in files]  # one file only if the kill came after the last commit
    assert names in (["demo_0.mcap"], ["demo_0.mcap", "demo_1.mcap"]), names
    assert all(scan(f).indexed for f in files)
    marks = [{kv.key: kv.value for kv in m.values} for _, m in iter_decoded(folder, ["/evolve/progress"])]
    pairs = [(int(v["seed"]), int(v["generation"])) for v in marks]
    assert sorted(pairs) == [(s, g) for s in (0, 1) for g in range(3)] and len(set(pairs)) == len(pairs)


def start_sim(ns: str, log: Path) -> subprocess.Popen:
    """An external sim node in the graph (the evolve node must find and use it); waits until ready."""
    cmd = [str(executable("ppdw_sim", "sim")), "--ros-args", "-r", f"__ns:={ns}",
           "-p", "config:=configs/demo.yaml", "-p", "joint_state_rate:=0.0"]  # fmt: skip
    with open(log, "w") as fh:
        proc = subprocess.Popen(cmd, cwd=REPO, stdout=fh, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 30
    while "ready" not in log.read_text() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
    assert "ready" in log.read_text(), log.read_text()
    return proc


def robust_demo_config(tmp: Path) -> Path:
    """configs/demo.yaml with worst-case fitness over 2 perturbed conditions per generation."""
    import yaml

    d = yaml.safe_load((REPO / "configs" / "demo.yaml").read_text())
    d["ga"]["fitness"] = "worst_case"
    d["perturbations"] = {"conditions": 2, "friction_scale": [0.7, 1.3], "mass_scale": [0.9, 1.1]}
    path = tmp / "demo_robust.yaml"
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path


@pytest.mark.timeout(300)
@pytest.mark.parametrize("robust", [False, True], ids=["nominal", "robust"])
def test_sim_node_killed_mid_run_loses_nothing(tmp_path, robust):
    """A sim node killed with genomes running and queued: they are re-dispatched and the database
    equals the sequential local run's (robust: each re-dispatched genome keeps its batch's
    conditions, both seeds' condition sets on the same nodes).

    Deterministic: /ext_a is the only node until it is stopped (SIGSTOP) after the first committed
    generation, so the evolve node holds genomes on it (later generations are still to come); /ext_b
    is started and the test waits until the evolve node has taken it on; only then is /ext_a
    killed. Its genomes can only complete on /ext_b, through a re-queue."""
    longer = ("-p", "generations:=10", "-p", "population:=10")
    if robust:
        longer = (
            "-p",
            f"config:={robust_demo_config(tmp_path)}",
            "-p",
            "generations:=5",
            "-p",
            "population:=6",
        )
    ref = run_evolve(tmp_path / "ref" / "run.sqlite", "-p", "backend:=local", "-p", "workers:=1",
                     "-p", "concurrent_seeds:=1", *longer)  # fmt: skip
    assert ref.returncode == 0, ref.stderr
    sims = [start_sim("/ext_a", tmp_path / "a.log")]
    db = tmp_path / "run.sqlite"
    lines: list[str] = []

    def wait_line(needle: str, after: int = 0, timeout_s: float = 90.0) -> int:
        """Index of the first output line from ``after`` on that holds ``needle`` (fails if none)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and proc.poll() is None:
            found = next((i for i, x in enumerate(lines[after:], after) if needle in x), None)
            if found is not None:
                return found
            time.sleep(0.02)
        raise AssertionError(f"no line with {needle!r}: " + "".join(lines))

    try:
        cmd = evolve_cmd(
            db, "-p", "backend:=ros", "-p", "episode_timeout_s:=5.0", "-p", "discover_s:=60.0", *longer
        )
        proc = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
        reader.start()
        wait_line(" gen ", wait_line("/ext_a/sim"))  # /ext_a alone committed a generation; more follow
        sims[0].send_signal(signal.SIGSTOP)  # the genomes sent to it from now on stay there
        sims.append(start_sim("/ext_b", tmp_path / "b.log"))
        wait_line("sim node /ext_b/sim joined")
        sims[0].kill()
        proc.wait(timeout=180)
        reader.join(5)
        out = "".join(lines)
        assert proc.returncode == 0, out
        assert "is gone; re-queueing its" in out or "passed episode_timeout_s" in out, out
        got = content(db)["individual"]
        assert got == content(tmp_path / "ref" / "run.sqlite")["individual"]
        if robust:  # the robust results, each under its (seed, generation)'s own conditions
            import json

            sets = {(r[0], r[1]): json.dumps(json.loads(r[-1])["conditions"][0]["condition"]) for r in got}
            assert len(set(sets.values())) == len(sets) == 2 * 5, sets
        assert sims[1].poll() is None, "the evolve node must not stop sim nodes it did not start"
    finally:
        for s in sims:
            if s.poll() is None:
                stop_paused_sim(s, 5)


@pytest.mark.timeout(120)
@pytest.mark.parametrize(
    "extra,needle",
    [
        (["-p", "backend:=quantum"], "backend must be one of"),
        (["-p", "engine:=ode"], "engine must be one of"),
        (["-p", "config:=configs/nope.yaml"], "config file not found"),
        (["-p", "workers:=0"], "workers must be >= 1"),
        (["-p", "population:=1"], "population must be >= 2"),
    ],
)
def test_bad_parameters_refused(tmp_path, extra, needle):
    proc = run_evolve(tmp_path / "x.sqlite", *extra, timeout=60)
    assert proc.returncode != 0
    assert needle in proc.stderr + proc.stdout
    assert "Traceback" not in proc.stderr


@pytest.mark.timeout(120)
def test_unknown_parameters_refused_with_the_nearest_name(tmp_path):
    """A misspelled parameter used to be ignored (the run took the config's generations, exit 0)."""
    db = tmp_path / "x.sqlite"
    proc = run_evolve(db, "-p", "generatons:=3", "-p", "xyzzy:=1", "-p", "backend:=local", timeout=60)
    out = proc.stderr + proc.stdout
    assert proc.returncode == 2, out
    lines = [x for x in out.splitlines() if "unknown parameter" in x]
    assert len(lines) == 1, out
    assert "unknown parameters 'generatons' (did you mean 'generations'?), 'xyzzy'; valid: " in lines[0]
    assert "Traceback" not in out
    assert not db.exists() and not (tmp_path / "best").exists()


def committed(db) -> bool:
    """True once seed 0 has a committed generation in the database (False while it does not exist)."""
    if not db.exists():
        return False
    try:
        with ResultsStore.open_readonly(db) as store:
            return store.last_generation(0) is not None
    except Exception:  # not initialised yet
        return False


@pytest.mark.timeout(120)
def test_sigint_stops_sims_and_keeps_committed(tmp_path):
    db = tmp_path / "run.sqlite"
    proc = subprocess.Popen(evolve_cmd(db, "-p", "backend:=ros", "-p", "generations:=50"), cwd=REPO,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not sim_processes():
        time.sleep(0.1)
    while time.monotonic() < deadline and not committed(db):  # a loaded machine may take a while
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "resume" in err
    assert not wait_no_sims()
    with ResultsStore.open_readonly(db) as store:
        assert store.last_generation(0) is not None


def spin_until(executor, done, timeout_s: float, proc: subprocess.Popen | None = None) -> bool:
    """Spin ``executor`` until ``done()`` (True) or ``timeout_s`` passes (False); also stops early
    (False) if ``proc`` exits first."""
    deadline = time.monotonic() + timeout_s
    while not done():
        if time.monotonic() > deadline or (proc is not None and proc.poll() is not None):
            return done()
        executor.spin_once(timeout_sec=0.05)
    return True


def pair(msg) -> tuple[int, int]:
    """(seed, generation) of a ~/progress message."""
    values = {kv.key: kv.value for kv in msg.values}
    return int(values["seed"]), int(values["generation"])


@pytest.mark.timeout(240)
def test_progress_and_best_topics(tmp_path):
    """Every generation's ~/progress and ~/best reach a subscriber, and a subscriber that joins in
    the middle of the run gets the earlier ones too (transient-local, latched).

    No luck involved: the run cannot start before the probe is matched (the ros backend waits for a
    sim node, which the probe starts only once it sees the evolve node's publishers), and the late
    subscription joins while the only sim node is stopped (SIGSTOP), so the run waits for it."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticStatus
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64MultiArray

    latched = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)  # fmt: skip
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node(f"progress_probe_{os.getpid()}", context=ctx)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    progress: list[DiagnosticStatus] = []
    best: list[Float64MultiArray] = []
    late: list[DiagnosticStatus] = []
    late_best: list[Float64MultiArray] = []
    subs = [node.create_subscription(DiagnosticStatus, "/evolve/progress", progress.append, latched),
            node.create_subscription(Float64MultiArray, "/evolve/best", best.append, latched)]  # fmt: skip
    sim = None
    cmd = evolve_cmd(tmp_path / "run.sqlite", "-p", "backend:=ros", "-p", "discover_s:=120.0",
                     "-p", "episode_timeout_s:=120.0", "-p", "generations:=6")  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True).start()
    try:
        matched = spin_until(executor, lambda: all(s.get_publisher_count() > 0 for s in subs), 90, proc)
        assert matched, "the evolve node's publishers never matched: " + "".join(lines)
        sim = start_sim("/probe_sim", tmp_path / "sim.log")  # now the run can start
        assert spin_until(executor, lambda: len(progress) >= 3, 120, proc), "".join(lines)
        sim.send_signal(signal.SIGSTOP)  # the run waits for its results
        spin_until(executor, lambda: False, 0.5)  # what was in flight arrives
        before = {pair(m) for m in progress}
        before_best = {m.layout.dim[0].label for m in best}
        node.create_subscription(DiagnosticStatus, "/evolve/progress", late.append, latched)
        node.create_subscription(Float64MultiArray, "/evolve/best", late_best.append, latched)
        got_history = spin_until(
            executor,
            lambda: (
                {pair(m) for m in late} >= before
                and {m.layout.dim[0].label for m in late_best} >= before_best
            ),
            60,
        )
        sim.send_signal(signal.SIGCONT)
        assert got_history, (before, [pair(m) for m in late], before_best, late_best)
        assert proc.wait(timeout=120) == 0, "".join(lines)
        every = [(s, g) for s in (0, 1) for g in range(6)]
        assert spin_until(executor, lambda: len(progress) >= len(every) and len(best) >= len(every), 30)
    finally:
        if sim is not None:
            stop_paused_sim(sim, 10)
        if proc.poll() is None:
            proc.kill()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    assert sorted(pair(m) for m in progress) == every  # each generation exactly once
    last = {kv.key: kv.value for kv in progress[-1].values}
    assert {"seed", "generation", "best", "mean", "evals_per_s", "eta_s"} <= set(last)
    assert "evals/s" in progress[-1].message and "ETA" in progress[-1].message
    assert len(best) == len(every) and all(len(m.data) == 10 for m in best)
    assert all("fitness=" in m.layout.dim[0].label for m in best)


@pytest.mark.timeout(300)
def test_mujoco_engine_on_every_backend_with_its_walk_replays_in_the_log(tmp_path, reference):
    """engine:=mujoco: local, ros and dask give the same db (not the pybullet one), the stored
    config says mujoco, and the log's walk replays are MuJoCo's walks (re-simulated frames)."""
    mujoco = ("-p", "engine:=mujoco")
    ref = run_evolve(tmp_path / "local" / "run.sqlite", *mujoco, "-p", "backend:=local", "-p", "workers:=1")
    assert ref.returncode == 0, ref.stderr + ref.stdout
    want = content(tmp_path / "local" / "run.sqlite")
    assert want["individual"] != reference["individual"]  # the engine was switched
    record = ("-p", "record:=true", "-p", f"record_dir:={tmp_path / 'logs'}")
    for backend in ("ros", "dask"):
        db = tmp_path / backend / "run.sqlite"
        extra = record if backend == "ros" else ()
        proc = run_evolve(db, *mujoco, "-p", f"backend:={backend}", "-p", "workers:=2", *extra)
        assert proc.returncode == 0, proc.stderr + proc.stdout
        got = content(db)
        assert got["individual"] == want["individual"], backend
        assert got["generation"] == want["generation"], backend
    assert not wait_no_sims()
    from ppdw_evolve.mcap.reader import iter_decoded
    from ppdw_evolve.mcap.run_recorder import walk_frames
    from ppdw_sim.experiment.config import config_from_dict

    with ResultsStore.open_readonly(tmp_path / "ros" / "run.sqlite") as store:
        config = config_from_dict(store.config_dict())
    assert config.physics.engine == "mujoco"
    replays = [m for _, m in iter_decoded(tmp_path / "logs" / "demo", ["/replay/joint_states"])]
    tfs = [m for _, m in iter_decoded(tmp_path / "logs" / "demo", ["/replay/tf"])]
    assert replays and len(tfs) == len(replays)
    import json

    results = [json.loads(m.data) for _, m in iter_decoded(tmp_path / "logs" / "demo", ["/evolve/results"])]
    last = [
        r for r in results if (r["seed"], r["generation"]) == (results[-1]["seed"], results[-1]["generation"])
    ]
    best = max(last, key=lambda r: r["fitness"])  # the generation's best: the last walk replayed
    _, frames = walk_frames(config, best["loci"], 4)
    tail = [list(m.position) for m in replays[-len(frames) :]]
    assert tail == [f.positions for f in frames]
    assert frames[-1].t_s == pytest.approx(best["sim_time_s"], abs=0.041)  # the episode, replayed whole
