"""One compliant joint on its own: the validation rig behind ``joint_response``.

A single link hangs on a hinge (axis y) from a fixed base, its moment of inertia about the hinge
is ``inertia_kg_m2``; no gravity, no contact, an optional constant load torque about the hinge.
The joint runs through exactly the walkers' code path of the chosen engine (each engine's
``rig.py``: pybullet's joint model and motors, MuJoCo's joint stiffness and implicit damping).
"""

from __future__ import annotations

import math

from ppdw_sim.engines import ENGINE_NAMES, get_engine
from ppdw_sim.engines.base import JointResponse, RigSetup
from ppdw_sim.experiment.config import PhysicsConfig

__all__ = ["JointResponse", "simulate_joint"]


def _check(name: str, value: float, low: float, high: float | None = None, open_low: bool = True) -> None:
    ok = math.isfinite(value) and (value > low if open_low else value >= low)
    if high is not None:
        ok = ok and value <= high
    if not ok:
        bound = f"{'>' if open_low else '>='} {low}" + (f" and <= {high}" if high is not None else "")
        raise ValueError(f"{name} must be a finite number {bound}, got {value}")


def simulate_joint(
    elasticity: float,
    viscosity: float,
    inertia_kg_m2: float,
    angle0_rad: float,
    duration_s: float,
    load_nm: float = 0.0,
    velocity0_rad_s: float = 0.0,
    timestep_s: float = 0.01,
    physics: PhysicsConfig | None = None,
    engine: str = "pybullet",
) -> JointResponse:
    """Release the joint at angle0_rad with velocity0_rad_s and record it for duration_s.

    engine: a registered engine name. Raises ValueError naming the argument on bad input.
    """
    _check("elasticity", elasticity, 0.0, open_low=False)
    _check("viscosity", viscosity, 0.0, open_low=False)
    _check("inertia", inertia_kg_m2, 0.0, 1e6)
    _check("angle0", angle0_rad, -math.pi, math.pi, open_low=False)
    _check("duration", duration_s, 0.0, 600.0)
    _check("timestep", timestep_s, 0.0, 0.05)
    _check("load", load_nm, -1e6, 1e6, open_low=False)
    _check("velocity0", velocity0_rad_s, -1e3, 1e3, open_low=False)
    if engine not in ENGINE_NAMES:
        raise ValueError(f"engine must be one of {list(ENGINE_NAMES)}, got {engine!r}")
    setup = RigSetup(
        float(elasticity), float(viscosity), float(inertia_kg_m2), float(angle0_rad), float(duration_s),
        float(load_nm), float(velocity0_rad_s), float(timestep_s), (physics or PhysicsConfig()).solver_iterations,
    )  # fmt: skip
    return get_engine(engine).joint_rig(setup)
