"""What TLS costs the dask backend: a `dask scheduler` and one `dask worker` from the distributed
CLI on 127.0.0.1, plain tcp:// and tls:// (a throwaway CA made with openssl, as docs/cluster.md
shows), alternately; per round, N empty tasks submitted through ``DaskEvaluator``'s path (one
``client.map`` of a picklable no-op) and gathered, and the time to connect a client.

    python bench/bench_dask_tls.py [--tasks 400] [--rounds 3]

Wall clock on a machine that may be shared: read the TLS / TCP ratio of adjacent rounds.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DASK = Path(sys.executable).parent / "dask"


def noop(i: int) -> int:
    return i


def certs(folder: Path) -> list[str]:
    """A CA and a certificate it signed (openssl), as the distributed CLI's flags."""
    ca, cert, key = folder / "ca.pem", folder / "cert.pem", folder / "key.pem"
    for cmd in (
        ["req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", folder / "ca.key", "-out", ca, "-days", "1",
         "-subj", "/CN=bench-ca"],
        ["req", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", folder / "c.csr", "-subj", "/CN=bench"],
        ["x509", "-req", "-in", folder / "c.csr", "-CA", ca, "-CAkey", folder / "ca.key", "-CAcreateserial",
         "-out", cert, "-days", "1"],
    ):  # fmt: skip
        subprocess.run(["openssl", *map(str, cmd)], check=True, capture_output=True)
    return ["--tls-ca-file", str(ca), "--tls-cert", str(cert), "--tls-key", str(key)]


def start(folder: Path, flags: list[str]) -> tuple[list[subprocess.Popen], str]:
    """A scheduler and one single-threaded worker; their processes and the scheduler's address."""
    file = folder / "scheduler.json"
    common = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "start_new_session": True}
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(file), *flags], **common)]  # fmt: skip
    while not file.exists() or not file.read_text().strip():
        time.sleep(0.1)
    procs.append(subprocess.Popen([str(DASK), "worker", "--scheduler-file", str(file), "--nthreads", "1",
                                   "--no-dashboard", "--host", "127.0.0.1", *flags], **common))  # fmt: skip
    return procs, json.loads(file.read_text())["address"]


def security(flags: list[str]):
    from distributed.security import Security

    if not flags:
        return None
    ca, cert, key = flags[1], flags[3], flags[5]
    return Security(tls_ca_file=ca, tls_client_cert=cert, tls_client_key=key, require_encryption=True)


def round_trip(address: str, flags: list[str], n: int) -> tuple[float, float]:
    """(connect s, wall s per task) for n empty tasks."""
    from distributed import Client

    t0 = time.perf_counter()
    with Client(address, security=security(flags), timeout="30s") as client:
        connect = time.perf_counter() - t0
        client.wait_for_workers(1, timeout=60)
        client.gather(client.map(noop, range(20), pure=False))  # warm
        t1 = time.perf_counter()
        assert client.gather(client.map(noop, range(n), pure=False)) == list(range(n))
        return connect, (time.perf_counter() - t1) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=400)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tls = certs(Path(tmp))
        clusters = {}
        try:
            for name, flags in (("tcp", []), ("tls", tls)):
                (Path(tmp) / name).mkdir()
                clusters[name] = (*start(Path(tmp) / name, flags), flags)
            results: dict[str, list[tuple[float, float]]] = {"tcp": [], "tls": []}
            for r in range(args.rounds):
                for name in ("tcp", "tls") if r % 2 == 0 else ("tls", "tcp"):
                    _, address, flags = clusters[name]
                    results[name].append(round_trip(address, flags, args.tasks))
            for name, rows in results.items():
                per = [p * 1e3 for _, p in rows]
                con = [c * 1e3 for c, _ in rows]
                print(f"{name}: {args.tasks} empty tasks x {args.rounds}: per task {', '.join(f'{x:.2f}' for x in per)} ms "
                      f"(median {statistics.median(per):.2f}); connect median {statistics.median(con):.1f} ms")  # fmt: skip
            ratios = [t[1] / c[1] for t, c in zip(results["tls"], results["tcp"], strict=True)]
            print(f"tls / tcp per task: {', '.join(f'{x:.2f}x' for x in ratios)}")
        finally:
            for procs, _, _ in clusters.values():
                for p in procs:
                    if p.poll() is None:
                        os.killpg(p.pid, signal.SIGTERM)
                for p in procs:
                    p.wait(timeout=30)


if __name__ == "__main__":
    main()
