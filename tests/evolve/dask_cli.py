"""Shared by the Dask cluster tests: `dask scheduler` / `dask worker` processes started from the
distributed CLI on 127.0.0.1 (plain or TLS), the installed `evolve` node run to completion, the
local backend's reference databases (computed once per test session), and throwaway TLS
certificates made with the openssl commands docs/cluster.md shows."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from conftest import REPO, executable
from ppdw_evolve.store.results import ResultsStore

DASK = Path(sys.executable).parent / "dask"
TINY = ["-p", "config:=configs/demo.yaml", "-p", "seeds:=2", "-p", "population:=6", "-p", "duration_s:=1.5"]


def evolve(
    db: Path, *extra: str, generations: int = 3, timeout: float = 240.0, env: dict | None = None
) -> subprocess.CompletedProcess:
    """Run the installed evolve node to completion."""
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", f"generations:={generations}",
           "-p", f"db:={db}", "-p", f"export_dir:={db.parent / 'best'}", *extra]  # fmt: skip
    return subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=timeout, env=env)


def content(db: Path) -> dict:
    with ResultsStore.open_readonly(db) as store:
        return store.content()


def error_lines(stderr: str) -> list[str]:
    """stderr without blank lines and pybullet's import banner."""
    return [ln for ln in stderr.splitlines() if ln.strip() and not ln.startswith("pybullet build time")]


_LOCAL: dict[int, dict] = {}


def local_content(generations: int, tmp_path_factory) -> dict:
    """The local backend's database (2 workers, one seed at a time), once per session per length."""
    if generations not in _LOCAL:
        db = tmp_path_factory.mktemp(f"local{generations}") / "run.sqlite"
        proc = evolve(db, "-p", "backend:=local", "-p", "workers:=2", "-p", "concurrent_seeds:=1",
                      generations=generations)  # fmt: skip
        assert proc.returncode == 0, proc.stderr + proc.stdout
        _LOCAL[generations] = content(db)
    return _LOCAL[generations]


@dataclass(frozen=True)
class Certs:
    """A CA certificate, a certificate it signed and that certificate's key (PEM files)."""

    ca: Path
    cert: Path
    key: Path

    def flags(self) -> list[str]:
        """The distributed CLI's flags."""
        return ["--tls-ca-file", str(self.ca), "--tls-cert", str(self.cert), "--tls-key", str(self.key)]

    def parameters(self) -> list[str]:
        """The evolve node's parameters."""
        pairs = (("tls_ca_file", self.ca), ("tls_cert_file", self.cert), ("tls_key_file", self.key))
        return [arg for name, path in pairs for arg in ("-p", f"{name}:={path}")]


def make_certs(folder: Path, name: str = "ppdw") -> Certs:
    """A new CA and a certificate it signed, with docs/cluster.md's openssl commands (1 day)."""
    folder.mkdir(parents=True, exist_ok=True)
    ca, ca_key, csr = folder / "ca.pem", folder / "ca.key", folder / "cert.csr"
    cert, key = folder / "cert.pem", folder / "key.pem"
    for cmd in (
        ["req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", ca_key, "-out", ca, "-days", "1",
         "-subj", f"/CN={name}-dask-ca"],
        ["req", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", csr, "-subj", f"/CN={name}-dask"],
        ["x509", "-req", "-in", csr, "-CA", ca, "-CAkey", ca_key, "-CAcreateserial", "-out", cert, "-days", "1"],
    ):  # fmt: skip
        subprocess.run(["openssl", *map(str, cmd)], check=True, capture_output=True, timeout=60)
    key.chmod(0o600)
    return Certs(ca, cert, key)


class Cluster:
    """A `dask scheduler` and its `dask worker` processes on 127.0.0.1 (stopped by ``close``);
    with ``tls``, all of them use those certificates and the address is tls://."""

    def __init__(self, tmp: Path, tls: Certs | None = None) -> None:
        self.tmp = tmp
        self.tls = tls
        self.file = tmp / "scheduler.json"
        self.procs: list[subprocess.Popen] = []
        self.scheduler = self._start(["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                      "--scheduler-file", str(self.file), *self._tls()], "scheduler")  # fmt: skip
        deadline = time.monotonic() + 60
        while not self.file.exists() or not self.file.read_text().strip():
            if time.monotonic() > deadline or self.scheduler.poll() is not None:
                raise RuntimeError(f"dask scheduler did not start: {self.log('scheduler')}")
            time.sleep(0.1)
        self.address = json.loads(self.file.read_text())["address"]
        self.workers: list[subprocess.Popen] = []

    def _tls(self) -> list[str]:
        return self.tls.flags() if self.tls else []

    def _start(self, args: list[str], name: str, env: dict | None = None) -> subprocess.Popen:
        out = open(self.tmp / f"{name}.log", "w")  # noqa: SIM115 - closed with the process
        proc = subprocess.Popen([str(DASK), *args], stdout=out, stderr=subprocess.STDOUT, cwd=REPO,
                                env=env or dict(os.environ), start_new_session=True)  # fmt: skip
        self.procs.append(proc)
        return proc

    def log(self, name: str) -> str:
        return (self.tmp / f"{name}.log").read_text()[-3000:]

    def add_worker(self, name: str, nanny: bool = True, pythonpath: str | None = None) -> subprocess.Popen:
        """One single-threaded worker process (``--no-nanny``: SIGKILL ends it for good)."""
        env = dict(os.environ)
        if pythonpath:
            env["PYTHONPATH"] = os.pathsep.join([pythonpath, env.get("PYTHONPATH", "")])
        args = ["worker", "--scheduler-file", str(self.file), "--nthreads", "1", "--no-dashboard",
                "--host", "127.0.0.1", "--name", name, "--nanny" if nanny else "--no-nanny", *self._tls()]  # fmt: skip
        proc = self._start(args, name, env)
        self.workers.append(proc)
        return proc

    def security(self):
        """A client's ``distributed.security.Security`` for this cluster (None: plain TCP)."""
        if self.tls is None:
            return None
        from distributed.security import Security

        return Security(tls_ca_file=str(self.tls.ca), tls_client_cert=str(self.tls.cert),
                        tls_client_key=str(self.tls.key), require_encryption=True)  # fmt: skip

    def wait_workers(self, n: int) -> None:
        from distributed import Client

        with Client(self.address, timeout="30s", security=self.security()) as client:
            client.wait_for_workers(n, timeout=120)

    def close(self) -> None:
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
