"""Cost of the probe damper (physics.compliant_damper: probe, docs/model.md) on exp1 walkers.

Random exp1 genomes with at least two compliant joints, terminations disabled so every episode runs
its full DURATION_S: episodes/s with the previous-step brake (the default), the probe damper, and
MuJoCo (whose dampers are exact), interleaved twice so a noisy neighbour hits all three. Also per
step of a walker: stepSimulation, pybullet's saveState (+ removeState) and restoreState, and the
probe's own rewind; and whether a null probe (step, put back, step) changes an episode: with
saveState / restoreState and with the rewind. Prints ratios measured in this one run.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src" / "ppdw_sim"))

import pybullet as pb  # noqa: E402
from ppdw_sim.description.control import Compliance  # noqa: E402
from ppdw_sim.description.families import decode_for  # noqa: E402
from ppdw_sim.description.genome import random_loci  # noqa: E402
from ppdw_sim.engines.pybullet import session as session_module  # noqa: E402
from ppdw_sim.engines.pybullet import world as world_module  # noqa: E402
from ppdw_sim.engines.pybullet.probe import WorldRewind  # noqa: E402
from ppdw_sim.evaluate import evaluate_loci  # noqa: E402
from ppdw_sim.experiment.config import config_from_dict, load_config  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
N_GENOMES = 6
DURATION_S = 3.0


def config(damper: str = "brake", engine: str = "pybullet", terminations: bool = False):
    d = (
        load_config(REPO / "configs" / "exp1_biped.yaml")
        .with_overrides(duration_s=DURATION_S, engine=engine)
        .to_dict()
    )
    d["physics"]["compliant_damper"] = damper
    if not terminations:
        d["termination"].update(fall_height_ratio=0.01, crawl_contact=False, stuck_window_s=1e3)
    return config_from_dict(d)


def genomes() -> list[list[float]]:
    rng, out, cfg = np.random.default_rng(2026), [], config()
    while len(out) < N_GENOMES:
        loci = random_loci(cfg.body, rng).tolist()
        if sum(isinstance(j.controller, Compliance) for j in decode_for(cfg, loci).movable_joints) >= 2:
            out.append(loci)
    return out


def episodes_per_s(pool: list[list[float]], cfg) -> float:
    t = time.perf_counter()
    for loci in pool:
        evaluate_loci(cfg, loci)
    return len(pool) / (time.perf_counter() - t)


def per_call_us(fn, n: int = 200) -> float:
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n * 1e6


def state_costs(loci: list[float]) -> dict[str, float]:
    """us per call on a walker that has settled for 0.3 s."""
    cfg = config()
    world = world_module.World(decode_for(cfg, loci), cfg.physics)
    try:
        c, b = world.client, world.body
        for _ in range(30):
            world.step()
        rewind = WorldRewind(c, b, list(world.joint_index.values()))
        rewind.mark()
        saved = pb.saveState(physicsClientId=c)
        out = {
            "stepSimulation": per_call_us(world.step),
            "saveState + removeState": per_call_us(
                lambda: pb.removeState(pb.saveState(physicsClientId=c), physicsClientId=c)
            ),
            "restoreState": per_call_us(lambda: pb.restoreState(saved, physicsClientId=c)),
            "rewind: mark + put back": per_call_us(lambda: (rewind.mark(), rewind.rewind())),
        }
        pb.removeState(saved, physicsClientId=c)
        return out
    finally:
        world.close()


def null_probe_changes(pool: list[list[float]], exact: bool) -> tuple[int, float]:
    """Episodes (with terminations) whose result a null probe before every step changes, and the largest
    relative change of a distance: pybullet's saveState/restoreState (exact) or the probe's rewind."""
    cfg = config(terminations=True)
    plain = [evaluate_loci(cfg, loci) for loci in pool]
    last: dict = {}
    apply, step = session_module.apply_compliant, world_module.World.step

    def recording(*args):  # the explicit torques are cleared by a step: re-apply them after the probe
        last["args"] = args
        apply(*args)

    def probing(self):
        c = self.client
        if exact:
            saved = pb.saveState(physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
            pb.restoreState(saved, physicsClientId=c)
            pb.removeState(saved, physicsClientId=c)
        else:
            rewind = WorldRewind(c, self.body, list(self.joint_index.values()))
            rewind.mark()
            pb.stepSimulation(physicsClientId=c)
            rewind.rewind()
        if "args" in last:
            apply(*last.pop("args"))
        pb.stepSimulation(physicsClientId=c)

    session_module.apply_compliant, world_module.World.step = recording, probing
    try:
        probed = [evaluate_loci(cfg, loci) for loci in pool]
    finally:
        session_module.apply_compliant, world_module.World.step = apply, step
    changed = sum(
        json.dumps(a, sort_keys=True) != json.dumps(b, sort_keys=True)
        for a, b in zip(plain, probed, strict=True)
    )
    rel = max(
        abs(a["distance_m"] - b["distance_m"]) / max(abs(a["distance_m"]), 1e-9)
        for a, b in zip(plain, probed, strict=True)
    )
    return changed, rel


def main() -> None:
    pool = genomes()
    n_comp = [
        sum(isinstance(j.controller, Compliance) for j in decode_for(config(), g).movable_joints)
        for g in pool
    ]
    rates: dict[str, list[float]] = {"brake": [], "probe": [], "mujoco": []}
    for _ in range(2):
        rates["brake"].append(episodes_per_s(pool, config("brake")))
        rates["probe"].append(episodes_per_s(pool, config("probe")))
        rates["mujoco"].append(episodes_per_s(pool, config(engine="mujoco")))
    brake, probe, mujoco = (max(rates[k]) for k in ("brake", "probe", "mujoco"))
    print(f"{N_GENOMES} random exp1 genomes, {DURATION_S:g} s each, compliant joints per walker {n_comp}")
    print(f"pybullet brake : {brake:6.2f} episodes/s")
    print(f"pybullet probe : {probe:6.2f} episodes/s  {brake / probe:.2f}x the brake's cost per episode")
    print(f"mujoco         : {mujoco:6.2f} episodes/s  {brake / mujoco:.2f}x the brake's cost per episode")
    for name, us in state_costs(pool[0]).items():
        print(f"{name:24s}: {us:8.1f} us per call")
    for exact in (True, False):
        changed, rel = null_probe_changes(pool, exact)
        how = "saveState/restoreState" if exact else "rewind (reset*)"
        print(
            f"null probe by {how}: {changed} of {len(pool)} results changed, largest distance change {rel:.1e} relative"
        )


if __name__ == "__main__":
    main()
