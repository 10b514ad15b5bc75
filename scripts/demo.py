"""`make demo`: the main job on embedded defaults, end to end.

1. evolve the bottle-kit biped (configs/bottle_ppdw.yaml, converged physics, at the demo's size:
   DEMO_SIZE, 6 s episodes) through the ROS graph (auto-started sim nodes), recording an MCAP
   log, with the Foxglove live view on (ws://127.0.0.1:8765, or a free port if that one is taken);
2. export each seed's best genome with its bridge params file (`export --servo maestro`) and
   print the log's mcap_info;
3. write the report of the run;
4. the gait for the real walker: the committed kit gait (configs/kit_gait/bottle_ppdw.json, from
   `make kit-gait`: the kit config evolved at its own size, far longer than the demo can) with
   its bridge params file and build plan (`expect --out --servo maestro`), and the table of what
   to expect when you build it (nominal, dt/2, the other engine, friction x0.8 / x1.2);
5. stream that gait with its params file to a mock Maestro for a few seconds and print what the
   device received, including how many targets sat at the bridge's limits (0: the gait fits the
   servo's travel).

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
DEMO_SIZE = ["-p", "seeds:=2", "-p", "generations:=6", "-p", "population:=12", "-p", "duration_s:=6.0"]  # fmt: skip  # x3 episodes: robust fitness
KIT_GAIT = REPO / "configs" / "kit_gait" / "bottle_ppdw.json"  # make kit-gait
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
    for d in (results / "demo_best", results / "demo_kit", logs / "demo", reports):  # fmt: skip  # nothing overwrites a log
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
    run([exe("ppdw_evolve", "mcap_info"), str(logs / "demo" / "bottle_ppdw")])  # the run's log folder
    run([exe("ppdw_evolve", "report"), "--db", "results/demo.sqlite", "--out", str(reports)])
    # The gait for the real walker: the committed kit gait, its files, what to expect when you build it.
    print(f"\n== the gait for the real walker: {KIT_GAIT.relative_to(REPO)} (make kit-gait) ==", flush=True)
    kit = subprocess.run([exe("ppdw_evolve", "expect"), "--genome", str(KIT_GAIT), "--out", str(results / "demo_kit"),
                          "--servo", "maestro", "--workers", "2"], cwd=REPO)  # fmt: skip
    if kit.returncode == 2:
        sys.exit("demo: the kit gait could not be checked (see above)")
    top = results / "demo_kit" / KIT_GAIT.name
    params = top.with_name(f"{top.stem}.servo_maestro.yaml")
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
    print(f"best genomes : {', '.join(str(p) for p in best)}  (fitness {fitness}: the demo's short live run)")
    print(f"kit gait     : {top} ({'passes' if kit.returncode == 0 else 'does NOT pass'} the build checks: "
          f"{top.with_name(top.stem + '.expect.md')}; build plan {top.with_name(top.stem + '.plan.png')})")  # fmt: skip
    print(f"bridge params: {params} (center_us / us_per_rad: calibrate, docs/servo.md)")
    print(f"MCAP logs    : {logs / 'demo' / 'bottle_ppdw'} (the run), {servo_log} (the servo)")
    print(f"report       : {reports / 'report.md'}")
    print(f"live view    : was ws://127.0.0.1:{port} during the run; Foxglove layouts: {LAYOUT.relative_to(REPO)}"
          f" (run log and live), {(LAYOUT.parent / 'ppdw_servo_layout.json').relative_to(REPO)} (servo log)")  # fmt: skip


if __name__ == "__main__":
    main()
