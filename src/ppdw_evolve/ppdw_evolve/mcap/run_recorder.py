"""What an evolution run records to MCAP (the evolve node's `record:=true`).

Per generation, on one timeline that starts at the run's start (wall clock, ns): the progress line
(`/evolve/progress`, diagnostic_msgs/DiagnosticStatus), the best genome so far (`/evolve/best`,
std_msgs/Float64MultiArray), every episode result (`/evolve/results`, std_msgs/String JSON, one
message per genome), then a replay of the generation's best walker re-simulated with the same code:
`/replay/robot_description`, `/replay/joint_states`, `/replay/tf` (Foxglove's 3D panel shows it
walking). Replays follow each other in log time (each starts after the previous one ends), so the
log time of a message is a replay timeline, not the wall-clock time it was computed. With
`all_episodes` every genome's walk is replayed (a paper-scale run would be ~75 GB; off by default).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
from ppdw_sim.config import ExperimentConfig
from ppdw_sim.episode import Episode
from ppdw_sim.families import decode
from ppdw_sim.urdf import to_urdf

from ppdw_evolve.mcap.recorder import Recorder
from ppdw_evolve.mcap.walk_replay import WalkFrame, write_walk_replay

STATUS_TYPE = "diagnostic_msgs/msg/DiagnosticStatus"
ARRAY_TYPE = "std_msgs/msg/Float64MultiArray"
STRING_TYPE = "std_msgs/msg/String"


def walk_frames(config: ExperimentConfig, loci: list[float], frame_every: int) -> tuple[str, list[WalkFrame]]:
    """URDF and frames (every `frame_every` steps) of one re-simulated walk."""
    spec = decode(config.body, loci, config.total_mass_kg)
    names = [j.name for j in spec.movable_joints]
    frames: list[WalkFrame] = []

    def grab(t_s, world, q, dq, tau) -> None:
        frames.append(WalkFrame(t_s, names, q.tolist(), dq.tolist(), tau.tolist(), world.link_frame_poses(),
                                spec.root.name))  # fmt: skip

    Episode(spec, config).run(on_frame=grab, frame_every=frame_every)
    return to_urdf(spec), frames


class RunRecorder:
    """Writes one run's MCAP log under record_dir (see the module docstring)."""

    def __init__(self, record_dir: Path, name: str, frame_every: int = 4, all_episodes: bool = False) -> None:
        self.recorder = Recorder(Path(record_dir) / f"{name}.mcap", compression="zstd")
        self.frame_every = frame_every
        self.all_episodes = all_episodes
        self.cursor_ns = time.time_ns()

    def _write(self, topic: str, type_name: str, msg) -> None:
        from rclpy.serialization import serialize_message

        self.recorder.write(topic, type_name, serialize_message(msg), self.cursor_ns)

    def on_generation(self, config: ExperimentConfig, record) -> None:
        """Record one committed generation (an evolution.GenerationRecord)."""
        from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
        from std_msgs.msg import Float64MultiArray, MultiArrayDimension, MultiArrayLayout, String

        fitness = [float(r["fitness"]) for r in record.results]
        status = DiagnosticStatus(name=f"seed {record.seed}", hardware_id="ppdw_evolve",
                                  message=f"seed {record.seed} generation {record.generation}")  # fmt: skip
        stats = {"seed": record.seed, "generation": record.generation, "best": max(fitness),
                 "mean": float(np.mean(fitness)), "worst": min(fitness),
                 "best_so_far": float(record.best_result["fitness"])}  # fmt: skip
        status.values = [KeyValue(key=k, value=str(v)) for k, v in stats.items()]
        self._write("/evolve/progress", STATUS_TYPE, status)
        label = f"seed={record.seed} generation={record.best_generation} fitness={record.best_result['fitness']!r}"
        dim = MultiArrayDimension(label=label, size=len(record.best_loci), stride=len(record.best_loci))
        self._write("/evolve/best", ARRAY_TYPE, Float64MultiArray(layout=MultiArrayLayout(dim=[dim]),
                                                                 data=list(record.best_loci)))  # fmt: skip
        for i, result in enumerate(record.results):
            doc = {"seed": record.seed, "generation": record.generation, "index": i,
                   "loci": record.loci[i].tolist(), **result}  # fmt: skip
            self._write("/evolve/results", STRING_TYPE, String(data=json.dumps(doc)))
        order = range(len(fitness)) if self.all_episodes else [int(np.argmax(fitness))]
        for i in order:
            urdf, frames = walk_frames(config, record.loci[i].tolist(), self.frame_every)
            write_walk_replay(self.recorder, urdf, frames, self.cursor_ns + 1_000_000, prefix="/replay")
            self.cursor_ns += int((frames[-1].t_s if frames else 0.0) * 1e9) + 1_000_000_000

    def paths(self) -> list[Path]:
        """Files written so far."""
        return list(self.recorder.paths)

    def close(self) -> None:
        """Finish the file (summary and index)."""
        self.recorder.close()
