"""``ros2 run ppdw_evolve cluster_jobs --cluster FILE --scheduler tls://HOST:PORT --tls-ca-file CA
--tls-cert CERT --tls-key KEY [--submit]``: the batch job script of Dask workers (SLURM or PBS,
through dask-jobqueue) that join a running ``dask scheduler`` over TLS with the given certificate
files (those the scheduler was started with, or others its CA signed: on a filesystem the compute
nodes see); with ``--submit``, submits it ``jobs`` times (``sbatch`` / ``qsub``). A plain tcp://
scheduler on another host gets a warning saying what it exposes. No ROS needed.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from collections.abc import Sequence

from ppdw_evolve.evaluation.jobqueue import ClusterConfigError, job_script, load_cluster_spec, submit_command
from ppdw_evolve.evaluation.tls import TlsError, TlsFiles, check_address, plain_tcp_warning

FLAGS = {"scheduler_address": "--scheduler", "tls_ca_file": "--tls-ca-file", "tls_cert_file": "--tls-cert",
         "tls_key_file": "--tls-key"}  # fmt: skip
"""The evolve parameter names in the shared messages, and this CLI's flags for them."""


def _flags(message: str) -> str:
    """A message of :mod:`ppdw_evolve.evaluation.tls` with this CLI's flag names."""
    for name, flag in FLAGS.items():
        message = message.replace(name, flag)
    return message


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point; exit status 0 ok, 2 bad cluster file or arguments, 1 a submission failed."""
    parser = argparse.ArgumentParser(prog="cluster_jobs", description=__doc__.splitlines()[0])
    parser.add_argument("--cluster", required=True, help="cluster file (configs/cluster_slurm.yaml, ...)")
    parser.add_argument(
        "--scheduler", required=True, help="the scheduler's address, tls://HOST:PORT (or tcp://)"
    )
    parser.add_argument("--tls-ca-file", default="", help="tls://: the CA certificate (PEM)")
    parser.add_argument(
        "--tls-cert", default="", help="tls://: the workers' certificate, signed by the CA (PEM)"
    )
    parser.add_argument(
        "--tls-key", default="", help="tls://: its private key (PEM, mode 0600); default: in --tls-cert"
    )
    parser.add_argument("--submit", action="store_true", help="submit the script `jobs` times")
    args = parser.parse_args(argv)
    try:
        files = TlsFiles.from_parameters(args.tls_ca_file, args.tls_cert, args.tls_key)
        check_address(args.scheduler, files)
        if files is not None:
            files.check()
            files = files.absolute()  # the job runs elsewhere, maybe in another directory
        spec = load_cluster_spec(args.cluster)
    except (TlsError, ClusterConfigError) as exc:
        print(f"cluster_jobs: {_flags(str(exc))}", file=sys.stderr)
        return 2
    warning = plain_tcp_warning(args.scheduler)
    if warning:
        print(f"cluster_jobs: {_flags(warning)}", file=sys.stderr)
    script = job_script(spec, args.scheduler, None if files is None else files.security(("worker",)))
    if not args.submit:
        print(script)
        return 0
    with tempfile.NamedTemporaryFile("w", suffix=".sh", prefix="ppdw-worker-", delete=False) as fh:
        fh.write(script)
    command = submit_command(spec)
    for i in range(spec.jobs):
        try:
            out = subprocess.run([command, fh.name], capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired) as exc:
            print(f"cluster_jobs: {command} failed on job {i + 1}/{spec.jobs}: {exc}", file=sys.stderr)
            return 1
        if out.returncode != 0:
            print(f"cluster_jobs: {command} job {i + 1}/{spec.jobs} exited {out.returncode}: "
                  f"{out.stderr.strip()}", file=sys.stderr)  # fmt: skip
            return 1
        print(out.stdout.strip())
    print(f"cluster_jobs: submitted {spec.jobs} jobs of {spec.cores} workers ({fh.name})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
