"""`ros2 run ppdw_sim joint_response`: one compliant joint through the walkers' joint model.

A single link of moment of inertia I about its hinge, zero gravity, no contact, an optional
constant load torque, in pybullet (default) or MuJoCo (``--engine mujoco``, the walkers' MuJoCo
joint mapping); prints the angle and velocity at every step (``--json``: one JSON object
with arrays t_s, angle_rad, velocity_rad_s plus the regime and the effective inertia used).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from ppdw_sim.experiment.config import ENGINES
from ppdw_sim.joint_response import simulate_joint


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def main(argv: list[str] | None = None) -> int:
    """CLI entry point; returns the exit status (2 on bad arguments)."""
    ap = argparse.ArgumentParser(prog="joint_response", description=__doc__)
    ap.add_argument("--elasticity", type=_number, required=True, help="k, N m/rad (>= 0)")
    ap.add_argument("--viscosity", type=_number, required=True, help="c, N m s/rad (>= 0)")
    ap.add_argument("--inertia", type=_number, required=True, help="I about the hinge, kg m^2 (> 0)")
    ap.add_argument("--angle0", type=_number, required=True, help="initial angle, rad")
    ap.add_argument("--velocity0", type=_number, default=0.0, help="initial velocity, rad/s (default 0)")
    ap.add_argument("--duration", type=_number, required=True, help="simulated time, s")
    ap.add_argument("--load-nm", type=_number, default=0.0, help="constant load torque about the hinge, N m")
    ap.add_argument("--timestep", type=_number, default=0.01, help="time step, s (default 0.01)")
    ap.add_argument("--engine", choices=ENGINES, default="pybullet", help="physics engine (default pybullet)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    try:
        response = simulate_joint(
            args.elasticity, args.viscosity, args.inertia, args.angle0, args.duration,
            load_nm=args.load_nm, velocity0_rad_s=args.velocity0, timestep_s=args.timestep, engine=args.engine,
        )  # fmt: skip
    except ValueError as exc:
        print(f"joint_response: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(response.to_dict()))
    else:
        print(f"regime {response.regime}, effective inertia {response.inertia_kg_m2:.6g} kg m^2")
        for t, q, v in zip(response.t_s, response.angle_rad, response.velocity_rad_s, strict=True):
            print(f"{t:10.4f} {q: .6e} {v: .6e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
