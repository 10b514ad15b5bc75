"""`make demo`: the main job on embedded defaults, end to end.

1. evolve the bottle-kit biped (configs/bottle_ppdw.yaml at the demo's size: 2 seeds x 12
   generations x 24 genomes, 6 s episodes) through the ROS graph (auto-started sim nodes),
   recording an MCAP log, with the Foxglove live view on (ws://127.0.0.1:8765, or a free port
   if that one is taken);
2. export each seed's best genome with its bridge params file (`export --servo maestro`) and
   print the log's mcap_info;
3. write the report of the run;
4. stream the best gait with its params file to a mock Maestro for a few seconds and print what
   the device received, including how many targets sat at the bridge's limits (0: the evolved
   gait fits the servo's travel).

Every step runs the installed executables (what `ros2 run` starts). The demo starts afresh: it
deletes its own old outputs first (results/demo.sqlite, results/demo_best, logs/demo,
reports/demo), since `evolve` and `record` never overwrite a log (they refuse instead). Every step
gets SIGTERM if the demo dies (even by kill -9), so none outlives it.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from ppdw_sim.lifeline import die_with_parent

REPO = Path(__file__).resolve().parents[1]
DEMO_CONFIG = "configs/bottle_ppdw.yaml"
DEMO_SIZE = ["-p", "seeds:=2", "-p", "generations:=8", "-p", "population:=16", "-p", "duration_s:=6.0"]  # x3 episodes: robust fitness
INSTALL = REPO / "ros_ws" / "install"


def exe(pkg: str, name: str) -> str:
    """Installed executable path."""
    return str(INSTALL / pkg / "lib" / pkg / name)


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    """Run a step, echoing it; stop the demo on failure."""
    print("\n$ " + " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, cwd=REPO, preexec_fn=die_with_parent(), **kw)
    if proc.returncode != 0:
        sys.exit(f"demo: step failed with exit code {proc.returncode}: {' '.join(cmd)}")
    return proc


LIVE_PORT = 8765  # Foxglove's default WebSocket port
LAYOUT = REPO / "docs" / "foxglove" / "ppdw_run_layout.json"


def live_port() -> int:
    """8765 if nothing listens there, else a free port the OS picks (two demos on one machine)."""
    for port in (LIVE_PORT, 0):
        with socket.socket() as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
            return s.getsockname()[1]
    raise RuntimeError("no free TCP port on 127.0.0.1")


def main() -> None:
    if os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE") != "LOCALHOST":
        sys.exit("demo: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST must be set (run it with `make demo`)")
    results, logs, reports = REPO / "results", REPO / "logs", REPO / "reports" / "demo"
    for old in [results / "demo.sqlite", results / "demo.sqlite-wal", results / "demo.sqlite-shm"]:
        old.unlink(missing_ok=True)
    for d in (results / "demo_best", logs / "demo", reports):  # explicitly: nothing overwrites a log
        shutil.rmtree(d, ignore_errors=True)
    port = live_port()
    print(f"\nlive view: ws://127.0.0.1:{port} while the evolution runs (Foxglove: Open connection > "
          f"Foxglove WebSocket; layout: {LAYOUT.relative_to(REPO)})", flush=True)  # fmt: skip
    run([exe("ppdw_evolve", "evolve"), "--ros-args", "-p", f"config:={DEMO_CONFIG}", "-p", "backend:=ros",
         *DEMO_SIZE, "-p", "db:=results/demo.sqlite", "-p", "export_dir:=results/demo_best",
         "-p", "record:=true", "-p", "record_dir:=logs/demo", "-p", f"live_port:={port}"])  # fmt: skip
    run([exe("ppdw_evolve", "export"), "--db", "results/demo.sqlite", "--out", "results/demo_best",
         "--servo", "maestro"])  # fmt: skip
    best = sorted((results / "demo_best").glob("best_seed*.json"))
    fitness = {p.name: json.loads(p.read_text())["fitness"] for p in best}
    top = max(best, key=lambda p: fitness[p.name])
    params = top.with_name(f"{top.stem}.servo_maestro.yaml")
    run([exe("ppdw_evolve", "mcap_info"), str(logs / "demo" / "bottle_ppdw")])  # the run's log folder
    run([exe("ppdw_evolve", "report"), "--db", "results/demo.sqlite", "--out", str(reports)])
    # The servo side: record joint_commands and joint_states while the best gait streams.
    servo_log = logs / "demo" / "servo.mcap"
    recorder = subprocess.Popen(
        [exe("ppdw_evolve", "record"), "--ros-args", "-p", f"output:={servo_log}",
         "-p", "topics:=['/joint_commands', '/joint_states']"],
        cwd=REPO, preexec_fn=die_with_parent(),
    )  # fmt: skip
    try:
        time.sleep(2.0)
        run([sys.executable, "-m", "ppdw_servo_bridge.demo_stream", str(top), "--seconds", "4",
             "--params-file", str(params)])  # fmt: skip
    finally:
        recorder.send_signal(signal.SIGINT)
        try:
            recorder.wait(15)
        except subprocess.TimeoutExpired:
            recorder.kill()
    run([exe("ppdw_evolve", "mcap_info"), str(servo_log)])
    print("\n== demo outputs ==")
    print(f"database     : {results / 'demo.sqlite'}")
    print(f"best genomes : {', '.join(str(p) for p in best)}  (fitness {fitness})")
    print(f"bridge params: {params} (center_us / us_per_rad: calibrate, docs/servo.md)")
    print(f"MCAP logs    : {logs / 'demo' / 'bottle_ppdw'} (the run), {servo_log} (the servo)")
    print(f"report       : {reports / 'report.md'}")
    print(f"live view    : was ws://127.0.0.1:{port} during the run; Foxglove layouts: {LAYOUT.relative_to(REPO)}"
          f" (run log and live), {(LAYOUT.parent / 'ppdw_servo_layout.json').relative_to(REPO)} (servo log)")  # fmt: skip


if __name__ == "__main__":
    main()
