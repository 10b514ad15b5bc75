"""The MuJoCo engine (physics.engine: mujoco): every family builds and runs with every result key,
the ground spring, compliant joints under load, determinism, and a cross-engine distance check.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ppdw_sim.description import genome as G
from ppdw_sim.description.body import JointSpec, LinkSpec, WalkerSpec
from ppdw_sim.description.control import Compliance
from ppdw_sim.description.families import decode, decode_for
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import ConfigError, config_from_dict, load_config
from ppdw_sim.simulation import Episode
from sim_fixtures import BODY_CONFIGS, PPDW_QUAD_WALKER, RESULT_KEYS

pytestmark = pytest.mark.timeout(120)

REPO = Path(__file__).resolve().parents[2]
CONFIGS = {**BODY_CONFIGS, "bottle_ppdw": "bottle_ppdw", "bottle_ppdw_quadruped": "bottle_ppdw_quadruped"}
"""Every family: the paper's and the bottle kit's (the RC servo model, servo_model.py)."""


def cfg(name: str, engine: str = "mujoco", **physics):
    d = load_config(REPO / "configs" / f"{name}.yaml").to_dict()
    d["physics"].update(engine=engine, **physics)
    return config_from_dict(d)


def test_engine_key_defaults_to_pybullet_and_refuses_unknown_engines():
    assert load_config(REPO / "configs" / "exp1_biped.yaml").physics.engine == "pybullet"
    with pytest.raises(ConfigError, match="physics.engine"):
        config_from_dict({"name": "x", "body": "biped", "physics": {"engine": "ode"}})


@pytest.mark.parametrize("body", list(CONFIGS))
def test_every_family_runs_in_mujoco_with_every_result_key(body):
    loci = G.random_loci(body, np.random.default_rng(1)).tolist()
    r = evaluate_loci(cfg(CONFIGS[body]), loci)
    assert RESULT_KEYS <= set(r)
    assert r["terminated"] in (None, "fell", "crawled", "stuck", "unstable")
    assert 0.0 < r["sim_time_s"] <= cfg(CONFIGS[body]).duration_s
    json.dumps(r, allow_nan=False)


def _box() -> WalkerSpec:
    """A 19.9 kg, 1 x 1 x 0.2 m box with a 0.1 kg lid on a stiff joint (pybullet needs a joint)."""
    box = LinkSpec("box", "box", (1.0, 1.0, 0.2), 19.9, (0.0, 0.0, 0.1))
    lid = LinkSpec("lid", "box", (0.1, 0.1, 0.02), 0.1, (0.0, 0.0, 0.21))
    joint = JointSpec("lid", "box", "lid", (0.0, 0.0, 0.2), (0.0, 1.0, 0.0), "knee", Compliance(1e3, 1.0))
    return WalkerSpec("box", (box, lid), (joint,), ("box",))


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_a_20_kg_box_settles_about_as_deep_as_the_ground_spring_predicts(engine):
    """Bullet's contact point has the link's and the ground's springs in series (K/2) and their
    dampers in parallel (2 C); on its 4 corners a 20 kg box settles at m g / (4 K/2) = 0.0196 m.
    Measured at 6 s: pybullet 0.0215 m, MuJoCo 0.018 m (still creeping in, time constant
    C_c / K_c = 2.4 s): both within 15 %."""
    config = config_from_dict(
        {"name": "box", "body": "biped", "duration_s": 6.0, "physics": {"engine": engine},
         "termination": {"stuck_window_s": 100.0, "fall_height_ratio": 0.01}}
    )  # fmt: skip
    heights: list[float] = []
    Episode(_box(), config).run(
        on_frame=lambda t, w, q, dq, tau: heights.append(float(w.link_com_positions()[0][2]))
    )
    depth = 0.1 - heights[-1]
    assert depth == pytest.approx(20.0 * 9.8 / (4 * 5000.0 / 2), rel=0.15), depth
    assert abs(heights[-1] - heights[-50]) < 1e-3  # settled


def _lever(k: float, c: float) -> WalkerSpec:
    base = LinkSpec("base", "box", (1.0, 1.0, 0.2), 20.0, (0.0, 0.0, 0.1))
    arm = LinkSpec("arm", "box", (0.4, 0.05, 0.05), 1.0, (0.7, 0.0, 0.3))
    joint = JointSpec("pitch", "base", "arm", (0.5, 0.0, 0.3), (0.0, 1.0, 0.0), "knee", Compliance(k, c))
    return WalkerSpec("lever", (base, arm), (joint,), ("arm",))


@pytest.mark.parametrize(("k", "c"), [(1e2, 1.0), (1e2, 1e-2), (1e4, 1e-2), (1e4, 1e4)])
def test_mujoco_compliant_joint_holds_a_static_load_at_m_g_l_over_k(k, c):
    """As test_sim_bodies' pybullet check: the mean deflection over the last second is m g l/2 / k."""
    config = config_from_dict(
        {"name": "lever", "body": "biped", "duration_s": 3.0, "physics": {"engine": "mujoco"},
         "termination": {"stuck_window_s": 100.0, "fall_height_ratio": 0.01}}
    )  # fmt: skip
    samples: list[tuple[float, float]] = []
    r = Episode(_lever(k, c), config).run(on_frame=lambda t, w, q, dq, tau: samples.append((t, float(q[0]))))
    assert r.terminated is None
    expected = 1.0 * 9.8 * 0.2 / k
    mean = float(np.mean([abs(q) for t, q in samples if t >= 2.0]))
    assert mean == pytest.approx(expected, rel=0.15), (k, c, mean, expected)


def test_chunked_and_stepwise_runs_and_any_order_give_identical_results():
    a = (cfg("ppdw_quadruped"), PPDW_QUAD_WALKER)
    b = (
        cfg("exp2_single_actuator"),
        G.random_loci("biped_single_actuator", np.random.default_rng(3)).tolist(),
    )
    ra1, rb1 = evaluate_loci(*a), evaluate_loci(*b)
    rb2, ra2 = evaluate_loci(*b), evaluate_loci(*a)
    assert ra1 == ra2 and rb1 == rb2
    frames: list[float] = []
    stepwise = Episode(decode("ppdw_quadruped", PPDW_QUAD_WALKER), a[0]).run(
        on_frame=lambda t, *_: frames.append(t), frame_every=7
    )
    assert stepwise.to_dict() == ra1
    assert frames[0] == 0.0 and frames[1] == pytest.approx(0.07)


def test_the_servo_model_and_a_push_give_identical_chunked_and_stepwise_results():
    """The RC servo model's per-step commands and a push's step run the same in both loops."""
    from ppdw_sim.experiment.perturbation import Condition

    config = cfg("bottle_ppdw")
    loci = G.random_loci(config.body, np.random.default_rng(5)).tolist()
    for condition in (None, Condition(push_impulse_n_s=0.3, push_time_s=0.3, latency_s=0.02)):
        chunked = evaluate_loci(config, loci, condition)
        perturbed = condition.apply(config) if condition else config
        dt = perturbed.physics.timestep_s
        extra = (condition.latency_steps(dt), condition.push(dt)) if condition else ()
        stepwise = Episode(decode_for(perturbed, loci), perturbed, *extra).run(on_frame=lambda *_: None)
        assert stepwise.to_dict() == chunked, condition
    assert evaluate_loci(config, loci, condition) != evaluate_loci(config, loci)


def test_bit_identical_in_two_fresh_processes():
    code = (
        "import json, sys; sys.path.insert(0, sys.argv[1]); sys.path.insert(0, sys.argv[2]);"
        "from test_mujoco_engine import cfg; from sim_fixtures import PPDW_QUAD_WALKER;"
        "from ppdw_sim.evaluate import evaluate_loci;"
        "print(json.dumps(evaluate_loci(cfg('ppdw_quadruped'), PPDW_QUAD_WALKER)))"
    )
    here, tests = str(Path(__file__).parent), str(Path(__file__).parents[1])
    outs = [
        subprocess.run([sys.executable, "-c", code, here, tests], capture_output=True, text=True, check=True)
        for _ in range(2)
    ]
    results = [json.loads(o.stdout.strip().splitlines()[-1]) for o in outs]
    assert results[0] == results[1] == evaluate_loci(cfg("ppdw_quadruped"), PPDW_QUAD_WALKER)


CROSS_ENGINE_RATIO = (
    0.5,
    2.0,
)  # MuJoCo / pybullet distance: keeps at least half (the cross-engine rule)


def test_an_easy_walker_walks_forward_in_both_engines():
    """The ppdw_quadruped walker of sim_fixtures completes its 10 s episode walking forward in both
    engines, and MuJoCo keeps at least half its pybullet distance (measured: pybullet 0.295 m,
    MuJoCo 0.166 m, ratio 0.56; docs/model.md has why they differ)."""
    pb = evaluate_loci(cfg("ppdw_quadruped", engine="pybullet"), PPDW_QUAD_WALKER)
    mj = evaluate_loci(cfg("ppdw_quadruped"), PPDW_QUAD_WALKER)
    assert pb["terminated"] is None and mj["terminated"] is None
    assert pb["distance_m"] > 0.05 and mj["distance_m"] > 0.05
    low, high = CROSS_ENGINE_RATIO
    assert low <= mj["distance_m"] / pb["distance_m"] <= high, (pb, mj)
    assert mj["mechanical_energy_j"] == pytest.approx(pb["mechanical_energy_j"], rel=0.5)


def test_the_cached_template_compiles_the_same_model_as_the_mjcf_text():
    """mujoco_model.build_model (a cached MjSpec per walker structure, numbers overwritten) gives a
    model equal, array by array, to compiling mjcf.to_mjcf's text; in any order of walkers."""
    import mujoco
    from ppdw_sim.engines.mujoco.mjcf import to_mjcf
    from ppdw_sim.engines.mujoco.model import build_model

    config = cfg("exp2_single_actuator")
    rng = np.random.default_rng(4)
    specs = [
        decode(config.body, G.random_loci(config.body, rng).tolist(), config.total_mass_kg) for _ in range(3)
    ]
    specs.append(decode("ppdw_quadruped", PPDW_QUAD_WALKER, 20.0))
    for spec in [*specs, *reversed(specs)]:
        a = mujoco.MjModel.from_xml_string(to_mjcf(spec, config.physics))
        b, _key = build_model(spec, config.physics)
        for name in dir(a):
            x = getattr(a, name)
            if not name.startswith("_") and isinstance(x, np.ndarray):
                assert np.array_equal(x, getattr(b, name), equal_nan=True), name


@pytest.mark.parametrize("body", sorted(CONFIGS))
def test_mujoco_poses_replayed_in_pybullet_put_every_link_where_mujoco_had_it(body):
    """The render path for MuJoCo walks: posing a pybullet world with MuJoCo's root frame and joint
    angles reproduces every link frame MuJoCo computed (same kinematic tree, same zero pose)."""
    from ppdw_sim.engines.pybullet.world import World as PybulletWorld

    d = cfg(CONFIGS[body]).with_overrides(duration_s=0.6).to_dict()
    d["termination"].update(fall_height_ratio=1e-6, crawl_contact=False, stuck_distance_m=0.0)
    config = config_from_dict(d)  # falling and sprawling too: every pose must replay
    spec = decode_for(config, G.random_loci(config.body, np.random.default_rng(11)).tolist())
    names = [j.name for j in spec.movable_joints]
    frames = []

    def keep(t_s, world, q, dq, tau):
        frames.append((world.link_frame_poses(), dict(zip(names, q.tolist(), strict=True))))

    Episode(spec, config).run(on_frame=keep, frame_every=20)
    assert len(frames) == round(0.6 / (config.physics.timestep_s * 20)) + 1
    bullet = PybulletWorld(spec, config.physics)
    try:
        for poses, angles in frames:
            bullet.set_pose(poses[spec.root.name], angles)
            got = bullet.link_frame_poses()
            for link, (pos, quat) in poses.items():
                assert np.allclose(got[link][0], pos, atol=1e-6), (link, got[link][0], pos)
                dot = abs(float(np.dot(got[link][1], quat)))  # q and -q are one rotation
                assert dot == pytest.approx(1.0, abs=1e-6), (link, got[link][1], quat)
    finally:
        bullet.close()


def test_mujoco_warnings_go_to_logging_not_to_a_file(tmp_path, monkeypatch, caplog):
    """An unstable MuJoCo step warns through logging; no MUJOCO_LOG.TXT appears in the cwd."""
    import logging

    import mujoco
    from ppdw_sim.engines.mujoco.world import World

    monkeypatch.chdir(tmp_path)
    config = cfg("ppdw_biped")
    spec = decode(config.body, G.random_loci(config.body, np.random.default_rng(2)), config.total_mass_kg)
    world = World(spec, config.physics)
    try:
        world.data.qvel[:] = np.nan
        with caplog.at_level(logging.WARNING, logger="ppdw_sim.engines.mujoco.world"):
            mujoco.mj_step(world.model, world.data)
    finally:
        world.close()
    assert any("MuJoCo:" in r.getMessage() and "unstable" in r.getMessage() for r in caplog.records), (
        caplog.text
    )
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
