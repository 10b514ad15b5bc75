"""Dampers under body-driven load (issue 22): the body rig against a substepped MuJoCo reference.

The rig (engines/base.BodyRigSetup): a 10 kg rod swinging on a fixed hinge under gravity, and
optionally a 100 N m square-wave torque on that hinge, drives a 2 kg rod through the damped knee.
The reference is MuJoCo (implicitfast) with 200 steps per control step; the checks run the walkers'
own compliant-joint code path in each engine at dt 0.01: MuJoCo's joint damping and pybullet's
probe damper (physics.compliant_damper: probe). The previous-step brake (the default) is measured
in docs/model.md, not here: it lets the knee start at 0.41 rad/s where the reference has 0.047.
"""

from __future__ import annotations

import functools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
from conftest import REPO
from ppdw_sim.actuation.joint_model import CompliantJoints
from ppdw_sim.description import genome as G
from ppdw_sim.description.control import Compliance
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines import get_engine
from ppdw_sim.engines.base import BodyRigSetup
from ppdw_sim.engines.pybullet.probe import WorldRewind
from ppdw_sim.engines.pybullet.world import World
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import ConfigError, config_from_dict, load_config
from ppdw_sim.experiment.perturbation import Condition
from ppdw_sim.simulation import Episode

DAMPERS = [5.0, 69.0, 1e3, 1e4]  # N m s/rad: nearly free, the knee, locked
DRIVES = [0.0, 100.0]  # N m square wave on the driver's hinge (0: gravity alone)
REFERENCE_SUBSTEPS = 200
REL_TOL, ABS_TOL = 0.05, 1e-4  # of the reference knee's largest excursion, rad


@functools.cache
def reference(c: float, drive: float) -> np.ndarray:
    r = get_engine("mujoco").body_rig(BodyRigSetup(0.0, c, hip_torque_nm=drive, substeps=REFERENCE_SUBSTEPS))
    return np.array(r.knee_angle_rad)


def knee(engine: str, c: float, drive: float, **kw) -> np.ndarray:
    return np.array(
        get_engine(engine).body_rig(BodyRigSetup(0.0, c, hip_torque_nm=drive, **kw)).knee_angle_rad
    )


def test_the_reference_is_converged():
    """Doubling the reference's substeps moves its knee by < 0.1 % of its excursion (c 5, driven)."""
    ref = reference(5.0, 100.0)
    finer = knee("mujoco", 5.0, 100.0, substeps=2 * REFERENCE_SUBSTEPS)
    assert np.abs(finer - ref).max() < 1e-3 * np.abs(ref).max()


@pytest.mark.parametrize("drive", DRIVES)
@pytest.mark.parametrize("c", DAMPERS)
@pytest.mark.parametrize("engine", ["mujoco", "pybullet"])
def test_the_damped_knee_follows_the_reference_at_dt(engine, c, drive):
    ref = reference(c, drive)
    kw = {"compliant_damper": "probe"} if engine == "pybullet" else {}
    q = knee(engine, c, drive, **kw)
    assert q.shape == ref.shape and np.abs(ref).max() > 0.0
    assert np.abs(q - ref).max() <= REL_TOL * np.abs(ref).max() + ABS_TOL


@pytest.mark.parametrize("c", [69.0, 1e4])
def test_the_probe_damper_is_mujocos_implicit_damper_on_the_rig(c):
    """Same discretisation: pybullet's probe and MuJoCo's implicitfast agree to rounding at dt 0.01."""
    assert (
        np.abs(knee("pybullet", c, 100.0, compliant_damper="probe") - knee("mujoco", c, 100.0)).max() < 1e-9
    )


def test_the_probe_commands_of_free_joints_are_the_brake_and_stiff_forms():
    """With S = h / I on the diagonal, implicit_commands is joint_model's brake c |v_free| / (1 + c h / I)
    and its stiff form v+ = (I v_free - h k q) / (I + h c + h^2 k), limit |k (q + h v+) + c v+|."""
    h, inertia = 0.01, 0.05
    joints = CompliantJoints([Compliance(10.0, 2.0), Compliance(1e4, 1.0)], [inertia, inertia], h)
    assert [r.stiff for r in joints.regimes] == [False, True]
    q, v = [0.2, -0.1], [1.5, 0.7]
    torques, targets, limits = joints.implicit_commands(q, v)
    assert torques == [-10.0 * 0.2, 0.0] and targets[0] == 0.0
    assert limits[0] == pytest.approx(2.0 * 1.5 / (1 + 2.0 * h / inertia), rel=1e-12)
    v_next = (inertia * 0.7 - h * 1e4 * -0.1) / (inertia + h * 1.0 + h * h * 1e4)
    assert targets[1] == pytest.approx(v_next, rel=1e-12)
    assert limits[1] == pytest.approx(abs(1e4 * (-0.1 + h * v_next) + 1.0 * v_next), rel=1e-12)
    # a coupled response: tau = -D (1 + S D)^-1 v_free for two resolved dampers
    resolved = CompliantJoints([Compliance(0.0, 50.0), Compliance(0.0, 80.0)], [inertia, inertia], h)
    s = np.array([[0.1, -0.08], [-0.08, 0.12]])
    d = np.diag([50.0, 80.0])
    tau = -d @ np.linalg.solve(np.eye(2) + s @ d, np.array(v))
    assert resolved.implicit_commands([0.0, 0.0], v, s)[2] == pytest.approx(np.abs(tau).tolist(), rel=1e-12)


def exp1(damper: str, duration_s: float = 1.0):
    d = load_config(REPO / "configs" / "exp1_biped.yaml").with_overrides(duration_s=duration_s).to_dict()
    d["physics"]["compliant_damper"] = damper
    return config_from_dict(d)


def compliant_genome(config, seed: int = 3) -> list[float]:
    rng = np.random.default_rng(seed)
    while True:
        loci = G.random_loci(config.body, rng).tolist()
        if sum(isinstance(j.controller, Compliance) for j in decode_for(config, loci).movable_joints) >= 2:
            return loci


def test_the_option_is_validated_and_only_stored_when_switched_on():
    assert "compliant_damper" not in exp1("brake").to_dict()["physics"]
    probe = exp1("probe")
    assert probe.physics.compliant_damper == "probe"
    assert config_from_dict(probe.to_dict()).physics.compliant_damper == "probe"
    with pytest.raises(ConfigError, match="physics.compliant_damper"):
        exp1("viscous")


def test_rewinding_puts_the_walker_back():
    config = exp1("probe")
    world = World(decode_for(config, compliant_genome(config)), config.physics)
    try:
        c, b = world.client, world.body
        joints = list(world.joint_index.values())
        rewind = WorldRewind(c, b, joints)
        for _ in range(30):
            world.step()
        before = [s[:2] for s in pb.getJointStates(b, joints, physicsClientId=c)]
        base = pb.getBasePositionAndOrientation(b, physicsClientId=c) + pb.getBaseVelocity(
            b, physicsClientId=c
        )
        rewind.mark()
        world.step()
        rewind.rewind()
        after = [s[:2] for s in pb.getJointStates(b, joints, physicsClientId=c)]
        base_after = pb.getBasePositionAndOrientation(b, physicsClientId=c) + pb.getBaseVelocity(
            b, physicsClientId=c
        )
        assert np.allclose(after, before, rtol=0, atol=1e-12)
        assert np.allclose(np.concatenate(base_after), np.concatenate(base), rtol=0, atol=1e-12)
    finally:
        world.close()


def test_probe_episodes_are_deterministic_chunked_stepwise_and_under_a_push():
    config = exp1("probe")
    loci = compliant_genome(config)
    nominal = evaluate_loci(config, loci)
    assert evaluate_loci(config, loci) == nominal
    assert nominal != evaluate_loci(exp1("brake"), loci)  # the option changes the physics
    stepwise = Episode(decode_for(config, loci), config).run(on_frame=lambda *_: None)
    assert stepwise.to_dict() == nominal
    condition = Condition(push_impulse_n_s=20.0, push_time_s=0.2, latency_s=0.02)
    pushed = evaluate_loci(config, loci, condition)
    assert pushed != nominal and evaluate_loci(config, loci, condition) == pushed


def test_probe_episodes_are_bit_identical_in_a_fresh_process():
    code = (
        "import json, sys; sys.path.insert(0, sys.argv[1]); sys.path.insert(0, sys.argv[2]);"
        "from test_body_damper import exp1, compliant_genome; from ppdw_sim.evaluate import evaluate_loci;"
        "c = exp1('probe'); print(json.dumps(evaluate_loci(c, compliant_genome(c))))"
    )
    here, tests = str(Path(__file__).parent), str(Path(__file__).parents[1])
    out = subprocess.run(
        [sys.executable, "-c", code, here, tests], capture_output=True, text=True, check=True
    )
    config = exp1("probe")
    assert json.loads(out.stdout.strip().splitlines()[-1]) == evaluate_loci(config, compliant_genome(config))
