"""Dask clusters for the ``dask`` backend: connecting to a scheduler within a bounded time, checking
that every worker runs the same code and config, and batch-queue clusters (SLURM, PBS) through
dask-jobqueue.

Same code: :func:`code_fingerprint` hashes the simulator's sources (``ppdw_sim``), the evaluation
function's module, the versions of the physics and numerics packages, and the config as the worker
unpickled it. A worker whose fingerprint differs would compute other fitnesses, so the run is
refused (``warm_up``), and every task checks again on its worker (a worker that joins later).
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import inspect
import json
import logging
import ssl
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)

FINGERPRINT_PACKAGES = ("ppdw_sim", "ppdw_evolve", "numpy", "pybullet", "mujoco", "distributed")
"""Distributions whose versions enter the fingerprint (those not installed count as absent)."""


class WorkerMismatchError(RuntimeError):
    """A Dask worker runs other code or another config than the evolve process."""


def _sources_digest(module_file: str | None) -> str:
    """SHA-256 of the ``.py`` files of the package holding ``module_file`` (relative names + bytes)."""
    if not module_file:
        return "none"
    root = Path(module_file).resolve().parent
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes())
    return h.hexdigest()[:16]


def _config_digest(config: Any) -> str:
    data = config if isinstance(config, dict) else config.to_dict()
    data = {k: v for k, v in data.items() if k != "source_path"}
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]


def code_fingerprint(fn: Any, config: Any) -> str:
    """What must be equal on every worker: versions, simulator sources, eval function, config."""
    import ppdw_sim

    parts = []
    for dist in FINGERPRINT_PACKAGES:
        try:
            parts.append(f"{dist}={importlib.metadata.version(dist)}")
        except importlib.metadata.PackageNotFoundError:
            parts.append(f"{dist}=absent")
    module = inspect.getmodule(fn)
    parts.append(f"ppdw_sim sources={_sources_digest(ppdw_sim.__file__)}")
    fn_file = getattr(module, "__file__", None)
    fn_digest = hashlib.sha256(Path(fn_file).read_bytes()).hexdigest()[:16] if fn_file else "none"
    parts.append(f"eval={getattr(fn, '__module__', '?')}.{getattr(fn, '__qualname__', '?')}:{fn_digest}")
    parts.append(f"config={_config_digest(config)}")
    return "; ".join(parts)


def explain_mismatch(worker: str, theirs: str, ours: str) -> str:
    """One line: which fingerprint parts differ between a worker and this process."""
    a, b = dict(p.split("=", 1) for p in theirs.split("; ")), dict(p.split("=", 1) for p in ours.split("; "))
    diff = [f"{k} {a.get(k)!s} (here {b.get(k)!s})" for k in b if a.get(k) != b.get(k)]
    return f"worker {worker} runs other code or config: {', '.join(diff) or theirs}"


_CHECKED: dict[str, str] = {}
"""Per worker process: expected fingerprint -> its own (computed once)."""


def evaluate_checked(
    fn: Any, expected: str, config: Any, loci: list[float], conditions: list | None = None
) -> dict:
    """``fn(config, loci)`` on a Dask worker, after checking the worker's fingerprint; with
    ``conditions``, the robust result over them (``base.robust_task``)."""
    own = _CHECKED.get(expected)
    if own is None:
        own = _CHECKED[expected] = code_fingerprint(fn, config)
    if own != expected:
        from distributed import get_worker

        raise WorkerMismatchError(explain_mismatch(get_worker().address, own, expected))
    if conditions is None:
        return fn(config, loci)
    from ppdw_evolve.evaluation.base import robust_task

    return robust_task(fn, config, loci, conditions)


def evaluate_checked_batch(
    fn: Any, expected: str, config: Any, loci: list[list[float]], conditions: list | None = None
) -> list[dict]:
    """One task's genomes on a Dask worker (``base.batch_task``), after the fingerprint check of
    :func:`evaluate_checked`."""
    own = _CHECKED.get(expected)
    if own is None:
        own = _CHECKED[expected] = code_fingerprint(fn, config)
    if own != expected:
        from distributed import get_worker

        raise WorkerMismatchError(explain_mismatch(get_worker().address, own, expected))
    from ppdw_evolve.evaluation.base import batch_task

    return batch_task(fn, config, loci, conditions)


def check_workers(client: Any, fn: Any, config: Any, expected: str) -> str | None:
    """Why the connected workers cannot be used (one line per mismatching worker), or None."""
    found = client.run(code_fingerprint, fn, config)
    bad = [explain_mismatch(addr, fp, expected) for addr, fp in sorted(found.items()) if fp != expected]
    if not bad:
        return None
    return f"dask: refused {len(bad)} of {len(found)} workers: " + "; ".join(bad)


def connect(address: str, timeout_s: float, security: Any = None) -> Any:
    """A ``distributed.Client`` on the scheduler at ``address`` (with ``security``, a
    ``distributed.security.Security``, for tls://); EvaluationError within ``timeout_s``."""
    from distributed import Client

    from ppdw_evolve.evaluation.base import EvaluationError

    try:
        return Client(address, timeout=f"{timeout_s}s", security=security)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if _tls_refused(exc):
            raise EvaluationError(
                f"dask: the TLS handshake with the scheduler at {address} failed ({reason}); tls_ca_file must be "
                "the CA that signed the scheduler's certificate, and tls_cert_file/tls_key_file a certificate "
                "that CA signed"
            ) from None
        raise EvaluationError(
            f"dask: cannot reach the scheduler at {address} within {timeout_s:.0f} s ({reason}); "
            "is `dask scheduler` running there, and is the address tcp://HOST:PORT "
            "(tls://HOST:PORT with the tls_* files for a TLS scheduler)?"
        ) from None


def _tls_refused(exc: BaseException) -> bool:
    """Whether a connection error is a refused TLS handshake (certificates), not an absent scheduler."""
    from distributed.comm.core import FatalCommClosedError

    return isinstance(exc, (FatalCommClosedError, ssl.SSLError)) or "SSL" in str(exc)
