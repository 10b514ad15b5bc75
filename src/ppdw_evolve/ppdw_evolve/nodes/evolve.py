"""`ros2 run ppdw_evolve evolve`: the main job. Evolves walkers on a backend, stores every generation
in SQLite, exports each seed's best genome, and reports progress on ROS topics.

Topics: `~/progress` (diagnostic_msgs/DiagnosticStatus: name "seed S", message = the progress
line, values seed/generation/generations/best/mean/worst/best_so_far/evals_per_s/eta_s) and
`~/best` (std_msgs/Float64MultiArray: the best loci so far; layout.dim[0].label holds
"seed=S generation=G fitness=F"). Both are reliable and transient-local (latched) with depth 100
(``mcap.run_recorder.STATUS_OFFER``): a subscriber that joins late still gets the last 100 of each.
Before exiting the node waits (up to 2 s) until every matched subscriber has acknowledged them.

With ``live_port`` (0 = off) a Foxglove WebSocket server on 127.0.0.1 streams the run while it
goes on (:mod:`ppdw_evolve.live.view`).
"""

from __future__ import annotations

import dataclasses
import logging
import os
import sys
import threading

import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from ppdw_sim.experiment.config import ENGINES
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, MultiArrayLayout

from ppdw_evolve.evaluation.tls import SCHEMES
from ppdw_evolve.evolution.job import EvolveJob, JobError, JobSettings, check_settings
from ppdw_evolve.mcap.run_recorder import STATUS_OFFER
from ppdw_evolve.nodes.node_main import StrictParameters, UnknownParameterError

BACKENDS = ("ros", "local", "dask")
TLS_FILES = ("tls_ca_file", "tls_cert_file", "tls_key_file")
INTERRUPTED = "evolve: interrupted: the last committed generation is kept; resume with resume:=true"


class EvolveNode(StrictParameters, Node):
    """Maps parameters and topics onto :class:`~ppdw_evolve.evolution.job.EvolveJob`."""

    def __init__(self) -> None:
        super().__init__("evolve")
        d = ParameterDescriptor
        self.declare_parameter("config", "configs/demo.yaml", d(description="experiment YAML"))
        self.declare_parameter("backend", "ros", d(description="ros | local | dask"))
        self.declare_parameter("workers", os.cpu_count() or 1, d(description="sim nodes / processes"))
        self.declare_parameter("db", "", d(description="SQLite file; default results/<config name>.sqlite"))
        self.declare_parameter("resume", False, d(description="continue the run in db"))
        self.declare_parameter(
            "scheduler_address",
            "",
            d(description="Dask scheduler tls://HOST:PORT (or tcp://); empty = LocalCluster"),
        )
        self.declare_parameter("tls_ca_file", "", d(description="dask TLS: the CA certificate (PEM)"))
        self.declare_parameter(
            "tls_cert_file", "", d(description="dask TLS: a certificate the CA signed (PEM)")
        )
        self.declare_parameter(
            "tls_key_file",
            "",
            d(description="dask TLS: the certificate's key (PEM, 0600); empty = in tls_cert_file"),
        )
        self.declare_parameter(
            "cluster", "", d(description="dask: cluster file (slurm | pbs via dask-jobqueue); empty = none")
        )
        self.declare_parameter(
            "concurrent_seeds", 0, d(description="seeds with a generation in flight at once; 0 = all")
        )
        self.declare_parameter("seeds", 0, d(description="number of seeds; 0 = config"))
        self.declare_parameter("seed_offset", 0, d(description="first seed"))
        self.declare_parameter("generations", 0, d(description="0 = config"))
        self.declare_parameter("population", 0, d(description="0 = config"))
        self.declare_parameter("duration_s", 0.0, d(description="episode length; 0 = config"))
        self.declare_parameter(
            "engine", "", d(description="physics engine pybullet | mujoco; empty = config")
        )
        self.declare_parameter("episode_timeout_s", 120.0, d(description="re-queue a genome after this"))
        self.declare_parameter(
            "discover_s", 2.0, d(description="how long to look for sim nodes in the graph")
        )
        self.declare_parameter(
            "export_dir", "", d(description="best genomes; default <db without .sqlite>_best")
        )
        self.declare_parameter("record", False, d(description="record an MCAP log of the run"))
        self.declare_parameter("record_dir", "logs", d(description="where MCAP logs go"))
        self.declare_parameter(
            "record_all_episodes", False, d(description="replay every genome, not only the best")
        )
        self.declare_parameter(
            "live_port", 0, d(description="Foxglove WebSocket live view on 127.0.0.1:<port>; 0 = off")
        )
        self.declare_parameter(
            "live_seed",
            -1,
            d(description="live view: the seed whose best walker is shown; -1 = the run's best"),
        )
        self.refuse_unknown_overrides()  # before anything is created
        self.add_on_set_parameters_callback(self._on_set)
        latched = QoSProfile(
            depth=STATUS_OFFER.depth,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        self.progress_pub = self.create_publisher(DiagnosticStatus, "~/progress", latched)
        self.best_pub = self.create_publisher(Float64MultiArray, "~/best", latched)

    def _on_set(self, params) -> SetParametersResult:
        for p in params:
            problem = validate_parameter(p.name, p.value)
            if problem:
                return SetParametersResult(successful=False, reason=problem)
        return SetParametersResult(successful=True)

    def settings(self) -> JobSettings:
        """The validated parameters."""
        g = {f.name: self.get_parameter(f.name).value for f in dataclasses.fields(JobSettings)}
        for name, value in g.items():
            problem = validate_parameter(name, value)
            if problem:
                raise JobError(problem)
        settings = JobSettings(**g)
        check_settings(settings)  # what no single parameter shows (tls:// needs the files, ...)
        return settings

    def publish_progress(self, info, line: str) -> None:
        """One DiagnosticStatus per generation."""
        keys = (
            "seed",
            "generation",
            "generations",
            "best",
            "mean",
            "worst",
            "best_so_far",
            "evals_per_s",
            "eta_s",
        )
        msg = DiagnosticStatus(level=DiagnosticStatus.OK, name=f"seed {info.seed}", message=line)
        msg.hardware_id = "ppdw_evolve"
        msg.values = [KeyValue(key=k, value=str(getattr(info, k))) for k in keys]
        self.progress_pub.publish(msg)

    def wait_for_acks(self, timeout_s: float = 2.0) -> None:
        """Wait until every matched subscriber has acknowledged the status topics (at most ``timeout_s``
        in all), so the last generation's messages are not lost when the process exits."""
        for pub in (self.progress_pub, self.best_pub):
            if not self.context.ok():
                return
            try:
                pub.wait_for_all_acked(Duration(seconds=timeout_s / 2))
            except Exception:  # the context went down meanwhile (Ctrl-C): nothing to wait for
                return

    def publish_best(self, seed: int, generation: int, fitness: float, loci: list[float]) -> None:
        """The best genome so far."""
        label = f"seed={seed} generation={generation} fitness={fitness!r}"
        dim = MultiArrayDimension(label=label, size=len(loci), stride=len(loci))
        self.best_pub.publish(
            Float64MultiArray(layout=MultiArrayLayout(dim=[dim]), data=[float(x) for x in loci])
        )


def validate_parameter(name: str, value) -> str | None:
    """A reason string if a parameter value is invalid, else None."""
    ints = ("workers", "seeds", "seed_offset", "generations", "population", "concurrent_seeds", "live_port",
            "live_seed")  # fmt: skip
    if name == "backend" and value not in BACKENDS:
        return f"backend must be one of {list(BACKENDS)}, got {value!r}"
    if name in ints and (not isinstance(value, int) or isinstance(value, bool)):
        return f"{name} must be an integer, got {value!r}"
    if name == "workers" and value < 1:
        return f"workers must be >= 1, got {value}"
    if name in ("seeds", "seed_offset", "generations", "population", "concurrent_seeds") and value < 0:
        return f"{name} must be >= 0, got {value}"
    if name == "live_port" and not 0 <= value <= 65535:
        return f"live_port must be 0 (off) or a TCP port 1..65535, got {value}"
    if name == "live_seed" and value < -1:
        return f"live_seed must be -1 (the run's best) or a seed of the run, got {value}"
    if name == "population" and value == 1:
        return "population must be >= 2"
    if name in ("duration_s", "episode_timeout_s", "discover_s") and (
        not isinstance(value, (int, float)) or value < 0
    ):
        return f"{name} must be a number >= 0, got {value!r}"
    if name == "engine" and value not in ("", *ENGINES):
        return f"engine must be one of {list(ENGINES)} (or empty for the config's), got {value!r}"
    if name == "episode_timeout_s" and value == 0:
        return "episode_timeout_s must be > 0"
    if name in (
        "config",
        "db",
        "scheduler_address",
        "cluster",
        "export_dir",
        "record_dir",
        *TLS_FILES,
    ) and not isinstance(value, str):
        return f"{name} must be a string"
    if name in TLS_FILES and value and not os.path.isfile(value):
        return f"{name}: no such file: {value}"
    if name == "scheduler_address" and value and not value.startswith(SCHEMES):
        return f"scheduler_address must be tls://HOST:PORT (or tcp://HOST:PORT), got {value!r}"
    if name in ("resume", "record", "record_all_episodes") and not isinstance(value, bool):
        return f"{name} must be true or false"
    return None


def main(args: list[str] | None = None) -> None:
    """Run the job once; exit status 0 on success, 2 on bad input (also an undeclared parameter),
    130 on Ctrl-C."""
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    rclpy.init(args=args)
    try:
        node = EvolveNode()
    except UnknownParameterError as exc:  # nothing is written: the job has not started
        rclpy.logging.get_logger("evolve").error(str(exc))
        rclpy.try_shutdown()
        sys.exit(2)
    executor = SingleThreadedExecutor()
    executor.add_node(node)

    def spin() -> None:
        try:
            executor.spin()
        except ExternalShutdownException:  # SIGINT/SIGTERM: main() reports it
            pass

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    status = 0
    job = None
    try:
        job = EvolveJob(node.settings(), node=node, publish_progress=node.publish_progress,
                        publish_best=node.publish_best)  # fmt: skip
        summary = job.run()
        print(yaml.safe_dump(summary, sort_keys=False).rstrip(), flush=True)
    except JobError as exc:
        node.get_logger().error(str(exc))
        status = 2
    except Exception as exc:  # report, clean up, exit non-zero: never a bare traceback
        if isinstance(exc, ExternalShutdownException) or not node.context.ok():  # SIGINT/SIGTERM
            print(INTERRUPTED, file=sys.stderr, flush=True)
            status = 130
        else:
            node.get_logger().error(f"evolve failed: {exc!r}")
            logging.getLogger("ppdw_evolve").debug("traceback", exc_info=True)
            status = 1
    except KeyboardInterrupt:
        print(INTERRUPTED, file=sys.stderr, flush=True)
        status = 130
    finally:
        if job is not None:
            job.close()
        node.wait_for_acks()
        rclpy.try_shutdown()
        executor.shutdown(timeout_sec=1.0)
        spinner.join(timeout=2.0)
        node.destroy_node()
    sys.exit(status)


if __name__ == "__main__":
    main()
