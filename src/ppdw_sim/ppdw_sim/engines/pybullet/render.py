"""Offscreen pictures in pybullet's TinyRenderer: a world of the walker posed frame by frame.

Used for every engine's walks (ppdw_sim.render): the poses (root link frame and joint angles) are
those the episode's engine computed; the world here only draws them (no dynamics).
"""

from __future__ import annotations

import numpy as np
import pybullet as pb

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.engines.base import Pose
from ppdw_sim.engines.pybullet.world import World
from ppdw_sim.experiment.config import PhysicsConfig

CAMERA_DISTANCE_M = 2.0


def camera_image(world: World, width: int, height: int, target: np.ndarray, distance_m: float) -> np.ndarray:
    """An RGB image (height, width, 3) from the offscreen TinyRenderer, looking at target (m)."""
    c = world.client
    view = pb.computeViewMatrixFromYawPitchRoll(
        target.tolist(), distance_m, 50.0, -20.0, 0.0, 2, physicsClientId=c
    )
    proj = pb.computeProjectionMatrixFOV(45.0, width / height, 0.05, 50.0, physicsClientId=c)
    img = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER, physicsClientId=c)
    return np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3]


def render_poses(
    spec: WalkerSpec,
    physics: PhysicsConfig,
    poses: list[tuple[np.ndarray, Pose, dict[str, float]]],
    size: tuple[int, int] = (320, 240),
) -> list[np.ndarray]:
    """RGB images of given poses (camera target = COG (m), root link frame pose, joint angles rad)."""
    world = World(spec, physics, renderable=True)
    try:
        frames = []
        for com, root, angles in poses:
            world.set_pose(root, angles)
            frames.append(camera_image(world, size[0], size[1], np.asarray(com), CAMERA_DISTANCE_M))
        return frames
    finally:
        world.close()
