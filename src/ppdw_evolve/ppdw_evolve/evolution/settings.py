"""The evolve node's settings: the parameters as one frozen record, the checks no single parameter
shows, and the config they select (the file with the node's overrides).

No rclpy import here; job.py runs them.
"""

from __future__ import annotations

from dataclasses import dataclass

from ppdw_sim.experiment.config import ConfigError, ExperimentConfig, load_config

from ppdw_evolve.evaluation.tls import TlsError, TlsFiles, check_address


class JobError(RuntimeError):
    """Bad settings or a failed run; the message says what to do."""


@dataclass(frozen=True)
class JobSettings:
    """The evolve node's parameters (0 / "" mean: take the config's value / the default)."""

    config: str = "configs/demo.yaml"
    backend: str = "ros"
    workers: int = 1
    db: str = ""
    resume: bool = False
    scheduler_address: str = ""
    cluster: str = ""
    concurrent_seeds: int = 0
    seeds: int = 0
    seed_offset: int = 0
    generations: int = 0
    population: int = 0
    duration_s: float = 0.0
    engine: str = ""
    episode_timeout_s: float = 120.0
    discover_s: float = 2.0
    export_dir: str = ""
    record: bool = False
    record_dir: str = "logs"
    record_all_episodes: bool = False
    live_port: int = 0
    """Foxglove WebSocket live view on 127.0.0.1:live_port; 0 = off."""
    tls_ca_file: str = ""
    """dask over TLS: the CA certificate (PEM) of a tls:// scheduler_address or of a cluster file's jobs."""
    tls_cert_file: str = ""
    """dask over TLS: a certificate the CA signed (PEM)."""
    tls_key_file: str = ""
    """dask over TLS: the certificate's private key (PEM, mode 0600); empty = appended to tls_cert_file."""
    live_seed: int = -1
    """The seed whose best walker the live view shows first; -1 = the run's best (any seed)."""


def check_settings(s: JobSettings) -> TlsFiles | None:
    """What no single parameter shows (JobError, one line): the backend's options go together, a
    tls:// address has certificate files that load. Returns the TLS files (None: none given)."""
    if s.scheduler_address and s.cluster:
        raise JobError("give scheduler_address or cluster, not both")
    try:
        files = TlsFiles.from_parameters(s.tls_ca_file, s.tls_cert_file, s.tls_key_file)
        if s.backend != "dask" and (s.scheduler_address or s.cluster or files):
            raise JobError(
                f"scheduler_address, cluster and tls_* files need backend:=dask (backend is {s.backend!r})"
            )
        if s.scheduler_address:
            check_address(s.scheduler_address, files)
        elif files is not None and not s.cluster:
            raise JobError("tls_ca_file/tls_cert_file/tls_key_file are for a tls:// scheduler_address or a "
                           "cluster file (the embedded LocalCluster stays on this machine)")  # fmt: skip
        if files is not None:
            files.check()
            files = files.absolute()
    except TlsError as exc:
        raise JobError(str(exc)) from None
    return files


def effective_config(s: JobSettings) -> ExperimentConfig:
    """The config file with the node's overrides applied."""
    try:
        base = load_config(s.config)
        return base.with_overrides(
            seeds=s.seeds or None,
            generations=s.generations or None,
            population=s.population or None,
            duration_s=s.duration_s or None,
            engine=s.engine or None,
        )
    except ConfigError as exc:
        raise JobError(f"config: {exc}") from None
