"""The dask backend over TLS: a `dask scheduler` and `dask worker` started from the distributed CLI on
127.0.0.1 with a throwaway CA (docs/cluster.md's openssl commands). `evolve` with the right
certificates completes and equals the local backend; a client without them (no files, an
outsider's CA, plain tcp://) is refused with one line, exit 2, and nothing written, and cannot run
code on the workers. Bad certificate files are refused before anything connects; batch-queue
workers (dask-jobqueue) get TLS with temporary credentials or the given files."""

from __future__ import annotations

import dataclasses
import os
import stat
import subprocess
from pathlib import Path

import pytest
from conftest import REPO, executable
from dask_cli import Certs, Cluster, content, error_lines, evolve, local_content, make_certs
from ppdw_evolve.evaluation.jobqueue import ClusterSpec, jobqueue_cluster
from ppdw_evolve.evaluation.tls import ROLES, TlsFiles, plain_tcp_warning
from ppdw_evolve.evolution.job import JobError, JobSettings, check_settings


@pytest.fixture(scope="module")
def certs(tmp_path_factory) -> Certs:
    return make_certs(tmp_path_factory.mktemp("tls"))


@pytest.fixture(scope="module")
def outsider(tmp_path_factory) -> Certs:
    """Someone else's CA and a certificate it signed: what an attacker on the network can make."""
    return make_certs(tmp_path_factory.mktemp("outsider"), name="outsider")


@pytest.fixture(scope="module")
def tls_cluster(tmp_path_factory, certs):
    c = Cluster(tmp_path_factory.mktemp("tls_cluster"), tls=certs)
    c.add_worker("w0")
    c.wait_workers(1)
    yield c
    c.close()


def nothing_written(tmp: Path) -> None:
    assert not (tmp / "run.sqlite").exists() and not (tmp / "best").exists() and not (tmp / "logs").exists()


def record(tmp: Path) -> list[str]:
    return ["-p", "record:=true", "-p", f"record_dir:={tmp / 'logs'}"]


@pytest.mark.timeout(300)
def test_evolve_over_tls_equals_local(tls_cluster, certs, tmp_path, tmp_path_factory):
    assert tls_cluster.address.startswith("tls://127.0.0.1:")
    db = tmp_path / "run.sqlite"
    proc = evolve(
        db, "-p", "backend:=dask", "-p", f"scheduler_address:={tls_cluster.address}", *certs.parameters()
    )
    assert proc.returncode == 0, proc.stderr[-3000:] + proc.stdout[-2000:]
    assert "plain TCP" not in proc.stderr
    assert content(db) == local_content(3, tmp_path_factory)


@pytest.mark.timeout(200)
@pytest.mark.parametrize("client", ["no certificates", "an outsider's certificates", "plain tcp://"])
def test_a_client_without_the_certificates_is_refused_and_nothing_written(
    tls_cluster, outsider, tmp_path, client
):
    address = tls_cluster.address
    extra = outsider.parameters() if client == "an outsider's certificates" else []
    if client == "plain tcp://":
        address = address.replace("tls://", "tcp://")
    proc = evolve(tmp_path / "run.sqlite", "-p", "backend:=dask", "-p", f"scheduler_address:={address}",
                  *extra, *record(tmp_path), timeout=120)  # fmt: skip
    assert proc.returncode == 2, proc.stderr + proc.stdout
    lines = error_lines(proc.stderr)
    assert len(lines) == 1, proc.stderr
    needle = {
        "no certificates": f"scheduler_address {address} is TLS: give tls_ca_file, tls_cert_file and tls_key_file",
        "an outsider's certificates": f"TLS handshake with the scheduler at {address} failed",
        "plain tcp://": f"cannot reach the scheduler at {address}",
    }[client]
    assert needle in lines[0], lines[0]
    nothing_written(tmp_path)


@pytest.mark.timeout(120)
def test_only_a_client_with_the_certificates_can_run_code_on_the_workers(tls_cluster, outsider, tmp_path):
    """What TLS is for: the workers run a client's function only for a client the CA vouches for."""
    from distributed import Client
    from distributed.security import Security

    def attempt(address: str, security, mark: Path) -> str:
        try:
            with Client(address, security=security, timeout="5s") as client:
                client.run(Path.touch, mark)
            return "ran"
        except (OSError, TimeoutError, TypeError) as exc:
            return f"refused: {exc}"

    def sec(c: Certs) -> Security:
        return Security(tls_ca_file=str(c.ca), tls_client_cert=str(c.cert), tls_client_key=str(c.key),
                        require_encryption=True)  # fmt: skip

    tcp = tls_cluster.address.replace("tls://", "tcp://")
    for name, address, security in (("plain", tcp, None), ("outsider", tls_cluster.address, sec(outsider)),
                                    ("none", tls_cluster.address, None)):  # fmt: skip
        assert attempt(address, security, tmp_path / name).startswith("refused"), name
        assert not (tmp_path / name).exists(), name
    assert attempt(tls_cluster.address, tls_cluster.security(), tmp_path / "ours") == "ran"
    assert (tmp_path / "ours").exists()


# ------------------------------------------------------------------ checks before anything connects
def settings(**kw) -> JobSettings:
    return JobSettings(backend="dask", **kw)


def files_of(c: Certs) -> dict:
    return {"tls_ca_file": str(c.ca), "tls_cert_file": str(c.cert), "tls_key_file": str(c.key)}


def test_good_files_pass_as_absolute_paths(certs, monkeypatch):
    monkeypatch.chdir(certs.ca.parent)
    files = check_settings(settings(scheduler_address="tls://10.0.0.1:8786", tls_ca_file="ca.pem",
                                    tls_cert_file="cert.pem", tls_key_file="key.pem"))  # fmt: skip
    assert files == TlsFiles(str(certs.ca), str(certs.cert), str(certs.key))
    assert check_settings(settings(scheduler_address="tcp://127.0.0.1:8786")) is None


@pytest.mark.parametrize(
    "change,needle",
    [({"tls_ca_file": "/nonexistent/ca.pem"}, "tls_ca_file: no such file: /nonexistent/ca.pem"),
     ({"tls_cert_file": ""}, "missing tls_cert_file"),
     ({"scheduler_address": "tcp://10.0.0.1:8786"}, "need a tls:// scheduler_address"),
     ({"scheduler_address": "10.0.0.1:8786"}, "scheduler_address must be tls://HOST:PORT"),
     ({"scheduler_address": ""}, "are for a tls:// scheduler_address or a cluster file"),
     ({"backend": "local", "scheduler_address": ""}, "need backend:=dask"),
     ({"tls_key_file": "OUTSIDER_KEY"}, "do not load as a PEM certificate and its key"),
     ({"tls_ca_file": "KEY"}, "is not a PEM CA certificate"),
     ({"tls_key_file": "READABLE_KEY"}, "can be read by other users (mode 0644): chmod 600")],
)  # fmt: skip
def test_bad_tls_settings_are_one_line_with_the_fix(certs, outsider, tmp_path, change, needle):
    readable = tmp_path / "key.pem"
    readable.write_bytes(certs.key.read_bytes())
    readable.chmod(0o644)
    names = {"OUTSIDER_KEY": str(outsider.key), "KEY": str(certs.key), "READABLE_KEY": str(readable)}
    kw = {"scheduler_address": "tls://10.0.0.1:8786", **files_of(certs)}
    kw.update({k: names.get(v, v) for k, v in change.items()})
    with pytest.raises(JobError) as err:
        check_settings(dataclasses.replace(settings(), **kw))
    assert needle in str(err.value) and "\n" not in str(err.value), str(err.value)


@pytest.mark.timeout(120)
def test_evolve_refuses_a_missing_certificate_file_before_writing(tls_cluster, certs, tmp_path):
    proc = evolve(tmp_path / "run.sqlite", "-p", "backend:=dask", "-p", f"scheduler_address:={tls_cluster.address}",
                  *certs.parameters(), "-p", f"tls_key_file:={tmp_path / 'gone.pem'}", *record(tmp_path),
                  timeout=90)  # fmt: skip
    assert proc.returncode == 2, proc.stderr + proc.stdout
    lines = error_lines(proc.stderr)
    assert len(lines) == 1 and f"tls_key_file: no such file: {tmp_path / 'gone.pem'}" in lines[0], proc.stderr
    nothing_written(tmp_path)


def test_plain_tcp_to_another_host_is_warned_about_loopback_is_not():
    line = plain_tcp_warning("tcp://10.1.2.3:8786")
    assert line and "\n" not in line and "anyone who can reach that port can run code" in line
    assert "use tls://" in line
    assert plain_tcp_warning("tcp://login1:8786")  # a name: not looked up, warned about
    for quiet in ("tcp://127.0.0.1:8786", "tcp://localhost:8786", "tcp://[::1]:8786", "tls://10.1.2.3:8786"):
        assert plain_tcp_warning(quiet) is None, quiet


# ------------------------------------------------------------------ batch-queue workers (dask-jobqueue)
def spec(tmp: Path) -> ClusterSpec:
    return ClusterSpec(cluster="slurm", cores=2, memory="4GB", walltime="00:10:00", queue="q",
                       interface="lo", shared_temp_directory=str(tmp))  # fmt: skip


def worker_line(script: str) -> str:
    return next(ln for ln in script.splitlines() if "distributed.cli.dask_worker" in ln)


@pytest.mark.timeout(120)
def test_jobqueue_workers_get_temporary_credentials_by_default(tmp_path):
    cluster = jobqueue_cluster(spec(tmp_path))
    try:
        assert cluster.scheduler_address.startswith("tls://127.0.0.1:")
        worker = worker_line(cluster.job_script())
        assert worker.split()[3].startswith("tls://") and "--protocol tls://" in worker
        (shared,) = tmp_path.iterdir()
        assert shared.name.startswith(".ppdw-tls-") and stat.S_IMODE(shared.stat().st_mode) == 0o700
        args = worker.split()
        for flag in ("--tls-ca-file", "--tls-cert", "--tls-key"):
            path = Path(args[args.index(flag) + 1])
            assert path.parent == shared and path.is_file() and stat.S_IMODE(path.stat().st_mode) == 0o600
        key = Path(args[args.index("--tls-key") + 1]).read_text()
        assert "PRIVATE KEY" in key
    finally:
        cluster.close()


@pytest.mark.timeout(120)
def test_jobqueue_workers_use_the_given_files(tmp_path, certs):
    files = TlsFiles(str(certs.ca), str(certs.cert), str(certs.key))
    cluster = jobqueue_cluster(spec(tmp_path), files.security(ROLES))
    try:
        assert cluster.scheduler_address.startswith("tls://")
        worker = worker_line(cluster.job_script())
        for flag, path in (("--tls-ca-file", certs.ca), ("--tls-cert", certs.cert), ("--tls-key", certs.key)):
            assert f"{flag} {path}" in worker, worker
        assert list(tmp_path.iterdir()) == []  # no temporary copies
    finally:
        cluster.close()


def test_cluster_jobs_cli_writes_tls_workers_and_refuses_tls_without_files(certs, tmp_path):
    cli = [
        str(executable("ppdw_evolve", "cluster_jobs")),
        "--cluster",
        str(REPO / "configs" / "cluster_slurm.yaml"),
    ]
    rel = {"cwd": certs.ca.parent, "capture_output": True, "text": True, "timeout": 60}
    tls = ["--tls-ca-file", "ca.pem", "--tls-cert", "cert.pem", "--tls-key", "key.pem"]  # relative here
    out = subprocess.run([*cli, "--scheduler", "tls://login1:8786", *tls], **rel)
    assert out.returncode == 0 and out.stderr == "", out.stderr
    worker = worker_line(out.stdout)
    assert worker.startswith("python -m distributed.cli.dask_worker tls://login1:8786")
    assert "--protocol tls://" in worker
    for flag, path in (("--tls-ca-file", certs.ca), ("--tls-cert", certs.cert), ("--tls-key", certs.key)):
        assert f"{flag} {path}" in worker, worker  # absolute: the job starts elsewhere
    bad = subprocess.run([*cli, "--scheduler", "tls://login1:8786"], **rel)
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.strip() == ("cluster_jobs: --scheduler tls://login1:8786 is TLS: give --tls-ca-file, "
                                  "--tls-cert and --tls-key (the scheduler's CA and a certificate it signed)")  # fmt: skip
    plain = subprocess.run([*cli, "--scheduler", "tcp://10.1.2.3:8786"], **rel)
    assert plain.returncode == 0 and "dask_worker tcp://10.1.2.3:8786" in plain.stdout
    (warning,) = plain.stderr.splitlines()
    assert "is plain TCP: anyone who can reach that port can run code" in warning
    assert os.listdir(tmp_path) == []
