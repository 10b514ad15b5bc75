"""What an evolution run records to MCAP (the evolve node's `record:=true`), and how the log
survives a crash and a resume.

Layout: one folder per run, `<record_dir>/<name>/`, holding numbered files `<name>_0.mcap`,
`<name>_1.mcap`...: each process (the first run, every resume) writes the next number; nothing is
ever overwritten (files are created exclusively). Every file carries a `ppdw_run` metadata record
(config name, the run's start time from the database, the database path, the marker topic) that
ties the folder to its database: a new run refuses a folder holding another run's files. The
folder is one rosbag2 bag: its `metadata.yaml` (:mod:`ppdw_evolve.mcap.bag`) lists every file and
is rewritten when a process closes its file and when a resume has repaired the folder.

Per generation, after it is committed to the database, on one timeline that starts at the run's
start (wall clock, ns): a replay of the generation's best walker re-simulated with the same code
(`/replay/robot_description`, `/replay/joint_states`, `/replay/tf`: Foxglove's 3D panel shows it
walking), first in the file and in time (its body and first pose at the generation's start, so
nothing refers to the walker's frames before they exist); the best genome so far
(`/evolve/best`, std_msgs/Float64MultiArray) and the generation number (`/evolve/generation`,
std_msgs/Int32: the x value of the per-generation plot, on a topic of its own because
Lichtblick's custom x-axis leaves a series empty when x and y share a topic) at the generation's
start; every episode result (`/evolve/results`, std_msgs/String JSON, one message per genome)
spread evenly over the generation's replay (a burst of hundreds of messages at one instant is
what players flag as a high-frequency topic); and LAST in the file the progress line
(`/evolve/progress`, diagnostic_msgs/DiagnosticStatus, stamped at the generation's start): the
marker of a complete generation. Then the chunk is flushed (and fsynced), so a crash loses at
most the generation being written. Replays follow each other in log time (each starts 1 s after
the previous one ends), so the log time of a message is a replay timeline, not the wall-clock
time it was computed: the demo's 16 generations of 6 s walks make ~109 s of log however long the
run took. Both status topics carry the evolve node's own QoS offer (:data:`STATUS_OFFER`,
latched). With `all_episodes` every genome's walk is replayed (a paper-scale run would be
~75 GB; off by default).

On resume (:class:`RunRecorder` on a folder with files): unfinished files are repaired
(:mod:`ppdw_evolve.mcap.repair`: indexed again, messages after the last marker dropped), the
(seed, generation) pairs present are collected from the markers, and the caller re-records every
generation committed in the database but missing from the log (``on_generation(...,
recovered=True)``: a `recovered: true` value in the progress message, ` recovered=true` in the
best message's label).
"""

from __future__ import annotations

import json
import logging
import re
import time
from collections import Counter
from pathlib import Path

import numpy as np
from ppdw_sim.description.families import decode_for
from ppdw_sim.description.urdf import to_urdf
from ppdw_sim.experiment.config import ExperimentConfig
from ppdw_sim.simulation import Episode

from ppdw_evolve.mcap.bag import write_bag_metadata
from ppdw_evolve.mcap.reader import RecordStream, is_finished, iter_decoded, scan
from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.repair import RUN_METADATA, TORN_METADATA, RepairResult, repair_all
from ppdw_evolve.mcap.schema import QosOffer
from ppdw_evolve.mcap.walk_replay import ReplayMessage, WalkFrame, write_walk_replay

_LOG = logging.getLogger(__name__)

STATUS_TYPE = "diagnostic_msgs/msg/DiagnosticStatus"
ARRAY_TYPE = "std_msgs/msg/Float64MultiArray"
STRING_TYPE = "std_msgs/msg/String"
INT32_TYPE = "std_msgs/msg/Int32"
MARKER_TOPIC = "/evolve/progress"
RUN_TOPICS: dict[str, str] = {
    "/replay/robot_description": STRING_TYPE,
    "/replay/joint_states": "sensor_msgs/msg/JointState",
    "/replay/tf": "tf2_msgs/msg/TFMessage",
    "/evolve/results": STRING_TYPE,
    "/evolve/best": ARRAY_TYPE,
    "/evolve/generation": INT32_TYPE,
    MARKER_TOPIC: STATUS_TYPE,
}
"""Topic -> type of everything a run's log holds (the live view streams the same)."""

STATUS_OFFER = QosOffer(depth=100, durability="transient_local")
"""The evolve node's QoS on ``/evolve/progress`` and ``/evolve/best`` (reliable, latched: a late
subscriber gets the last 100 messages of each), recorded as the log's offer for those topics."""
GENERATIONS_METADATA = "ppdw_generations"
"""Written when a file is closed: ``pairs`` = the file's "seed:generation" list (read on resume
instead of decoding every marker)."""


REPLAY_STEP_S = 0.01
"""The time unit of a replay's frame_every (s): the paper's time step."""


def walk_frames(config: ExperimentConfig, loci: list[float], frame_every: int) -> tuple[str, list[WalkFrame]]:
    """URDF and frames of one re-simulated walk: a frame every `frame_every` x REPLAY_STEP_S of
    simulated time (4: 25 Hz), whatever the config's time step (a finer step gets more steps per frame)."""
    every = max(1, round(frame_every * REPLAY_STEP_S / config.physics.timestep_s))
    spec = decode_for(config, loci)
    names = [j.name for j in spec.movable_joints]
    frames: list[WalkFrame] = []

    def grab(t_s, world, q, dq, tau) -> None:
        frames.append(WalkFrame(t_s, names, q.tolist(), dq.tolist(), tau.tolist(), world.link_frame_poses(),
                                spec.root.name))  # fmt: skip

    Episode(spec, config).run(on_frame=grab, frame_every=every)
    return to_urdf(spec), frames


def run_log_dir(record_dir: str | Path, name: str) -> Path:
    """The folder of one run's log: ``<record_dir>/<name>``."""
    return Path(record_dir) / name


def log_files(folder: Path, name: str) -> list[Path]:
    """The run's numbered files ``<name>_<N>.mcap`` in ``folder``, by number."""
    if not folder.is_dir():
        return []
    pattern = re.compile(rf"^{re.escape(name)}_(\d+)\.mcap$")
    numbered = [(int(m.group(1)), c) for c in folder.iterdir() if (m := pattern.match(c.name))]
    return [c for _, c in sorted(numbered)]


def run_identity(path: Path) -> dict[str, str] | None:
    """The ``ppdw_run`` metadata of a log file (written before its first message), or None."""
    from mcap.records import Message, Metadata

    for record in RecordStream(path):
        if isinstance(record, Metadata) and record.name == RUN_METADATA:
            return dict(record.metadata)
        if isinstance(record, Message):
            break
    return None


def check_log_folder(record_dir: str | Path, name: str, run_started_at: str | None) -> str | None:
    """Why the run's log folder cannot be used, or None. ``run_started_at``: the start time of the
    run being resumed (from its database), None for a new run (which needs an empty folder)."""
    folder = run_log_dir(record_dir, name)
    files = log_files(folder, name)
    if not files:
        return None
    fix = f"move or delete {folder}, or record elsewhere (record_dir:=...)"
    if run_started_at is None:
        return f"{folder} already holds the log of an earlier run ({len(files)} files); {fix}"
    ident = run_identity(files[0])
    if ident is None or ident.get("run_started_at") != run_started_at:
        other = "unknown" if ident is None else ident.get("run_started_at", "unknown")
        return (f"{folder} holds the log of another run (started {other}), not of the run being resumed "
                f"(started {run_started_at}); {fix}")  # fmt: skip
    return None


def logged_generations(files: list[Path]) -> Counter[tuple[int, int]]:
    """How often each (seed, generation) is marked complete in the files (finished files are read
    from their ``ppdw_generations`` record when they have one)."""
    from mcap.reader import make_reader

    found: Counter[tuple[int, int]] = Counter()
    for path in files:
        pairs = None
        if is_finished(path):
            with open(path, "rb") as fh:
                for meta in make_reader(fh).iter_metadata():
                    if meta.name == GENERATIONS_METADATA:
                        pairs = meta.metadata.get("pairs", "")
        if pairs is not None:
            found.update(tuple(int(x) for x in p.split(":")) for p in pairs.split(",") if p)  # type: ignore[misc]
            continue
        for _, msg in iter_decoded(path, [MARKER_TOPIC]):
            values = {kv.key: kv.value for kv in msg.values}
            found[(int(values["seed"]), int(values["generation"]))] += 1
    return found


def generation_messages(record, recovered: bool = False) -> list[ReplayMessage]:
    """The messages of one committed generation (an evolution.GenerationRecord) the log holds and the
    live view streams, serialized, in file order without the walk replay: every result
    (``/evolve/results``), the best so far (``/evolve/best``), the generation number
    (``/evolve/generation``), LAST the progress marker (``/evolve/progress``). ``log_ns`` is 0:
    the caller stamps them."""
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64MultiArray, Int32, MultiArrayDimension, MultiArrayLayout, String

    out = []
    for i, result in enumerate(record.results):
        doc = {"seed": record.seed, "generation": record.generation, "index": i,
               "loci": record.loci[i].tolist(), **result}  # fmt: skip
        out.append(ReplayMessage("/evolve/results", STRING_TYPE,
                                 serialize_message(String(data=json.dumps(doc, sort_keys=True))), 0))  # fmt: skip
    label = (
        f"seed={record.seed} generation={record.best_generation} fitness={record.best_result['fitness']!r}"
    )
    if recovered:
        label += " recovered=true"
    dim = MultiArrayDimension(label=label, size=len(record.best_loci), stride=len(record.best_loci))
    best = Float64MultiArray(layout=MultiArrayLayout(dim=[dim]), data=list(record.best_loci))
    out.append(ReplayMessage("/evolve/best", ARRAY_TYPE, serialize_message(best), 0))
    out.append(
        ReplayMessage(
            "/evolve/generation", INT32_TYPE, serialize_message(Int32(data=int(record.generation))), 0
        )
    )
    fitness = [float(r["fitness"]) for r in record.results]
    status = DiagnosticStatus(name=f"seed {record.seed}", hardware_id="ppdw_evolve",
                              message=f"seed {record.seed} generation {record.generation}"
                              + (" (recovered)" if recovered else ""))  # fmt: skip
    stats = {"seed": record.seed, "generation": record.generation, "best": max(fitness),
             "mean": float(np.mean(fitness)), "worst": min(fitness),
             "best_so_far": float(record.best_result["fitness"])}  # fmt: skip
    status.values = [KeyValue(key=k, value=str(v)) for k, v in stats.items()]
    if recovered:
        status.values.append(KeyValue(key="recovered", value="true"))
    out.append(ReplayMessage(MARKER_TOPIC, STATUS_TYPE, serialize_message(status), 0))
    return out


class RunRecorder:
    """Writes one run's MCAP log into ``<record_dir>/<name>/`` (see the module docstring).

    ``run_started_at`` and ``database`` identify the run (its database's run row). On a folder
    that already holds the run's files: repairs them (``repaired``), reads which generations they
    hold (``logged``) and opens the next numbered file. ValueError if the folder holds another
    run's log. ``fsync`` each generation flush (the database commits with ``synchronous=FULL``)."""

    def __init__(
        self,
        record_dir: Path,
        name: str,
        run_started_at: str = "",
        database: str = "",
        frame_every: int = 4,
        all_episodes: bool = False,
        fsync: bool = True,
    ) -> None:
        self.name = name
        self.folder = run_log_dir(record_dir, name)
        problem = check_log_folder(record_dir, name, run_started_at or None)
        if problem:
            raise ValueError(problem)
        self.folder.mkdir(parents=True, exist_ok=True)
        existing = log_files(self.folder, name)
        self.repaired: list[RepairResult] = repair_all(existing, MARKER_TOPIC)
        if existing:  # every file is finished now: the folder opens as one bag (its metadata.yaml)
            write_bag_metadata(self.folder, existing)
        self.logged = logged_generations(existing)
        end_ns = max((scan(p).end_ns for p in existing), default=0)
        next_index = 0
        if existing:
            m = re.match(rf"^{re.escape(name)}_(\d+)\.mcap$", existing[-1].name)
            next_index = int(m.group(1)) + 1 if m else len(existing)
        self._next_index = next_index
        self._identity = {"config_name": name, "run_started_at": run_started_at, "database": database,
                          "marker_topic": MARKER_TOPIC}  # fmt: skip
        self.recorder: Recorder | None = None  # opened with the first generation: no empty files
        self._closed = False
        self.frame_every = frame_every
        self.all_episodes = all_episodes
        self.fsync = fsync
        self.cursor_ns = max(time.time_ns(), end_ns + 1_000_000_000)  # after what the folder holds
        self._writing: tuple[int, int] | None = None
        self._this_file: list[tuple[int, int]] = []

    def on_generation(self, config: ExperimentConfig, record, recovered: bool = False) -> None:
        """Record one committed generation (an evolution.GenerationRecord); ``recovered``: re-recorded
        from the database on resume. Its progress message comes last, then a flush."""
        if self._closed:
            raise RuntimeError("the run recorder is closed")
        if self.recorder is None:
            self.recorder = Recorder(self.folder / f"{self.name}.mcap", compression="zstd",
                                     start_index=self._next_index, metadata={RUN_METADATA: self._identity})  # fmt: skip
            self.recorder.add_topic(MARKER_TOPIC, STATUS_TYPE, [STATUS_OFFER])
            self.recorder.add_topic("/evolve/best", ARRAY_TYPE, [STATUS_OFFER])
        rec = self.recorder
        fitness = [float(r["fitness"]) for r in record.results]
        order = range(len(fitness)) if self.all_episodes else [int(np.argmax(fitness))]
        # simulated before anything is written: an error here leaves no half generation behind
        replays = [walk_frames(config, record.loci[i].tolist(), self.frame_every) for i in order]
        messages = generation_messages(record, recovered)
        self._writing = (record.seed, record.generation)
        t0 = self.cursor_ns
        for urdf, frames in replays:  # first: the walker's body and pose before anything else
            write_walk_replay(rec, urdf, frames, self.cursor_ns, prefix="/replay")
            self.cursor_ns += int((frames[-1].t_s if frames else 0.0) * 1e9) + 1_000_000_000
        results = [m for m in messages if m.topic == "/evolve/results"]
        gap = max(1, (self.cursor_ns - t0) // (len(results) + 1))  # spread over the replay
        for i, m in enumerate(results):
            rec.write(m.topic, m.type_name, m.cdr, t0 + (i + 1) * gap)
        for m in messages[len(results) :]:  # best, generation, LAST the marker
            rec.write(m.topic, m.type_name, m.cdr, t0)
        rec.flush(fsync=self.fsync)
        self.logged[self._writing] += 1
        self._this_file.append(self._writing)
        self._writing = None

    def paths(self) -> list[Path]:
        """Every file of the run's log (also those of earlier processes)."""
        return log_files(self.folder, self.name)

    def close(self) -> None:
        """Finish the file (summary and index) and write the folder's ``metadata.yaml`` (every file
        of the run: one rosbag2 bag); idempotent. Closed in the middle of a generation (an error
        while writing it), the file is marked torn so the next resume repairs it (and rewrites the
        metadata then)."""
        self._closed = True
        if self.recorder is None:
            return
        recorder, self.recorder = self.recorder, None
        if self._writing is not None:
            recorder.add_metadata(TORN_METADATA, {"seed": str(self._writing[0]),
                                                  "generation": str(self._writing[1])})  # fmt: skip
        else:
            pairs = ",".join(f"{s}:{g}" for s, g in self._this_file)
            recorder.add_metadata(GENERATIONS_METADATA, {"pairs": pairs})
        recorder.close()
        write_bag_metadata(self.folder, self.paths())
