"""Physics engines behind one interface (engines/base.py), chosen by ``physics.engine``.

Each engine is a folder (``pybullet/``, ``mujoco/``) and one line of :data:`REGISTRY`; only these
folders import a physics library, and each is imported on first use (a pybullet run never loads
MuJoCo). May import: the description, experiment, actuation and episode layers.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the registry imports nothing of ppdw_sim, so the config can read its names
    from ppdw_sim.engines.base import Engine

REGISTRY: dict[str, str] = {
    "pybullet": "ppdw_sim.engines.pybullet",
    "mujoco": "ppdw_sim.engines.mujoco",
}
"""Engine name -> the module whose ``ENGINE`` it is (the first is the default and the reference)."""
ENGINE_NAMES: tuple[str, ...] = tuple(REGISTRY)


def get_engine(name: str) -> Engine:
    """The registered engine of that name; ValueError naming the known ones otherwise."""
    if name not in REGISTRY:
        raise ValueError(f"unknown physics engine {name!r}; known: {list(ENGINE_NAMES)}")
    return importlib.import_module(REGISTRY[name]).ENGINE


def other_engine(name: str) -> str:
    """The engine a cross-engine check compares with: the next registered one (cyclic)."""
    if name not in REGISTRY:
        raise ValueError(f"unknown physics engine {name!r}; known: {list(ENGINE_NAMES)}")
    i = ENGINE_NAMES.index(name)
    return ENGINE_NAMES[(i + 1) % len(ENGINE_NAMES)]


def picture_engine() -> Engine:
    """The first registered engine that draws pictures (ppdw_sim.render)."""
    for name in ENGINE_NAMES:
        engine = get_engine(name)
        if engine.draws_pictures:
            return engine
    raise RuntimeError("no registered engine draws pictures")
