"""Dask workers on a university batch-queue cluster (SLURM or PBS) through dask-jobqueue.

A cluster file (``configs/cluster_slurm.yaml``, ``configs/cluster_pbs.yaml``) says how one batch
job looks: ``cluster`` (slurm | pbs), ``cores`` (= worker processes per job, one thread each: an
episode is one core), ``memory``, ``walltime``, ``queue``, ``jobs`` (how many to submit), and
optionally ``account``, ``job_script_prologue`` (shell lines run before the worker: activate the
venv, source the workspace), ``job_extra_directives``, ``log_directory``, ``interface``, ``python``
(the worker's interpreter, default ``python`` of the activated venv), ``shared_temp_directory``
(where the workers read temporary TLS credentials, default the current directory: it must be on a
filesystem the compute nodes see).

TLS: workers always join over tls://. With the scheduler in the evolve process the credentials are
temporary by default (``Security.temporary()``: a new self-signed certificate in memory, its
worker copy written 0600 into a fresh 0700 folder in ``shared_temp_directory`` for the jobs to read,
removed when the cluster closes), or the files given (:class:`~ppdw_evolve.evaluation.tls.TlsFiles`).
Job scripts for a running scheduler carry the files given (``--tls-ca-file``, ``--tls-cert``,
``--tls-key``).

Two ways to use it: the evolve process hosts the scheduler and submits the jobs itself
(:func:`start_jobqueue_cluster`, ``evolve -p cluster:=FILE``), or a long-lived ``dask scheduler``
on the login node gets workers from job scripts built by :func:`job_script` (the ``cluster_jobs``
CLI), and evolve connects with ``scheduler_address``.
"""

from __future__ import annotations

import shutil
import tempfile
import weakref
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import yaml

KINDS = ("slurm", "pbs")


class ClusterConfigError(ValueError):
    """A cluster file that cannot be used (the message names the key)."""


@dataclass(frozen=True)
class ClusterSpec:
    """One batch job of Dask workers (see the module docstring for the keys)."""

    cluster: str
    cores: int
    memory: str
    walltime: str
    queue: str
    jobs: int = 1
    account: str = ""
    job_script_prologue: list[str] = field(default_factory=list)
    job_extra_directives: list[str] = field(default_factory=list)
    log_directory: str = ""
    interface: str = ""
    python: str = "python"
    """The worker's interpreter on the compute node (after the prologue activated the venv)."""
    shared_temp_directory: str = ""
    """Where temporary TLS credentials go for the workers to read (shared filesystem); "" = cwd."""

    @property
    def processes(self) -> int:
        """Worker processes per job (one per core)."""
        return self.cores

    def job_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of dask-jobqueue's ``SLURMJob`` / ``PBSJob`` (and their clusters)."""
        kw: dict[str, Any] = {
            "cores": self.cores, "processes": self.processes, "memory": self.memory,
            "walltime": self.walltime, "queue": self.queue, "job_name": "ppdw-worker",
            "job_script_prologue": list(self.job_script_prologue),
            "job_extra_directives": list(self.job_extra_directives),
            "python": self.python,
        }  # fmt: skip
        if self.account:
            kw["account"] = self.account
        if self.log_directory:
            kw["log_directory"] = self.log_directory
        if self.interface:
            kw["interface"] = self.interface
        return kw


def load_cluster_spec(path: str | Path) -> ClusterSpec:
    """The :class:`ClusterSpec` of a cluster YAML file (ClusterConfigError on a bad one)."""
    p = Path(path)
    try:
        data = yaml.safe_load(p.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ClusterConfigError(f"cluster file {p}: {exc}") from None
    if not isinstance(data, dict):
        raise ClusterConfigError(f"cluster file {p}: expected a mapping of keys, got {type(data).__name__}")
    return spec_from_dict(data, str(p))


def spec_from_dict(data: dict, where: str = "cluster") -> ClusterSpec:
    """Validate a cluster mapping (unknown keys, kinds, positive counts, types)."""
    known = {f.name for f in fields(ClusterSpec)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ClusterConfigError(f"{where}: unknown keys {unknown}; known: {sorted(known)}")
    missing = sorted(k for k in ("cluster", "cores", "memory", "walltime", "queue") if k not in data)
    if missing:
        raise ClusterConfigError(f"{where}: missing keys {missing}")
    if data["cluster"] not in KINDS:
        raise ClusterConfigError(f"{where}: cluster must be one of {list(KINDS)}, got {data['cluster']!r}")
    for key in ("cores", "jobs"):
        value = data.get(key, 1)
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ClusterConfigError(f"{where}: {key} must be an integer >= 1, got {value!r}")
    for key in (
        "memory",
        "walltime",
        "queue",
        "account",
        "log_directory",
        "interface",
        "python",
        "shared_temp_directory",
    ):
        if key in data and not isinstance(data[key], str):
            raise ClusterConfigError(f"{where}: {key} must be a string, got {data[key]!r}")
    for key in ("job_script_prologue", "job_extra_directives"):
        value = data.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ClusterConfigError(f"{where}: {key} must be a list of strings, got {value!r}")
    return ClusterSpec(**data)


def _classes(kind: str) -> tuple[type, type]:
    if kind == "slurm":
        from dask_jobqueue.slurm import SLURMCluster, SLURMJob

        return SLURMJob, SLURMCluster
    from dask_jobqueue.pbs import PBSCluster, PBSJob

    return PBSJob, PBSCluster


def job_script(spec: ClusterSpec, scheduler_address: str, security: Any = None) -> str:
    """The batch script of one job of workers joining the scheduler at ``scheduler_address``
    (with ``security``, a file-based ``Security``: over TLS, presenting its worker certificate)."""
    job_cls, _ = _classes(spec.cluster)
    tls = {"security": security, "protocol": "tls://"} if security is not None else {}
    return job_cls(scheduler=scheduler_address, name="ppdw-worker", **tls, **spec.job_kwargs()).job_script()


def submit_command(spec: ClusterSpec) -> str:
    """``sbatch`` or ``qsub``."""
    job_cls, _ = _classes(spec.cluster)
    return job_cls.submit_command


def jobqueue_cluster(spec: ClusterSpec, security: Any = None) -> Any:
    """A dask-jobqueue cluster, its scheduler in this process, TLS only, no job submitted yet.

    ``security`` None: temporary credentials (see the module docstring)."""
    from ppdw_evolve.evaluation.tls import temporary_security

    _, cluster_cls = _classes(spec.cluster)
    if security is not None:  # files: the job scripts name them
        return cluster_cls(
            scheduler_options={"dashboard": False, "dashboard_address": ":0"}, security=security,
            protocol="tls://", **spec.job_kwargs(),
        )  # fmt: skip
    security = temporary_security()
    base = Path(spec.shared_temp_directory or ".").expanduser().resolve()
    try:
        base.mkdir(parents=True, exist_ok=True)
        shared = tempfile.mkdtemp(prefix=".ppdw-tls-", dir=base)  # mode 0700
    except OSError as exc:
        raise ClusterConfigError(f"shared_temp_directory {base}: {exc}") from None
    try:
        cluster = cluster_cls(
            scheduler_options={"dashboard": False, "dashboard_address": ":0"}, security=security,
            protocol="tls://", shared_temp_directory=shared, **spec.job_kwargs(),
        )  # fmt: skip
    except BaseException:
        shutil.rmtree(shared, ignore_errors=True)
        raise
    # dask-jobqueue keeps the worker copies open as NamedTemporaryFile attributes (_job_<key>)
    handles = [v for k, v in vars(cluster).items() if k.startswith("_job_") and hasattr(v, "close")]
    weakref.finalize(cluster, _remove_credentials, shared, handles)  # when collected, or at exit
    return cluster


def _remove_credentials(folder: str, handles: list) -> None:
    """Delete the temporary credentials written for the workers, then their folder."""
    for handle in handles:
        try:
            handle.close()  # a NamedTemporaryFile: deletes its file
        except OSError:
            pass
    shutil.rmtree(folder, ignore_errors=True)


def start_jobqueue_cluster(spec: ClusterSpec, security: Any = None) -> Any:
    """:func:`jobqueue_cluster` scaled to ``spec.jobs`` jobs (submitted)."""
    cluster = jobqueue_cluster(spec, security)
    cluster.scale(jobs=spec.jobs)
    return cluster
