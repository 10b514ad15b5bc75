"""The dask backend on a real cluster started as a user would: `dask scheduler` and `dask worker`
processes (the distributed CLI) on 127.0.0.1, and the installed `evolve` node connecting with
`backend:=dask -p scheduler_address:=tcp://...`. Its database equals the local backend's; a worker
SIGKILLed mid-run loses nothing; an unreachable scheduler and workers running other code are
refused with one clear line before anything is written. Batch-queue job scripts (dask-jobqueue)
are built from the cluster files without SLURM or PBS."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO, executable
from dask_cli import TINY, Cluster, content, error_lines, evolve, local_content, make_certs
from ppdw_evolve.evaluation.jobqueue import ClusterConfigError, job_script, load_cluster_spec, spec_from_dict
from ppdw_evolve.store.results import ResultsStore


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.close()


@pytest.fixture(scope="module")
def local_reference(tmp_path_factory) -> dict:
    """The local backend's databases (3 and 8 generations), one seed at a time: what dask must equal."""
    return {gens: local_content(gens, tmp_path_factory) for gens in (3, 8)}


@pytest.mark.timeout(400)
def test_evolve_on_a_cli_started_cluster_equals_local(cluster, tmp_path, local_reference):
    cluster.add_worker("w0")
    cluster.add_worker("w1")
    cluster.wait_workers(2)
    db = tmp_path / "dask.sqlite"
    proc = evolve(db, "-p", "backend:=dask", "-p", f"scheduler_address:={cluster.address}")
    assert proc.returncode == 0, proc.stderr + proc.stdout
    assert "dask" in proc.stdout and "workers: 1" not in proc.stdout  # its summary
    assert "plain TCP" not in proc.stderr  # a loopback scheduler: no warning (only this machine reaches it)
    assert content(db) == local_reference[3]


@pytest.mark.timeout(400)
def test_a_worker_sigkilled_mid_run_loses_nothing(cluster, tmp_path, local_reference):
    cluster.add_worker("w0")
    doomed = cluster.add_worker("w1", nanny=False)
    cluster.wait_workers(2)
    db = tmp_path / "dask.sqlite"
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", "generations:=8",
           "-p", f"db:={db}", "-p", f"export_dir:={tmp_path / 'best'}", "-p", "backend:=dask",
           "-p", f"scheduler_address:={cluster.address}"]  # fmt: skip
    run = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 180
    committed = 0
    while committed < 2:  # let the run get going: two generations committed, the rest in flight
        assert run.poll() is None and time.monotonic() < deadline, run.communicate()[1][-3000:]
        time.sleep(0.05)
        try:
            with ResultsStore.open_readonly(db) as store:
                committed = len(store.generation_rows())
        except Exception:  # noqa: BLE001 - not created yet
            committed = 0
    os.killpg(doomed.pid, signal.SIGKILL)
    assert doomed.wait(timeout=10) == -signal.SIGKILL
    out, err = run.communicate(timeout=300)
    assert run.returncode == 0, err[-3000:] + out[-2000:]
    with ResultsStore.open_readonly(db) as store:
        assert len(store.generation_rows()) == 16
    assert committed < 16, "the worker must die mid-run"
    assert content(db) == local_reference[8]


@pytest.mark.timeout(120)
def test_an_unreachable_scheduler_is_one_clear_line_and_nothing_written(tmp_path):
    import socket

    with socket.socket() as s:  # a free port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    db = tmp_path / "never.sqlite"
    proc = evolve(db, "-p", "backend:=dask", "-p", f"scheduler_address:=tcp://127.0.0.1:{port}", timeout=90)
    assert proc.returncode == 2, proc.stderr + proc.stdout
    lines = error_lines(proc.stderr)
    assert len(lines) == 1, proc.stderr  # (pybullet prints its banner when imported)
    assert f"cannot reach the scheduler at tcp://127.0.0.1:{port}" in lines[0]
    assert not db.exists() and not (tmp_path / "best").exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.timeout(300)
def test_a_worker_running_other_code_is_refused_with_the_reason(cluster, tmp_path):
    import ppdw_sim

    other = tmp_path / "other_site"
    shutil.copytree(Path(ppdw_sim.__file__).parent, other / "ppdw_sim")
    with open(other / "ppdw_sim" / "episode.py", "a") as fh:
        fh.write("\n# a different simulator\n")
    cluster.add_worker("good")
    cluster.add_worker("stale", pythonpath=str(other))
    cluster.wait_workers(2)
    db = tmp_path / "refused.sqlite"
    proc = evolve(db, "-p", "backend:=dask", "-p", f"scheduler_address:={cluster.address}")
    assert proc.returncode == 2, proc.stderr + proc.stdout
    assert "refused 1 of 2 workers" in proc.stderr and "ppdw_sim sources" in proc.stderr, proc.stderr
    assert not db.exists()


# ------------------------------------------------------------------------- batch-queue clusters
@pytest.mark.parametrize("kind", ["slurm", "pbs"])
def test_job_scripts_are_built_from_the_cluster_files(kind):
    spec = load_cluster_spec(REPO / "configs" / f"cluster_{kind}.yaml")
    script = job_script(spec, "tcp://login1:8786")
    worker = next(ln for ln in script.splitlines() if "distributed.cli.dask_worker" in ln)
    assert worker.startswith("python -m distributed.cli.dask_worker tcp://login1:8786")
    assert f"--nworkers {spec.cores}" in worker and "--nthreads 1" in worker
    assert "source ros_ws/install/setup.bash" in script
    if kind == "slurm":
        for line in (
            "#SBATCH -p compute",
            "#SBATCH --cpus-per-task=32",
            "#SBATCH -t 12:00:00",
            "#SBATCH --mem=60G",
        ):
            assert line in script, script
    else:
        for line in ("#PBS -q compute", "#PBS -l select=1:ncpus=32:mem=60GB", "#PBS -l walltime=12:00:00"):
            assert line in script, script


def test_cluster_jobs_cli_submits_the_script_jobs_times(tmp_path):
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "sbatch").write_text(f'#!/bin/sh\ncp "$1" {tmp_path}/job_$$.sh\necho Submitted batch job $$\n')
    (fake / "sbatch").chmod(0o755)
    cfg = tmp_path / "c.yaml"
    cfg.write_text((REPO / "configs" / "cluster_slurm.yaml").read_text().replace("jobs: 16", "jobs: 3"))
    env = {**os.environ, "PATH": f"{fake}{os.pathsep}{os.environ['PATH']}"}
    cli = [str(executable("ppdw_evolve", "cluster_jobs")), "--cluster", str(cfg), "--scheduler", "tcp://l:1"]
    out = subprocess.run([*cli, "--submit"], capture_output=True, text=True, env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("Submitted batch job") == 3
    jobs = sorted(tmp_path.glob("job_*.sh"))
    assert len(jobs) == 3 and "tcp://l:1" in jobs[0].read_text()
    bad = subprocess.run([*cli[:-1], "127.0.0.1:1"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "--scheduler must be tls://HOST:PORT" in bad.stderr


@pytest.mark.parametrize(
    "change,needle",
    [({"cluster": "sge"}, "cluster must be one of ['slurm', 'pbs']"), ({"cores": 0}, "cores must be an integer >= 1"),
     ({"gpus": 1}, "unknown keys ['gpus']"), ({"walltime": 12}, "walltime must be a string"),
     ({"job_script_prologue": "cd x"}, "job_script_prologue must be a list of strings")],
)  # fmt: skip
def test_bad_cluster_files_are_refused_with_the_key(change, needle):
    good = {"cluster": "slurm", "cores": 4, "memory": "8GB", "walltime": "01:00:00", "queue": "q"}
    with pytest.raises(ClusterConfigError) as err:
        spec_from_dict({**good, **change})
    assert needle in str(err.value)


@pytest.mark.timeout(120)
def test_evolve_refuses_a_bad_cluster_file_before_writing(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("cluster: sge\ncores: 4\nmemory: 8GB\nwalltime: '1:00:00'\nqueue: q\n")
    db = tmp_path / "x.sqlite"
    proc = evolve(db, "-p", "backend:=dask", "-p", f"cluster:={bad}", timeout=90)
    assert proc.returncode == 2 and "cluster must be one of" in proc.stderr, proc.stderr
    proc = evolve(db, "-p", "backend:=local", "-p", f"cluster:={bad}", timeout=90)
    assert proc.returncode == 2 and "need backend:=dask" in proc.stderr, proc.stderr
    assert not db.exists()


FAKE_SBATCH = """#!/bin/sh
# A stand-in for SLURM: runs the job script here, in the background, and prints its job id.
cp "$1" "{log}/job_$$.sh"
setsid sh "{log}/job_$$.sh" > "{log}/job_$$.log" 2>&1 < /dev/null &
echo $! >> "{log}/jobs"
echo "Submitted batch job $!"
"""
FAKE_SCANCEL = """#!/bin/sh
for id in "$@"; do kill -TERM -- "-$id" 2>/dev/null || kill -TERM "$id" 2>/dev/null; done
exit 0
"""


@pytest.mark.timeout(400)
@pytest.mark.parametrize("credentials", ["temporary", "files"])
def test_evolve_with_a_slurm_cluster_file_submits_workers_and_equals_local(
    tmp_path, local_reference, credentials
):
    """`cluster:=FILE` end to end without SLURM: a fake `sbatch` runs each job script on this
    machine, the workers join the scheduler inside the evolve process over TLS (temporary
    credentials, or the tls_* files given), `scancel` stops them."""
    fake = tmp_path / "bin"
    fake.mkdir()
    for name, text in (("sbatch", FAKE_SBATCH), ("scancel", FAKE_SCANCEL)):
        (fake / name).write_text(text.format(log=tmp_path))
        (fake / name).chmod(0o755)
    cfg = tmp_path / "slurm.yaml"
    cfg.write_text(
        "cluster: slurm\ncores: 1\nmemory: 2GB\nwalltime: '00:30:00'\nqueue: test\njobs: 2\n"
        f"interface: lo\npython: {sys.executable}\nshared_temp_directory: {tmp_path / 'shared'}\n"
    )
    env = {**os.environ, "PATH": f"{fake}{os.pathsep}{os.environ['PATH']}"}
    db = tmp_path / "slurm.sqlite"
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", "generations:=3",
           "-p", f"db:={db}", "-p", f"export_dir:={tmp_path / 'best'}", "-p", "backend:=dask",
           "-p", f"cluster:={cfg}"]  # fmt: skip
    certs = make_certs(tmp_path / "tls") if credentials == "files" else None
    if certs:
        cmd += certs.parameters()
    try:
        proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=300, env=env)
        assert proc.returncode == 0, proc.stderr[-3000:] + proc.stdout[-2000:]
        assert content(db) == local_reference[3]
        jobs = (tmp_path / "jobs").read_text().split()
        assert len(jobs) == 2, jobs
        scripts = [p.read_text() for p in tmp_path.glob("job_*.sh")]
        assert len(scripts) == 2 and all("distributed.cli.dask_worker tls://" in s for s in scripts)
        worker = next(ln for ln in scripts[0].splitlines() if "distributed.cli.dask_worker" in ln)
        assert "--protocol tls://" in worker
        if certs:  # the files given
            assert f"--tls-ca-file {certs.ca} --tls-cert {certs.cert} --tls-key {certs.key}" in worker
        else:  # temporary credentials: the workers read their copy from the shared folder
            assert f"--tls-ca-file {tmp_path / 'shared'}/.ppdw-tls-" in worker
            assert "--tls-cert" in worker and "--tls-key" in worker
        shared = tmp_path / "shared"  # temporary copies: removed when evolve ended; files: none made
        assert (list(shared.iterdir()) == []) if not certs else not shared.exists()
    finally:
        for pid in (tmp_path / "jobs").read_text().split() if (tmp_path / "jobs").exists() else []:
            try:
                os.killpg(int(pid), signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
