"""The installed `sim` node over a real ROS 2 graph (loopback DDS).

Two sim processes in their own namespaces; an rclpy client in this process (own context) sets
`genome` through /<ns>/sim/set_parameters, and listens to joint_states, robot_description and
~/result. Results must equal `evaluate --json` for the same genome and config, plus `episode`.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import rclpy
from conftest import REPO, executable
from ppdw_sim.description.families import decode
from ppdw_sim.description.urdf import to_urdf
from rcl_interfaces.srv import SetParameters
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from sim_fixtures import PPDW_BIPED_WALKER, PPDW_QUAD_WALKER
from std_msgs.msg import String

WAIT_S = 60.0  # generous upper bound for anything to arrive; never an assertion on timing

pytestmark = pytest.mark.timeout(180)


class SimProcess:
    """One installed `sim` executable in its own namespace; SIGINT then kill at stop()."""

    def __init__(self, ns: str, config: Path, log_dir: Path) -> None:
        self.ns = ns
        self.config = str(config)
        self.log = log_dir / f"sim{ns.replace('/', '_')}.log"
        self._fh = open(self.log, "w")  # closed in stop()
        self.proc = subprocess.Popen(
            [
                str(executable("ppdw_sim", "sim")),
                "--ros-args",
                "-r",
                f"__ns:={ns}",
                "-p",
                f"config:={self.config}",
            ],
            stdout=self._fh,
            stderr=subprocess.STDOUT,
            cwd=REPO,
            env=os.environ.copy(),
        )

    def output(self) -> str:
        self._fh.flush()
        return self.log.read_text()

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
        self._fh.close()


class Client:
    """rclpy client node in a private context."""

    def __init__(self, sims: dict[str, SimProcess]) -> None:
        self.ctx = Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node(f"sim_test_client_{os.getpid()}", context=self.ctx)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self.sims: dict[str, SimProcess] = {}
        self.results: dict[str, list[dict]] = {}
        self.joint_states: dict[str, list[JointState]] = {}
        self.params = {}
        for ns, sim in sims.items():
            self.attach(ns, sim)

    def attach(self, ns: str, sim: SimProcess) -> None:
        self.sims[ns] = sim
        self.results[ns], self.joint_states[ns] = [], []
        self.node.create_subscription(
            String, f"{ns}/sim/result", lambda m: self.results[ns].append(json.loads(m.data)), 100
        )
        self.node.create_subscription(
            JointState, f"{ns}/joint_states", lambda m: self.joint_states[ns].append(m), 1000
        )
        self.params[ns] = self.node.create_client(SetParameters, f"{ns}/sim/set_parameters")

    def spin_until(self, pred, timeout: float = WAIT_S) -> bool:
        deadline = time.monotonic() + timeout
        while not pred():
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def wait_ready(self, ns: str) -> None:
        sim = self.sims[ns]
        ok = self.spin_until(
            lambda: (
                sim.proc.poll() is not None
                or (self.params[ns].service_is_ready() and self.node.count_publishers(f"{ns}/sim/result") > 0)
            )
        )
        assert ok and sim.proc.poll() is None, f"sim {ns} did not come up:\n{sim.output()}"
        # The client sees the service before the server may have matched our response reader
        # (DDS discovery is not simultaneous): give it a moment, or the first answer can be lost.
        self.spin_until(lambda: False, timeout=1.0)

    def set(self, ns: str, name: str, value, ptype=Parameter.Type.DOUBLE_ARRAY):
        req = SetParameters.Request(parameters=[Parameter(name, ptype, value).to_parameter_msg()])
        future = self.params[ns].call_async(req)
        assert self.spin_until(future.done), (
            f"set_parameters on {ns} got no answer:\n{self.sims[ns].output()}"
        )
        (result,) = future.result().results
        return result

    def set_genome(self, ns: str, loci):
        return self.set(ns, "genome", [float(x) for x in loci])

    def next_result(self, ns: str, start: int) -> dict:
        ok = self.spin_until(lambda: len(self.results[ns]) > start)
        assert ok, f"no result on {ns}/sim/result:\n{self.sims[ns].output()}"
        return self.results[ns][start]

    def run_episode(self, ns: str, loci) -> dict:
        start = len(self.results[ns])
        r = self.set_genome(ns, loci)
        assert r.successful, r.reason
        return self.next_result(ns, start)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.ctx)


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("simgraph")
    quad = tmp / "quad_3s.yaml"  # the quadruped walker, 3 s: long enough to be busy in realtime mode
    quad.write_text(
        (REPO / "configs" / "ppdw_quadruped.yaml").read_text().replace("duration_s: 10.0", "duration_s: 3.0")
    )
    tag = f"simtest_{os.getpid()}"
    sims = {f"/{tag}_a": None, f"/{tag}_b": None}
    configs = dict(zip(sims, (quad, REPO / "configs" / "ppdw_biped.yaml"), strict=True))
    started: list[SimProcess] = []
    client = None
    try:
        for ns in sims:
            sims[ns] = SimProcess(ns, configs[ns], tmp)
            started.append(sims[ns])
        client = Client(sims)
        for ns in sims:
            client.wait_ready(ns)
        client.tmp = tmp
        yield client
    finally:
        if client is not None:
            client.close()
        for sim in started:
            sim.stop()
        for sim in started:
            assert sim.proc.returncode is not None


def evaluate_json(tmp: Path, config: str, loci) -> dict:
    g = tmp / "genome.json"
    g.write_text(json.dumps({"config": config, "loci": list(loci)}))
    out = subprocess.run(
        [str(executable("ppdw_sim", "evaluate")), "--genome", str(g), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=REPO,
        env=os.environ.copy(),
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def ns_of(graph, i: int) -> str:
    return list(graph.sims)[i]


def without_episode(rec: dict) -> dict:
    return {k: v for k, v in rec.items() if k != "episode"}


def test_result_and_joint_states_match_evaluate(graph):
    ns = ns_of(graph, 0)
    sim = graph.sims[ns]
    graph.joint_states[ns].clear()
    rec = graph.run_episode(ns, PPDW_QUAD_WALKER)
    assert "error" not in rec, rec
    assert isinstance(rec["episode"], int) and rec["episode"] >= 1
    assert rec["config"] == sim.config
    assert without_episode(rec) == evaluate_json(graph.tmp, sim.config, PPDW_QUAD_WALKER)
    assert rec["terminated"] is None and rec["sim_time_s"] == 3.0
    assert graph.spin_until(lambda: len(graph.joint_states[ns]) > 0), "no joint_states received"
    names = [j.name for j in decode("ppdw_quadruped", PPDW_QUAD_WALKER).movable_joints]
    for msg in graph.joint_states[ns]:
        assert list(msg.name) == names
        assert len(msg.position) == len(msg.velocity) == len(msg.effort) == len(names)
        assert all(math.isfinite(x) for x in (*msg.position, *msg.velocity, *msg.effort))
    assert any(any(abs(x) > 1e-6 for x in m.position) for m in graph.joint_states[ns]), "nothing moved"


def test_robot_description_reaches_a_late_subscriber(graph):
    ns = ns_of(graph, 1)
    rec = graph.run_episode(ns, PPDW_BIPED_WALKER)
    assert "error" not in rec, rec
    got: list[str] = []
    latched = QoSProfile(
        depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
    )
    sub = graph.node.create_subscription(
        String, f"{ns}/robot_description", lambda m: got.append(m.data), latched
    )
    try:
        assert graph.spin_until(lambda: got), "late subscriber got no robot_description"
    finally:
        graph.node.destroy_subscription(sub)
    spec = decode("ppdw_biped", PPDW_BIPED_WALKER)
    assert got[-1] == to_urdf(spec)
    robot = ET.fromstring(got[-1])
    assert {j.get("name") for j in robot.findall("joint") if j.get("type") == "revolute"} == {
        j.name for j in spec.movable_joints
    }


BAD = [
    ([0.5] * 3, "needs 10 loci, got 3"),
    ([], "needs 10 loci, got 0"),
    ([0.0] * 9 + [1.5], "outside [-1, 1]"),
    ([-2.0] + [0.0] * 9, "outside [-1, 1]"),
    ([0.005] + [0.0] * 9, "0.01 grid"),
    ([float("nan")] + [0.0] * 9, "not finite"),
]


def test_bad_genomes_are_refused_with_the_reason_and_the_node_keeps_working(graph):
    ns = ns_of(graph, 0)
    before = graph.run_episode(ns, PPDW_QUAD_WALKER)
    for loci, phrase in BAD:
        r = graph.set_genome(ns, loci)
        assert not r.successful, loci
        assert "invalid genome" in r.reason and phrase in r.reason, r.reason
    r = graph.set(ns, "genome", [1, 0, 0, 0, 0, 0, 0, 0, 0, 0], Parameter.Type.INTEGER_ARRAY)
    assert not r.successful and r.reason
    r = graph.set(ns, "config", "/no/such/config.yaml", Parameter.Type.STRING)
    assert not r.successful and "not found" in r.reason, r.reason
    r = graph.set(ns, "joint_state_rate", -1.0, Parameter.Type.DOUBLE)
    assert not r.successful
    assert graph.sims[ns].proc.poll() is None
    after = graph.run_episode(ns, PPDW_QUAD_WALKER)
    assert after["episode"] == before["episode"] + 1, "a refused genome must not start an episode"
    assert without_episode(after) == without_episode(before)


def test_an_unknown_parameter_is_refused_with_the_nearest_name_and_the_node_keeps_working(graph):
    ns = ns_of(graph, 1)
    r = graph.set(ns, "genom", [0.1] * 10)
    assert not r.successful
    assert r.reason == "unknown parameter 'genom' (did you mean 'genome'?)"
    assert graph.sims[ns].proc.poll() is None
    res = graph.run_episode(ns, PPDW_BIPED_WALKER)
    assert "fitness" in res, res


def test_one_genome_is_queued_while_busy_and_more_are_refused(graph):
    ns = ns_of(graph, 0)
    assert graph.set(ns, "realtime", True, Parameter.Type.BOOL).successful
    try:
        start = len(graph.results[ns])
        first = graph.set_genome(ns, PPDW_QUAD_WALKER)  # 3 s of sim time, paced at wall-clock speed
        assert first.successful, first.reason
        queued = graph.set_genome(ns, PPDW_QUAD_WALKER)  # held, runs when the first one ends
        assert queued.successful, queued.reason
        busy = graph.set_genome(ns, PPDW_QUAD_WALKER)
        assert not busy.successful and busy.reason.startswith("busy") and "1 queued" in busy.reason, (
            busy.reason
        )
        busy = graph.set(ns, "config", str(REPO / "configs" / "ppdw_biped.yaml"), Parameter.Type.STRING)
        assert not busy.successful and busy.reason.startswith("busy"), busy.reason
        assert not graph.set(ns, "queue", -1, Parameter.Type.INTEGER).successful
        rec = graph.next_result(ns, start)
        assert graph.set(ns, "realtime", False, Parameter.Type.BOOL).successful
        rec2 = graph.next_result(ns, start + 1)
    finally:
        assert graph.set(ns, "realtime", False, Parameter.Type.BOOL).successful
    assert "error" not in rec and "error" not in rec2, (rec, rec2)
    assert rec2["episode"] == rec["episode"] + 1 and without_episode(rec2) == without_episode(rec)
    assert len(graph.results[ns]) == start + 2
    # pacing does not change the physics; the node still answers a valid genome afterwards
    again = graph.run_episode(ns, PPDW_QUAD_WALKER)
    assert again["episode"] == rec2["episode"] + 1
    assert without_episode(again) == without_episode(rec)
    assert without_episode(rec) == evaluate_json(graph.tmp, graph.sims[ns].config, PPDW_QUAD_WALKER)


def test_with_queue_0_a_genome_sent_while_busy_is_refused(graph):
    ns = ns_of(graph, 0)
    assert graph.set(ns, "queue", 0, Parameter.Type.INTEGER).successful
    assert graph.set(ns, "realtime", True, Parameter.Type.BOOL).successful
    try:
        start = len(graph.results[ns])
        assert graph.set_genome(ns, PPDW_QUAD_WALKER).successful
        busy = graph.set_genome(ns, PPDW_QUAD_WALKER)
        assert not busy.successful and busy.reason.startswith("busy") and "0 queued" in busy.reason, (
            busy.reason
        )
        rec = graph.next_result(ns, start)
    finally:
        assert graph.set(ns, "realtime", False, Parameter.Type.BOOL).successful
        assert graph.set(ns, "queue", 1, Parameter.Type.INTEGER).successful
    assert "error" not in rec
    graph.spin_until(lambda: False, timeout=0.5)
    assert len(graph.results[ns]) == start + 1


def test_a_batch_of_genomes_runs_in_order_one_result_each(graph):
    """`genomes`: k genomes in one request, k episodes and k results, as k `genome` sets give."""
    ns = ns_of(graph, 0)
    other = [0.0] * len(PPDW_QUAD_WALKER)
    batch = [float(x) for x in [*PPDW_QUAD_WALKER, *other, *PPDW_QUAD_WALKER]]
    assert graph.set(ns, "queue", 2, Parameter.Type.INTEGER).successful
    try:
        start = len(graph.results[ns])
        r = graph.set(ns, "genomes", batch)
        assert r.successful, r.reason
        recs = [graph.next_result(ns, start + i) for i in range(3)]
    finally:
        assert graph.set(ns, "queue", 1, Parameter.Type.INTEGER).successful
    assert [x["episode"] for x in recs] == [recs[0]["episode"] + i for i in range(3)]
    assert [x["loci"] for x in recs] == [list(PPDW_QUAD_WALKER), other, list(PPDW_QUAD_WALKER)]
    assert without_episode(recs[0]) == without_episode(recs[2])
    assert without_episode(recs[0]) == evaluate_json(graph.tmp, graph.sims[ns].config, PPDW_QUAD_WALKER)
    assert without_episode(recs[1]) == evaluate_json(graph.tmp, graph.sims[ns].config, other)


def test_a_bad_batch_is_refused_whole_with_the_reason(graph):
    ns = ns_of(graph, 0)
    n = len(PPDW_QUAD_WALKER)
    good = [float(x) for x in PPDW_QUAD_WALKER]
    before = graph.run_episode(ns, PPDW_QUAD_WALKER)
    cases = [
        (good + good[:3], f"not a multiple of the genome length {n}"),
        (good + [0.0] * (n - 1) + [1.5], "invalid genome 1 of the batch"),
        (good * 3, "a batch of 3 genomes exceeds queue + 1 = 2"),
    ]
    for batch, phrase in cases:
        r = graph.set(ns, "genomes", batch)
        assert not r.successful and phrase in r.reason, r.reason
    after = graph.run_episode(ns, PPDW_QUAD_WALKER)
    assert after["episode"] == before["episode"] + 1, "a refused batch must not start an episode"


def test_two_sim_nodes_side_by_side(graph):
    a, b = ns_of(graph, 0), ns_of(graph, 1)
    names = graph.node.get_node_names_and_namespaces()
    assert ("sim", a) in names and ("sim", b) in names
    start_a, start_b = len(graph.results[a]), len(graph.results[b])
    ra = graph.set_genome(a, PPDW_QUAD_WALKER)
    rb = graph.set_genome(b, PPDW_BIPED_WALKER)
    assert ra.successful and rb.successful, (ra.reason, rb.reason)
    rec_a, rec_b = graph.next_result(a, start_a), graph.next_result(b, start_b)
    assert rec_a["config"] == graph.sims[a].config and rec_b["config"] == graph.sims[b].config
    assert rec_a["loci"] == PPDW_QUAD_WALKER and rec_b["loci"] == PPDW_BIPED_WALKER
    assert without_episode(rec_a) == evaluate_json(graph.tmp, graph.sims[a].config, PPDW_QUAD_WALKER)
    assert without_episode(rec_b) == evaluate_json(graph.tmp, graph.sims[b].config, PPDW_BIPED_WALKER)
    assert len(graph.results[a]) == start_a + 1 and len(graph.results[b]) == start_b + 1


def test_node_started_with_a_bad_config_refuses_genomes_until_a_config_is_set(graph):
    ns = f"/simtest_{os.getpid()}_c"
    sim = SimProcess(ns, Path("/no/such/config.yaml"), graph.tmp)
    try:
        graph.attach(ns, sim)
        graph.wait_ready(ns)
        r = graph.set_genome(ns, PPDW_BIPED_WALKER)
        assert not r.successful and "config" in r.reason, r.reason
        r = graph.set(ns, "config", str(REPO / "configs" / "ppdw_biped.yaml"), Parameter.Type.STRING)
        assert r.successful, r.reason
        rec = graph.run_episode(ns, PPDW_BIPED_WALKER)
        assert rec["episode"] == 1 and "error" not in rec, rec
        expected = evaluate_json(graph.tmp, str(REPO / "configs" / "ppdw_biped.yaml"), PPDW_BIPED_WALKER)
        assert without_episode(rec) == expected
    finally:
        sim.stop()
    assert sim.proc.returncode is not None


def test_a_mujoco_config_gives_the_result_evaluate_gives(graph):
    """physics.engine: mujoco through the node (joint states from the MuJoCo world) = evaluate's JSON."""
    ns = ns_of(graph, 1)
    mj = graph.tmp / "quad_3s_mujoco.yaml"
    mj.write_text(
        Path(graph.sims[ns_of(graph, 0)].config)
        .read_text()
        .replace("physics:\n", "physics:\n  engine: mujoco\n")
    )
    before = graph.sims[ns].config
    assert graph.set(ns, "config", str(mj), Parameter.Type.STRING).successful
    try:
        graph.joint_states[ns].clear()
        rec = graph.run_episode(ns, PPDW_QUAD_WALKER)
    finally:
        assert graph.set(ns, "config", before, Parameter.Type.STRING).successful
    assert "error" not in rec, rec
    expected = evaluate_json(graph.tmp, str(mj), PPDW_QUAD_WALKER)
    assert {k: v for k, v in without_episode(rec).items() if k != "config"} == {
        k: v for k, v in expected.items() if k != "config"
    }
    pybullet = evaluate_json(graph.tmp, graph.sims[ns_of(graph, 0)].config, PPDW_QUAD_WALKER)
    assert rec["distance_m"] != pybullet["distance_m"]  # the other engine really ran
    assert graph.spin_until(lambda: len(graph.joint_states[ns]) > 0), "no joint_states received"


def test_conditions_are_validated_and_give_the_robust_result(graph):
    """`conditions` (robust fitness): bad JSON or keys are refused with the reason; a valid list
    makes the node return evaluate_robust's result plus the `condition_set` it ran."""
    from ppdw_sim.evaluate import evaluate_robust
    from ppdw_sim.experiment.config import load_config
    from ppdw_sim.experiment.perturbation import Condition

    ns = ns_of(graph, 1)
    s = Parameter.Type.STRING
    for text, phrase in (("[{", "not JSON"), ('{"mass_scale": 1.1}', "JSON list"),
                         ('[{"mass_scal": 1.1}]', "mass_scal"), ('[{"slope_deg": 45}]', "condition.slope_deg")):  # fmt: skip
        r = graph.set(ns, "conditions", text, s)
        assert not r.successful and "invalid conditions" in r.reason and phrase in r.reason, r.reason
    conditions = [Condition(mass_scale=1.1, latency_s=0.02), Condition(friction_scale=0.7, slope_deg=-1.0)]
    text = json.dumps([c.to_dict() for c in conditions])
    assert graph.set(ns, "conditions", text, s).successful
    try:
        rec = graph.run_episode(ns, PPDW_BIPED_WALKER)
    finally:
        assert graph.set(ns, "conditions", "", s).successful
    assert "error" not in rec, rec
    expected = evaluate_robust(load_config(graph.sims[ns].config), PPDW_BIPED_WALKER, conditions)
    got = without_episode(rec)
    assert got.pop("condition_set") == text
    assert {k: v for k, v in got.items() if k not in ("loci", "config")} == expected
    assert [c["condition"] for c in got["conditions"]] == [c.to_dict() for c in conditions]
    plain = graph.run_episode(ns, PPDW_BIPED_WALKER)  # "" again: the nominal result
    assert without_episode(plain) == evaluate_json(graph.tmp, graph.sims[ns].config, PPDW_BIPED_WALKER)


def test_a_queued_genome_keeps_the_conditions_it_was_sent_with(graph):
    """`queue` + `conditions`: while an episode runs, `conditions` is accepted and the genome sent
    next is queued with it; changing `conditions` again before that genome runs changes neither the
    running nor the queued one (the evolve node's batches of several seeds share the nodes)."""
    from ppdw_sim.evaluate import evaluate_robust
    from ppdw_sim.experiment.config import load_config
    from ppdw_sim.experiment.perturbation import Condition

    ns, s, b = ns_of(graph, 0), Parameter.Type.STRING, Parameter.Type.BOOL
    conditions = [Condition(mass_scale=1.1, torque_scale=0.8)]
    text = json.dumps([c.to_dict() for c in conditions])
    assert graph.set(ns, "realtime", True, b).successful
    try:
        start = len(graph.results[ns])
        assert graph.set_genome(ns, PPDW_QUAD_WALKER).successful  # nominal, 3 s paced at wall-clock speed
        r = graph.set(ns, "conditions", text, s)
        assert r.successful, r.reason  # accepted while busy
        queued = graph.set_genome(ns, PPDW_QUAD_WALKER)  # held with `text`
        assert queued.successful, queued.reason
        assert graph.set(ns, "conditions", "", s).successful  # before the queued one runs
        first = graph.next_result(ns, start)
        assert graph.set(ns, "realtime", False, b).successful
        second = graph.next_result(ns, start + 1)
    finally:
        assert graph.set(ns, "realtime", False, b).successful
        assert graph.set(ns, "conditions", "", s).successful
    assert "error" not in first and "error" not in second, (first, second)
    assert without_episode(first) == evaluate_json(graph.tmp, graph.sims[ns].config, PPDW_QUAD_WALKER)
    got = without_episode(second)
    assert got.pop("condition_set") == text
    expected = evaluate_robust(load_config(graph.sims[ns].config), PPDW_QUAD_WALKER, conditions)
    assert {k: v for k, v in got.items() if k not in ("loci", "config")} == expected
