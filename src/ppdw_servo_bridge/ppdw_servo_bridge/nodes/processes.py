"""Starting and stopping the package's installed executables as subprocesses (tests, demo, bench).

Children run in their own session (process group) with DDS kept on loopback
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST unless already set); :meth:`Proc.stop` sends SIGINT to the
group, then SIGTERM, then SIGKILL, so nothing is left behind; if this process dies first (even
by kill -9) they get SIGTERM from the kernel (``ppdw_sim.lifeline.die_with_parent``).
"""

from __future__ import annotations

import os
import select
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import IO

from ppdw_sim.lifeline import die_with_parent

PACKAGES = ("ppdw_servo_bridge", "ppdw_sim")


def default_install_dir() -> Path:
    """PPDW_INSTALL, else the install space this package was loaded from, else ros_ws/install."""
    if os.environ.get("PPDW_INSTALL"):
        return Path(os.environ["PPDW_INSTALL"])
    here = Path(__file__).resolve()
    for parent in here.parents:
        if (parent / "ppdw_servo_bridge" / "lib" / "ppdw_servo_bridge").is_dir():
            return parent
    return Path.cwd() / "ros_ws" / "install"


def executable(install_dir: Path, exe: str, pkg: str = "ppdw_servo_bridge") -> Path:
    """Installed script of exe (what ``ros2 run pkg exe`` starts); FileNotFoundError if not built."""
    path = Path(install_dir) / pkg / "lib" / pkg / exe
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: build the workspace first (make build)")
    return path


def child_env(install_dir: Path, extra: dict[str, str] | None = None) -> dict[str, str]:
    """Environment for the children: loopback DDS, unbuffered output, the install space importable."""
    env = dict(os.environ)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env["PYTHONUNBUFFERED"] = "1"
    py = f"python{sys.version_info.major}.{sys.version_info.minor}"
    paths = [str(Path(install_dir) / p / "lib" / py / "site-packages") for p in PACKAGES]
    env["PYTHONPATH"] = os.pathsep.join(paths + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    prefixes = [str(Path(install_dir) / p) for p in PACKAGES]
    env["AMENT_PREFIX_PATH"] = os.pathsep.join(
        prefixes + [p for p in env.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    )
    env.update(extra or {})
    return env


class Proc:
    """A child process in its own process group; output to log_path (or a pipe for stdout)."""

    def __init__(
        self, argv: Sequence[str | Path], env: dict[str, str], log_path: Path, pipe_stdout: bool = False
    ):
        self.argv = [str(a) for a in argv]
        self.log_path = Path(log_path)
        self._log: IO[bytes] = open(self.log_path, "wb")  # noqa: SIM115 - closed in stop()
        self.popen = subprocess.Popen(
            self.argv,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE if pipe_stdout else self._log,
            stderr=self._log,
            start_new_session=True,
            preexec_fn=die_with_parent(),
        )

    @property
    def pid(self) -> int:
        """Process id (also its process group id)."""
        return self.popen.pid

    def alive(self) -> bool:
        """True while the process runs."""
        return self.popen.poll() is None

    def read_line(self, timeout_s: float = 10.0) -> str:
        """The next stdout line (pipe_stdout only); RuntimeError if none within timeout_s."""
        assert self.popen.stdout is not None
        deadline = time.monotonic() + timeout_s
        line = b""
        while not line.endswith(b"\n"):
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self.popen.stdout], [], [], remaining)[0]:
                raise RuntimeError(f"{self.argv[0]} printed no line within {timeout_s} s: {self.output()}")
            chunk = os.read(self.popen.stdout.fileno(), 1)
            if not chunk:
                raise RuntimeError(f"{self.argv[0]} exited: {self.output()}")
            line += chunk
        return line.decode().strip()

    def _signal(self, sig: int) -> None:
        try:
            os.killpg(self.popen.pid, sig)
        except ProcessLookupError:
            pass

    def wait(self, timeout_s: float) -> int | None:
        """Exit code, or None if still running after timeout_s."""
        try:
            return self.popen.wait(timeout_s)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, timeout_s: float = 5.0) -> int:
        """SIGINT the group, then SIGTERM, then SIGKILL; returns the exit code."""
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self.popen.poll() is not None:
                break
            self._signal(sig)
            if self.wait(timeout_s) is not None:
                break
        code = self.popen.wait()
        self._signal(signal.SIGKILL)  # anything the child left in its group
        if self.popen.stdout is not None:
            self.popen.stdout.close()
        self._log.close()
        return code

    def kill(self) -> None:
        """SIGKILL the group at once (a device yanked out, a crash)."""
        self._signal(signal.SIGKILL)
        self.popen.wait()

    def output(self) -> str:
        """Everything the process logged so far."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace") if self.log_path.exists() else ""


def start_mock(
    install_dir: Path,
    workdir: Path,
    protocol: str = "maestro",
    log_csv: Path | None = None,
    link: Path | None = None,
    extra_args: Sequence[str] = (),
    name: str = "mock",
) -> tuple[Proc, str]:
    """Start mock_servo; returns the process and the port path it printed."""
    argv: list[str | Path] = [executable(install_dir, "mock_servo"), "--protocol", protocol, *extra_args]
    if log_csv is not None:
        argv += ["--log-csv", str(log_csv)]
    if link is not None:
        argv += ["--link", str(link)]
    proc = Proc(argv, child_env(install_dir), Path(workdir) / f"{name}.log", pipe_stdout=True)
    try:
        return proc, proc.read_line()
    except RuntimeError:
        proc.stop()
        raise


def ros_args(params_file: Path | None = None, **params: object) -> list[str]:
    """``--ros-args [--params-file f] -p k:=v ...`` (lists and bools written as YAML)."""
    out = ["--ros-args"]
    if params_file is not None:
        out += ["--params-file", str(params_file)]
    for key, value in params.items():
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, list | tuple):
            text = "[" + ", ".join(f'"{v}"' if isinstance(v, str) else str(v) for v in value) + "]"
        else:
            text = str(value)
        out += ["-p", f"{key}:={text}"]
    return out
