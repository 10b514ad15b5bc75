"""Offscreen pictures of a walk: an animated GIF and a filmstrip PNG, in any engine.

The walk is simulated in its configured engine; its poses (root link frame and joint angles per
frame) are drawn by the first registered engine that draws pictures (pybullet's TinyRenderer), so
every engine's walks look alike on screen.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.engines import picture_engine
from ppdw_sim.engines.base import Pose
from ppdw_sim.episode.outcome import EpisodeResult
from ppdw_sim.experiment.config import ExperimentConfig, PhysicsConfig
from ppdw_sim.simulation import Episode


def render_walk(
    spec: WalkerSpec,
    config: ExperimentConfig,
    gif: str | Path | None = None,
    png: str | Path | None = None,
    fps: float = 10.0,
    size: tuple[int, int] = (320, 240),
    filmstrip_frames: int = 6,
) -> EpisodeResult:
    """Simulate with a camera following the COG; write the GIF and/or filmstrip PNG."""
    every = max(1, int(round(1.0 / (fps * config.physics.timestep_s))))
    poses: list[tuple[np.ndarray, Pose, dict[str, float]]] = []
    names = [j.name for j in spec.movable_joints]

    def keep(t_s, world, q, dq, tau) -> None:
        root = world.link_frame_poses()[spec.root.name]
        poses.append((world.com(), root, dict(zip(names, q.tolist(), strict=True))))

    result = Episode(spec, config).run(on_frame=keep, frame_every=every)
    frames = replay_frames(spec, config.physics, poses, size)
    if gif:
        Path(gif).parent.mkdir(parents=True, exist_ok=True)
        imageio.mimsave(str(gif), frames, duration=1.0 / fps, loop=0)
    if png and frames:
        Path(png).parent.mkdir(parents=True, exist_ok=True)
        pick = np.linspace(0, len(frames) - 1, min(filmstrip_frames, len(frames))).round().astype(int)
        imageio.imwrite(str(png), np.concatenate([frames[i] for i in pick], axis=1))
    return result


def replay_frames(
    spec: WalkerSpec,
    physics: PhysicsConfig,
    poses: list[tuple[np.ndarray, Pose, dict[str, float]]],
    size: tuple[int, int] = (320, 240),
) -> list[np.ndarray]:
    """RGB images of given poses (camera target = COG (m), root link frame pose, joint angles rad)."""
    return picture_engine().render_poses(spec, physics, poses, size)
