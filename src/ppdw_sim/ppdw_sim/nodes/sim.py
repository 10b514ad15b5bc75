"""`ros2 run ppdw_sim sim`: a PyBullet simulation node that evaluates genomes set as a parameter.

Setting the `genome` parameter (double array) validates it against the current `config` and starts
one episode in a worker thread; while an episode runs, up to `queue` more genomes are accepted and
run next, in order (so the evolve node's next genome is already here when an episode ends). An
invalid genome, or one sent when the queue is full, is refused through the set-parameters result
with the reason ("busy: ..."). Each finished episode is published on `~/result` as one JSON object
(the keys of `evaluate --json` plus `episode`).

Batches: the `genomes` parameter (double array) holds k genomes' loci one after another (k times
the config's genome length); setting it accepts all k or none (an invalid one is named by its
index) and runs them in order, each an episode with its own result, as k `genome` sets would. The
queue counts genomes: a batch is accepted while idle if k - 1 fit in `queue`, while busy if k more
do. The evolve node sends batches (one request per few genomes instead of one per genome) and sets
`queue` for them.

Robust fitness: the `conditions` parameter (a JSON list of perturbation.Condition dicts, "" =
nominal; validated when set) makes each genome run nominally and under each condition; the result
is evaluate.evaluate_robust's (the config's `ga.fitness`) plus `condition_set`, the parameter's
text. A genome takes the conditions in force when it is accepted (a queued genome keeps them even
if `conditions` changes before it runs); the evolve node sends `conditions` and `genome` in one
request.
"""

from __future__ import annotations

import json
import sys
import threading
import time

import rclpy
from rcl_interfaces.msg import ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import genome_length
from ppdw_sim.description.urdf import to_urdf
from ppdw_sim.evaluate import evaluate_loci, robust_result
from ppdw_sim.experiment.config import ConfigError, ExperimentConfig, load_config
from ppdw_sim.experiment.perturbation import Condition
from ppdw_sim.nodes.evaluate import result_record
from ppdw_sim.nodes.parameters import StrictParameters, UnknownParameterError
from ppdw_sim.simulation import Episode


class SimNode(StrictParameters, Node):
    """Evaluates one genome at a time; publishes joint_states, robot_description and ~/result."""

    def __init__(self) -> None:
        super().__init__("sim")
        self._lock = threading.Lock()
        self._busy = False
        self._queued: list[tuple] = []  # (config, loci, spec, episode, conditions) accepted while busy
        self._episode = 0
        self._config: ExperimentConfig | None = None
        self.declare_parameter(
            "config",
            "",
            ParameterDescriptor(type=ParameterType.PARAMETER_STRING, description="experiment YAML path"),
        )
        self.declare_parameter(
            "genome",
            Parameter.Type.DOUBLE_ARRAY,
            ParameterDescriptor(
                type=ParameterType.PARAMETER_DOUBLE_ARRAY, description="loci; setting it starts one episode"
            ),
        )
        self.declare_parameter(
            "genomes",
            Parameter.Type.DOUBLE_ARRAY,
            ParameterDescriptor(
                type=ParameterType.PARAMETER_DOUBLE_ARRAY,
                description="k genomes' loci one after another; setting it runs k episodes in order",
            ),
        )
        self.declare_parameter(
            "conditions",
            "",
            ParameterDescriptor(
                type=ParameterType.PARAMETER_STRING,
                description='JSON list of perturbed conditions for robust fitness; "" = nominal',
            ),
        )
        self.declare_parameter(
            "queue", 1, ParameterDescriptor(description="genomes accepted while an episode runs (0 = none)")
        )
        self.declare_parameter(
            "realtime", False, ParameterDescriptor(description="pace the simulation at wall-clock speed")
        )
        self.declare_parameter(
            "joint_state_rate",
            50.0,
            ParameterDescriptor(description="joint_states rate in Hz of sim time; 0 = off"),
        )
        self.refuse_unknown_overrides()
        config_path = self.get_parameter("config").value
        if config_path:
            try:
                self._config = load_config(config_path)
            except ConfigError as exc:
                self.get_logger().error(f"config: {exc}; set a valid `config` before sending genomes")
        self.add_on_set_parameters_callback(self._on_set)
        latched = QoSProfile(
            depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
        )
        self._description_pub = self.create_publisher(String, "robot_description", latched)
        self._joint_pub = self.create_publisher(JointState, "joint_states", 10)
        self._result_pub = self.create_publisher(String, "~/result", QoSProfile(depth=100))
        self.get_logger().info(f"ready (config: {config_path or 'none'})")

    def _on_set(self, params: list[Parameter]) -> SetParametersResult:
        updates = {p.name: p for p in params}
        config = self._config
        with self._lock:
            depth = updates["queue"].value if "queue" in updates else self.get_parameter("queue").value
            if "queue" in updates and (not isinstance(depth, int) or isinstance(depth, bool) or depth < 0):
                return SetParametersResult(successful=False, reason="queue must be an integer >= 0")
            if self._busy and "config" in updates:
                return SetParametersResult(
                    successful=False, reason=f"busy: episode {self._episode} is running"
                )
            if "genome" in updates and "genomes" in updates:
                return SetParametersResult(successful=False, reason="set `genome` or `genomes`, not both")
            count = _batch_size(updates, config)
            if isinstance(count, str):
                return SetParametersResult(successful=False, reason=count)
            if self._busy and count and len(self._queued) + count > depth:
                return SetParametersResult(
                    successful=False,
                    reason=f"busy: episode {self._episode - len(self._queued)} is running, "
                    f"{len(self._queued)} queued",
                )
            if not self._busy and count > depth + 1:
                return SetParametersResult(
                    successful=False, reason=f"a batch of {count} genomes exceeds queue + 1 = {depth + 1}"
                )
            if "config" in updates:
                try:
                    config = load_config(str(updates["config"].value))
                except ConfigError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
            rate = updates.get("joint_state_rate")
            if rate is not None and (not isinstance(rate.value, (int, float)) or rate.value < 0):
                return SetParametersResult(successful=False, reason="joint_state_rate must be a number >= 0")
            if "realtime" in updates and not isinstance(updates["realtime"].value, bool):
                return SetParametersResult(successful=False, reason="realtime must be a bool")
            if "conditions" in updates:  # accepted while busy: jobs hold the conditions they were given
                try:
                    parse_conditions(updates["conditions"].value)
                except ValueError as exc:
                    return SetParametersResult(successful=False, reason=f"invalid conditions: {exc}")
            if not count:
                self._config = config
                return SetParametersResult(successful=True)
            if config is None:
                return SetParametersResult(
                    successful=False, reason="no config: set the `config` parameter first"
                )
            if "genome" in updates:
                rows = [list(updates["genome"].value or [])]
            else:
                flat, n = list(updates["genomes"].value), genome_length(config.body)
                rows = [flat[i : i + n] for i in range(0, len(flat), n)]
            specs = []
            for i, loci in enumerate(rows):
                try:
                    specs.append(decode_for(config, loci))
                except (TypeError, ValueError) as exc:
                    which = "" if "genome" in updates else f" {i} of the batch"
                    return SetParametersResult(successful=False, reason=f"invalid genome{which}: {exc}")
            text = (
                updates["conditions"].value
                if "conditions" in updates
                else self.get_parameter("conditions").value
            )
            conditions = (text, parse_conditions(text)) if text else None
            self._config = config
            jobs = []
            for loci, spec in zip(rows, specs, strict=True):
                self._episode += 1
                jobs.append((config, [float(x) for x in loci], spec, self._episode, conditions))
            if self._busy:
                self._queued.extend(jobs)
                return SetParametersResult(successful=True)
            job, rest = jobs[0], jobs[1:]
            self._queued.extend(rest)
            self._busy = True
        threading.Thread(target=self._run_all, args=(job,), daemon=True).start()
        return SetParametersResult(successful=True)

    def _run_all(self, job: tuple) -> None:
        """Run ``job``, then the queued ones in order, publishing each result as it finishes."""
        while job is not None:
            record = self._run(*job)
            with self._lock:
                job = self._queued.pop(0) if self._queued else None
                self._busy = job is not None
            try:
                self._result_pub.publish(String(data=json.dumps(record)))
            except Exception as exc:  # the node was destroyed mid-episode (Ctrl-C): nobody to tell
                if self.context.ok():
                    self.get_logger().error(f"episode {record['episode']}: result not published: {exc!r}")
                return

    def _run(self, config: ExperimentConfig, loci: list[float], spec, episode: int, conditions=None) -> dict:
        """One episode's result record (or an error record); ``conditions``: (text, list) or None."""
        try:
            names = [j.name for j in spec.movable_joints]
            rate = float(self.get_parameter("joint_state_rate").value)
            # With joint states off (the evolve node's fast mode) and nobody listening, skip the URDF.
            if rate > 0 or self._description_pub.get_subscription_count() > 0:
                self._description_pub.publish(String(data=to_urdf(spec)))
            realtime = bool(self.get_parameter("realtime").value)
            dt = config.physics.timestep_s
            every = max(1, int(round(1.0 / (rate * dt)))) if rate > 0 else 1
            start = time.monotonic()

            def on_frame(t_s, world, q, dq, tau) -> None:
                if realtime:
                    lag = t_s - (time.monotonic() - start)
                    if lag > 0:
                        time.sleep(lag)
                if rate > 0:
                    msg = JointState(
                        name=names, position=q.tolist(), velocity=dq.tolist(), effort=tau.tolist()
                    )
                    msg.header.stamp = self.get_clock().now().to_msg()
                    msg.header.frame_id = spec.root.name
                    self._joint_pub.publish(msg)

            hook = on_frame if (rate > 0 or realtime) else None
            result = Episode(spec, config).run(on_frame=hook, frame_every=every if rate > 0 else 1).to_dict()
            if conditions is not None:
                text, conds = conditions
                per = [evaluate_loci(config, loci, condition=c) for c in conds]
                result = {**robust_result(config.ga.fitness, result, per, conds), "condition_set": text}
            record = {**result_record(config, loci, result), "episode": episode}
        except Exception as exc:  # the node must survive anything an episode does
            self.get_logger().error(f"episode {episode} failed: {exc!r}")
            record = {"episode": episode, "error": repr(exc), "loci": loci, "config": config.source_path}
            if conditions is not None:
                record["condition_set"] = conditions[0]
        return record


def _batch_size(updates: dict, config: ExperimentConfig | None) -> int | str:
    """Genomes the update sends (0: none), or why the `genomes` batch is malformed."""
    if "genome" in updates:
        return 1
    if "genomes" not in updates:
        return 0
    flat = updates["genomes"].value
    if config is None:
        return "no config: set the `config` parameter first"
    if not flat:
        return "invalid genomes: empty batch"
    n = genome_length(config.body)
    if len(flat) % n:
        return f"invalid genomes: {len(flat)} loci is not a multiple of the genome length {n}"
    return len(flat) // n


def parse_conditions(text: object) -> list[Condition]:
    """The `conditions` parameter's JSON list as Conditions ("" = none); ValueError says what is wrong."""
    if not isinstance(text, str):
        raise ValueError(f"expected a JSON string, got {type(text).__name__}")
    if not text:
        return []
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not JSON: {exc}") from None
    if not isinstance(data, list):
        raise ValueError(f"expected a JSON list of conditions, got {type(data).__name__}")
    return [Condition.from_dict(d) for d in data]


def main(args: list[str] | None = None) -> None:
    """Spin the sim node until Ctrl-C / SIGTERM; exit status 2 for an undeclared parameter."""
    rclpy.init(args=args)
    try:
        node = SimNode()
    except UnknownParameterError as exc:
        rclpy.logging.get_logger("sim").error(str(exc))
        rclpy.try_shutdown()
        sys.exit(2)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # a signal shut the context down inside a callback (its publish then raised): a normal stop
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
