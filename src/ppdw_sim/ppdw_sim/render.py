"""Offscreen pictures of a walk (pybullet TinyRenderer): an animated GIF and a filmstrip PNG."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from ppdw_sim.body import WalkerSpec
from ppdw_sim.config import ExperimentConfig
from ppdw_sim.episode import Episode, EpisodeResult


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
    frames: list[np.ndarray] = []
    every = max(1, int(round(1.0 / (fps * config.physics.timestep_s))))

    def grab(t_s, world, q, dq, tau) -> None:
        com = world.com()
        frames.append(world.render(size[0], size[1], np.array([com[0], com[1], com[2]]), distance_m=2.0))

    result = Episode(spec, config).run(on_frame=grab, frame_every=every, renderable=True)
    if gif:
        Path(gif).parent.mkdir(parents=True, exist_ok=True)
        imageio.mimsave(str(gif), frames, duration=1.0 / fps, loop=0)
    if png and frames:
        Path(png).parent.mkdir(parents=True, exist_ok=True)
        pick = np.linspace(0, len(frames) - 1, min(filmstrip_frames, len(frames))).round().astype(int)
        imageio.imwrite(str(png), np.concatenate([frames[i] for i in pick], axis=1))
    return result
