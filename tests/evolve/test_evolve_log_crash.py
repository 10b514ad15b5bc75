"""The evolve node's MCAP log survives kill -9 and resume: every committed generation is in the
run's log exactly once, equal to an uninterrupted run's, and every file ends up indexed.

The installed ``evolve`` executable is killed at chosen points by the test hook in ``kill_hook/``
(a ``sitecustomize`` that patches the store's commit and the recorder's write when
``PPDW_TEST_KILL`` is set): mid-generation, right after a commit, during a replay write, right
after a marker (before its flush), and during the recovery itself.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from bag_check import read_bag, statistics_counts
from conftest import REPO, executable
from mcap.records import Channel, Message, Metadata
from ppdw_evolve.mcap.reader import RecordStream, iter_raw_messages, part_paths, scan
from ppdw_evolve.mcap.run_recorder import log_files
from ppdw_evolve.store.results import ResultsStore
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

HOOK = Path(__file__).resolve().parent / "kill_hook"
TINY = ["-p", "config:=configs/demo.yaml", "-p", "seeds:=2", "-p", "generations:=3", "-p", "population:=6",
        "-p", "duration_s:=1.5", "-p", "backend:=local", "-p", "workers:=1", "-p", "record:=true"]  # fmt: skip
ALL = [(s, g) for s in (0, 1) for g in (0, 1, 2)]
ROUND_ROBIN = [(s, g) for g in (0, 1, 2) for s in (0, 1)]
"""The order generations complete in with both seeds in flight (the default) on one in-process worker."""


def evolve(
    tmp: Path, *extra: str, kill: str | None = None, db: str = "run.sqlite"
) -> subprocess.CompletedProcess:
    """Run the installed evolve node on the tiny config (local backend), recording into tmp/logs."""
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", f"db:={tmp / db}",
           "-p", f"export_dir:={tmp / 'best'}", "-p", f"record_dir:={tmp / 'logs'}", *extra]  # fmt: skip
    env = dict(os.environ)
    env.pop("PPDW_TEST_KILL", None)
    if kill:
        env["PPDW_TEST_KILL"] = kill
        env["PYTHONPATH"] = os.pathsep.join([str(HOOK), env.get("PYTHONPATH", "")])
    return subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=120)


def committed(db: Path) -> list[tuple[int, int]]:
    with ResultsStore.open_readonly(db) as store:
        return [(r["seed"], r["generation"]) for r in store.generation_rows()]


def generations_in_log(folder: Path, orphans: list | None = None) -> list[dict]:
    """Per complete generation, in file order: its marker values and the messages before it;
    ``orphans`` gets the messages after a file's last marker (a half-written generation)."""
    out: list[dict] = []
    for path in part_paths(folder):
        channels: dict[int, str] = {}
        pending: list[tuple[str, bytes]] = []
        for record in RecordStream(path):
            if isinstance(record, Channel):
                channels[record.id] = record.topic
            elif isinstance(record, Message):
                topic = channels[record.channel_id]
                if topic != "/evolve/progress":
                    pending.append((topic, bytes(record.data)))
                    continue
                from diagnostic_msgs.msg import DiagnosticStatus

                status = deserialize_message(record.data, DiagnosticStatus)
                values = {kv.key: kv.value for kv in status.values}
                out.append({"key": (int(values["seed"]), int(values["generation"])), "values": values,
                            "messages": pending, "file": path.name})  # fmt: skip
                pending = []
        if orphans is not None:
            orphans.extend((path.name, topic) for topic, _ in pending)
    return out


def comparable(gen: dict) -> dict:
    """What must equal between a live and a recovered generation: results, best, replayed joints."""
    from std_msgs.msg import Float64MultiArray, String

    results = [
        json.loads(deserialize_message(d, String).data) for t, d in gen["messages"] if t == "/evolve/results"
    ]
    (best,) = [deserialize_message(d, Float64MultiArray) for t, d in gen["messages"] if t == "/evolve/best"]
    joints = [list(deserialize_message(d, JointState).position) for t, d in gen["messages"]
              if t == "/replay/joint_states"]  # fmt: skip
    stats = {k: v for k, v in gen["values"].items() if k != "recovered"}
    label = best.layout.dim[0].label.replace(" recovered=true", "")
    return {"results": results, "best": (label, list(best.data)), "joints": joints, "stats": stats}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict:
    """The uninterrupted recorded run."""
    tmp = tmp_path_factory.mktemp("ref")
    proc = evolve(tmp, "-p", "concurrent_seeds:=1")
    assert proc.returncode == 0, proc.stderr + proc.stdout
    with ResultsStore.open_readonly(tmp / "run.sqlite") as store:
        content = store.content()
    gens = generations_in_log(tmp / "logs" / "demo")
    assert [g["key"] for g in gens] == ALL
    return {"content": content, "gens": {g["key"]: comparable(g) for g in gens}, "tmp": tmp}


@pytest.mark.timeout(400)
@pytest.mark.parametrize("concurrent", [1, 0], ids=["one seed at a time", "both seeds in flight"])
def test_kill_9_at_five_points_then_resume_logs_each_generation_once(tmp_path, reference, concurrent):
    """Generations complete in ``order`` (G1..G6): one seed after the other, or interleaved."""
    db, folder = tmp_path / "run.sqlite", tmp_path / "logs" / "demo"
    order = ALL if concurrent == 1 else ROUND_ROBIN
    mode = ("-p", f"concurrent_seeds:={concurrent}")
    # 1. mid-generation: killed before the 3rd commit; G1-G2 committed and logged.
    p = evolve(tmp_path, *mode, kill="commit:3")
    assert p.returncode == -signal.SIGKILL, p.stderr
    assert committed(db) == sorted(order[:2])
    # 2. right after a commit: G3 logged, then G4 committed and killed before any of it is logged.
    p = evolve(tmp_path, *mode, "-p", "resume:=true", kill="log:1")
    assert p.returncode == -signal.SIGKILL, p.stderr
    assert committed(db) == sorted(order[:4])
    assert "repaired" in p.stderr and "demo_0.mcap" in p.stderr  # the crashed file made complete
    decoded, _, listed = read_bag(folder)  # the resume wrote metadata.yaml once it had repaired
    assert listed == ["demo_0.mcap"] and decoded == statistics_counts([folder / "demo_0.mcap"])
    # 3. during a replay write: G4 recovered, G5 committed, half its replay flushed, killed.
    p = evolve(tmp_path, *mode, "-p", "resume:=true", kill="replay:1:5")
    assert p.returncode == -signal.SIGKILL, p.stderr
    assert committed(db) == sorted(order[:5])
    assert "recovered" in p.stderr and "{}:{}".format(*order[3]) in p.stderr
    # 4. during recovery: G5's half generation dropped by the repair, G5 re-recorded and killed
    #    right after its marker, before the flush (so it is lost again).
    p = evolve(tmp_path, *mode, "-p", "resume:=true", kill="marker:1")
    assert p.returncode == -signal.SIGKILL, p.stderr
    assert "dropped after the last complete generation" in p.stderr
    # 5. the last resume finishes the run.
    p = evolve(tmp_path, *mode, "-p", "resume:=true")
    assert p.returncode == 0, p.stderr + p.stdout

    with ResultsStore.open_readonly(db) as store:
        got = store.content()
    for table in ("individual", "generation", "ga_state"):
        assert got[table] == reference["content"][table], table
    files = log_files(folder, "demo")
    assert [f.name for f in files] == [f"demo_{i}.mcap" for i in range(5)]
    assert all(scan(f).indexed for f in files), [scan(f).error for f in files]
    orphans: list = []
    gens = generations_in_log(folder, orphans)
    assert not orphans, orphans[:5]  # no half generation left anywhere
    assert Counter(g["key"] for g in gens) == Counter(ALL)  # each committed generation exactly once
    assert [g["key"] for g in gens] == order  # in the order they completed
    recovered = [g["key"] for g in gens if g["values"].get("recovered") == "true"]
    assert recovered == order[3:5]
    for g in gens:
        assert comparable(g) == reference["gens"][g["key"]], g["key"]
    # the repair of file 2 recorded what it dropped (the half-written G5)
    meta = [
        r for r in RecordStream(folder / "demo_2.mcap") if isinstance(r, Metadata) and r.name == "ppdw_repair"
    ]
    assert meta and int(meta[0].metadata["messages_dropped"]) > 0
    # the log reads as one, through the index, in log-time order
    times = [m.log_time_ns for m in iter_raw_messages(folder)]
    assert times == sorted(times)
    info = subprocess.run([str(executable("ppdw_evolve", "mcap_info")), str(folder)], capture_output=True,
                          text=True, timeout=60)  # fmt: skip
    assert info.returncode == 0, info.stderr
    assert "Topic: /evolve/progress | Type: diagnostic_msgs/msg/DiagnosticStatus | Count: 6" in info.stdout
    assert "Index:             complete" in info.stdout
    decoded, count, listed = read_bag(folder)  # one rosbag2 bag for an independent reader
    assert listed == [f.name for f in files]
    assert decoded == statistics_counts(files) and count == sum(decoded.values())
    assert decoded["/evolve/progress"] == 6


@pytest.mark.timeout(200)
def test_a_crashed_then_resumed_folder_opens_as_one_bag(tmp_path, reference):
    """kill -9, then resume: two files, one ``metadata.yaml`` listing both; every message decodes
    with rosbags' Jazzy typestore and the counts are the files' MCAP statistics."""
    folder = tmp_path / "logs" / "demo"
    p = evolve(tmp_path, kill="commit:3")
    assert p.returncode == -signal.SIGKILL, p.stderr
    assert not (folder / "metadata.yaml").exists()  # killed before it closed its file
    with pytest.raises(FileNotFoundError):
        read_bag(folder)
    p = evolve(tmp_path, "-p", "resume:=true")
    assert p.returncode == 0, p.stderr + p.stdout
    files = log_files(folder, "demo")
    assert [f.name for f in files] == ["demo_0.mcap", "demo_1.mcap"]
    decoded, count, listed = read_bag(folder)
    assert listed == ["demo_0.mcap", "demo_1.mcap"]
    assert decoded == statistics_counts(files) and count == sum(decoded.values())
    assert decoded["/evolve/progress"] == 6 and decoded["/evolve/results"] == 6 * 6
    ref = reference["tmp"] / "logs" / "demo"
    ref_decoded, _, ref_listed = read_bag(ref)  # the uninterrupted run's folder is a bag too
    assert ref_listed == ["demo_0.mcap"] and ref_decoded == decoded
    assert not list(folder.glob(".*.tmp"))


@pytest.mark.timeout(120)
def test_a_log_folder_of_another_run_is_refused_before_anything_is_written(tmp_path, reference):
    folder = tmp_path / "logs" / "demo"
    folder.mkdir(parents=True)
    shutil.copy(reference["tmp"] / "logs" / "demo" / "demo_0.mcap", folder / "demo_0.mcap")
    before = (folder / "demo_0.mcap").read_bytes()
    new = evolve(tmp_path)  # a new run: the folder must be empty
    assert new.returncode == 2, new.stderr
    assert f"{folder} already holds the log of an earlier run" in new.stderr
    assert not (tmp_path / "run.sqlite").exists()  # refused before the database was created
    shutil.copy(reference["tmp"] / "run.sqlite", tmp_path / "other.sqlite")
    # resuming a different database (its own run start) with this folder: refused too
    _make_other_run(tmp_path / "other.sqlite")
    other = evolve(tmp_path, "-p", "resume:=true", db="other.sqlite")
    assert other.returncode == 2, other.stderr
    assert "holds the log of another run" in other.stderr
    assert sorted(p.name for p in folder.iterdir()) == ["demo_0.mcap"]
    assert (folder / "demo_0.mcap").read_bytes() == before


@pytest.mark.timeout(200)
def test_an_export_folder_of_another_run_is_refused_and_a_resume_exports_into_its_own(tmp_path, reference):
    """The reference run's export folder (as `make demo`'s would be) is another run's for a new
    database: refused in one line before anything is written. A killed run resumed, and a
    finished run resumed again, export into their own folder."""
    best = tmp_path / "best"
    shutil.copytree(reference["tmp"] / "best", best)
    before = {p.name: p.read_bytes() for p in best.iterdir()}
    assert sorted(before) == ["best_seed0.json", "best_seed1.json", "ppdw_export.json"]
    new = evolve(tmp_path)
    assert new.returncode == 2, new.stderr
    (line,) = [ln for ln in new.stderr.splitlines() if "export:" in ln]
    assert (f"export: {best} holds the export of another run (demo, started " in line
            and f"database {reference['tmp'] / 'run.sqlite'}); export elsewhere (export_dir:=DIR) "
                f"or delete {best}" in line), line  # fmt: skip
    assert not (tmp_path / "run.sqlite").exists() and not (tmp_path / "logs").exists()
    assert {p.name: p.read_bytes() for p in best.iterdir()} == before
    shutil.rmtree(best)
    p = evolve(tmp_path, kill="commit:3")
    assert p.returncode == -signal.SIGKILL, p.stderr
    assert not best.exists()  # a run exports when it ends
    p = evolve(tmp_path, "-p", "resume:=true")
    assert p.returncode == 0, p.stderr + p.stdout
    marker = json.loads((best / "ppdw_export.json").read_text())
    assert marker["database"] == str(tmp_path / "run.sqlite")
    genomes = {n: (best / n).read_bytes() for n in ("best_seed0.json", "best_seed1.json")}
    for name, data in genomes.items():  # the same walkers as the uninterrupted run's
        assert data == (reference["tmp"] / "best" / name).read_bytes()
    (best / "best_seed0.plan.png").write_bytes(b"plan")  # e.g. export drew its plan meanwhile
    p = evolve(tmp_path, "-p", "resume:=true")  # nothing left to evolve: exports again, same run
    assert p.returncode == 0, p.stderr + p.stdout
    assert {n: (best / n).read_bytes() for n in genomes} == genomes
    assert (best / "best_seed0.plan.png").read_bytes() == b"plan"  # same genome: its plan stays
    again = json.loads((best / "ppdw_export.json").read_text())
    assert {k: again[k] for k in ("run_started_at", "config_sha256")} == {
        k: marker[k] for k in ("run_started_at", "config_sha256")}  # fmt: skip


def _make_other_run(db: Path) -> None:
    """Give a copied database another run start time (as if it were another run)."""
    import sqlite3

    with sqlite3.connect(db) as conn:
        conn.execute("UPDATE run SET started_at = '2000-01-01T00:00:00.000+00:00'")


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q"]))
