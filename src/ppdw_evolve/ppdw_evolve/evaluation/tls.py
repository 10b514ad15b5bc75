"""TLS for the ``dask`` backend: certificate files, the checks made before anything connects, and
the warning for a scheduler reached over plain TCP.

Dask runs whatever (pickled) function a client sends, so whoever can reach a plain ``tcp://``
scheduler can run code as the user of its workers. With ``tls://`` and a CA, the scheduler, its
workers and its clients each present a certificate the CA signed, and refuse any other peer
(Dask's ``distributed.security.Security``, ``require_encryption``).

Files: ``ca_file`` (the CA certificate, PEM), ``cert_file`` (this side's certificate, signed by the
CA) and ``key_file`` (its private key; empty = appended to ``cert_file``), Dask's ``--tls-ca-file``,
``--tls-cert`` and ``--tls-key``. One certificate may serve every role (scheduler, worker, client).
"""

from __future__ import annotations

import ipaddress
import os
import ssl
import stat
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

SCHEMES = ("tcp://", "tls://")
"""The scheduler address schemes the dask backend accepts."""

ROLES = ("client", "scheduler", "worker")


class TlsError(ValueError):
    """Certificate files or a scheduler address that cannot be used (one line, says the fix)."""


@dataclass(frozen=True)
class TlsFiles:
    """A CA certificate, a certificate it signed and that certificate's key (PEM file paths)."""

    ca_file: str
    cert_file: str
    key_file: str = ""
    """Empty: the key is appended to ``cert_file``."""

    @classmethod
    def from_parameters(cls, ca_file: str, cert_file: str, key_file: str) -> TlsFiles | None:
        """The files given as ``tls_ca_file`` / ``tls_cert_file`` / ``tls_key_file``; None if none is.

        Raises TlsError when some are given but not the CA and the certificate."""
        if not (ca_file or cert_file or key_file):
            return None
        missing = [n for n, v in (("tls_ca_file", ca_file), ("tls_cert_file", cert_file)) if not v]
        if missing:
            raise TlsError(
                f"TLS needs tls_ca_file and tls_cert_file (and tls_key_file); missing {' and '.join(missing)}"
            )
        return cls(ca_file, cert_file, key_file)

    @property
    def key(self) -> str:
        """The file holding the private key."""
        return self.key_file or self.cert_file

    def absolute(self) -> TlsFiles:
        """The same files as absolute paths (what a batch job on another node must be given)."""
        return replace(self, ca_file=_abs(self.ca_file), cert_file=_abs(self.cert_file),
                       key_file=_abs(self.key_file) if self.key_file else "")  # fmt: skip

    def check(self) -> None:
        """TlsError (one line) unless the files exist, the key is private, and they load as PEM."""
        for name, path in (("tls_ca_file", self.ca_file), ("tls_cert_file", self.cert_file),
                           ("tls_key_file", self.key_file)):  # fmt: skip
            if path and not Path(path).is_file():
                raise TlsError(f"{name}: no such file: {path}")
        key_param = "tls_key_file" if self.key_file else "tls_cert_file (holding the key)"
        mode = stat.S_IMODE(os.stat(self.key).st_mode)
        if mode & 0o077:
            raise TlsError(f"{key_param} {self.key} can be read by other users (mode {mode:04o}): "
                           f"chmod 600 {self.key}")  # fmt: skip
        try:
            ctx = ssl.create_default_context(ssl.Purpose.SERVER_AUTH, cafile=self.ca_file)
        except (OSError, ssl.SSLError) as exc:
            raise TlsError(
                f"tls_ca_file {self.ca_file} is not a PEM CA certificate ({_reason(exc)})"
            ) from None
        try:
            ctx.load_cert_chain(self.cert_file, self.key)
        except (OSError, ssl.SSLError) as exc:
            raise TlsError(f"tls_cert_file {self.cert_file} and tls_key_file {self.key} do not load as a PEM "
                           f"certificate and its key ({_reason(exc)})") from None  # fmt: skip

    def security(self, roles: tuple[str, ...] = ("client",)) -> Any:
        """A ``distributed.security.Security`` presenting this certificate in ``roles``, TLS required."""
        from distributed.security import Security

        kw = {}
        for role in roles:
            kw[f"tls_{role}_cert"] = self.cert_file
            kw[f"tls_{role}_key"] = self.key
        return Security(require_encryption=True, tls_ca_file=self.ca_file, **kw)


def temporary_security() -> Any:
    """A ``Security`` with a new in-memory self-signed certificate for every role (needs
    ``cryptography``): what a cluster whose scheduler runs in this process gives its workers."""
    from distributed.security import Security

    try:
        return Security.temporary()
    except ImportError:
        raise TlsError("temporary TLS credentials need the `cryptography` package (pip install -r "
                       "requirements.txt), or give tls_ca_file, tls_cert_file and tls_key_file") from None  # fmt: skip


def check_address(address: str, files: TlsFiles | None) -> None:
    """TlsError unless ``address`` is tcp:// (without files) or tls:// (with files)."""
    if not address.startswith(SCHEMES):
        raise TlsError(f"scheduler_address must be tls://HOST:PORT (or tcp://HOST:PORT), got {address!r}")
    if address.startswith("tls://") and files is None:
        raise TlsError(f"scheduler_address {address} is TLS: give tls_ca_file, tls_cert_file and tls_key_file "
                       "(the scheduler's CA and a certificate it signed)")  # fmt: skip
    if address.startswith("tcp://") and files is not None:
        raise TlsError(
            f"tls_ca_file/tls_cert_file/tls_key_file need a tls:// scheduler_address, got {address}"
        )


def is_loopback(host: str) -> bool:
    """Whether ``host`` is this machine only: a loopback IP (127.0.0.0/8, ::1) or ``localhost``.

    Other names count as not loopback, unresolved (no DNS query just for a warning)."""
    host = host.strip("[]").rstrip(".").lower()
    if host == "localhost" or host.endswith(".localhost"):
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def plain_tcp_warning(address: str) -> str | None:
    """The one-line warning for a scheduler reached over plain TCP from another host, else None.

    A loopback scheduler (127.0.0.1, localhost) gets none: only this machine reaches it, as the
    embedded LocalCluster (docs/cluster.md says what that leaves open on a shared machine)."""
    if not address.startswith("tcp://"):
        return None
    from distributed.comm.addressing import parse_host_port

    try:
        host, _ = parse_host_port(address[len("tcp://") :], default_port=8786)
    except ValueError:
        host = ""
    if host and is_loopback(host):
        return None
    return (f"dask: the scheduler {address} is plain TCP: anyone who can reach that port can run code as the "
            "user of its workers (Dask runs the functions clients send) and read the genomes and results; "
            "use tls:// with tls_ca_file, tls_cert_file and tls_key_file (docs/cluster.md)")  # fmt: skip


def _abs(path: str) -> str:
    return str(Path(path).expanduser().resolve())


def _reason(exc: BaseException) -> str:
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
