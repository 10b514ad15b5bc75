"""The engine interface (engines/base.py): every registered engine passes the same contract."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO
from ppdw_sim.description import genome as G
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines import ENGINE_NAMES, REGISTRY, get_engine, other_engine, picture_engine
from ppdw_sim.engines.base import JointResponse, RigSetup, World
from ppdw_sim.episode.plan import EpisodePlan
from ppdw_sim.episode.rules import Rules
from ppdw_sim.experiment.config import ConfigError, config_from_dict, load_config
from ppdw_sim.experiment.perturbation import Condition
from ppdw_sim.simulation import Episode
from sim_fixtures import BODY_CONFIGS, PPDW_QUAD_WALKER

CONFIGS = {**BODY_CONFIGS, "bottle_ppdw": "bottle_ppdw"}


def cfg(name: str, engine: str, duration_s: float | None = None):
    return load_config(REPO / "configs" / f"{name}.yaml").with_overrides(engine=engine, duration_s=duration_s)


@pytest.fixture(params=ENGINE_NAMES)
def engine(request):
    return get_engine(request.param)


def test_the_registry_names_every_engine_once_and_refuses_unknown_ones():
    assert ENGINE_NAMES == tuple(REGISTRY) and len(set(ENGINE_NAMES)) >= 2
    for name in ENGINE_NAMES:
        assert get_engine(name).name == name
        assert other_engine(name) != name and other_engine(name) in ENGINE_NAMES
    assert {other_engine(n) for n in ENGINE_NAMES} == set(ENGINE_NAMES)  # a cycle over all
    with pytest.raises(ValueError, match="known"):
        get_engine("ode")
    with pytest.raises(ConfigError, match="is not one of"):
        config_from_dict({"name": "x", "body": "biped", "physics": {"engine": "ode"}})
    assert picture_engine().draws_pictures


@pytest.mark.parametrize("body", sorted(CONFIGS))
def test_a_world_holds_the_walker_of_its_description_in_the_start_pose(engine, body):
    config = cfg(CONFIGS[body], engine.name)
    spec = decode_for(config, G.random_loci(config.body, np.random.default_rng(11)).tolist())
    world = engine.world(spec, config.physics)
    try:
        assert isinstance(world, World)
        masses = np.array([lk.mass_kg for lk in spec.links])
        centres = np.array([lk.center_m for lk in spec.links])
        np.testing.assert_allclose(world.com(), masses @ centres / masses.sum(), atol=1e-9)
        assert world.link_com_positions().shape == (len(spec.links), 3)
        assert set(world.link_frame_poses()) == {lk.name for lk in spec.links}
        idx = [world.joint_index[j.name] for j in spec.movable_joints]
        q, dq, tau = world.joint_states(idx)
        assert q.shape == dq.shape == tau.shape == (len(idx),)
        np.testing.assert_array_equal(q, 0.0)
        assert all(i > 0 for i in world.effective_inertias(idx))
        assert world.trunk_touches_ground() is False
    finally:
        world.close()
        world.close()  # idempotent


def _drive(session, plan, rules) -> tuple[int, str | None]:
    checked = 0
    while checked < plan.steps:
        done = session.advance(rules.fall_height_m)
        if done > checked:
            k, why = rules.first(checked + 1, done)
            if why is not None:
                return k, why
            checked = done
    return plan.steps, None


@pytest.mark.parametrize("body", ["ppdw_quadruped", "biped_single_actuator", "bottle_ppdw"])
def test_a_session_fills_the_same_trace_rows_chunked_and_stepwise(engine, body):
    config = cfg(CONFIGS[body], engine.name, duration_s=2.0)
    loci = (
        PPDW_QUAD_WALKER
        if body == "ppdw_quadruped"
        else G.random_loci(config.body, np.random.default_rng(2)).tolist()
    )
    condition = Condition(latency_s=0.02, push_impulse_n_s=0.2, push_time_s=0.3)
    plan = EpisodePlan(decode_for(config, loci), config, condition.latency_steps(0.01), condition.push(0.01))
    ends, traces = [], []
    for stepwise in (False, True):
        session = engine.session(plan, stepwise)
        try:
            t = session.trace
            assert t.finite[0] and np.isfinite(t.height_m[0]) and np.isfinite(t.feet_m[0]).all()
            assert t.height_m[0] == pytest.approx(session.com_m(0)[2], abs=1e-12)
            k, why = _drive(session, plan, Rules(config, t))
            ends.append((k, why, session.com_m(k).tolist()))
            traces.append(t)
        finally:
            session.close()
    assert ends[0] == ends[1]
    k = ends[0][0]
    for name in ("finite", "height_m", "trunk_contact", "feet_m"):
        np.testing.assert_array_equal(
            getattr(traces[0], name)[: k + 1], getattr(traces[1], name)[: k + 1], name
        )
    for name in ("servo_torque_nm", "servo_speed_rad_s"):
        np.testing.assert_array_equal(getattr(traces[0], name)[:k], getattr(traces[1], name)[:k], name)
    assert traces[0].servo_torque_nm.shape[1] == len(plan.oscillator_positions)


def test_an_episode_is_the_loop_over_the_session_and_the_rules(engine):
    config = cfg("ppdw_quadruped", engine.name, duration_s=3.0)
    spec = decode_for(config, PPDW_QUAD_WALKER)
    result = Episode(spec, config).run()
    session = engine.session(EpisodePlan(spec, config), stepwise=False)
    try:
        k, why = _drive(session, EpisodePlan(spec, config), Rules(config, session.trace))
        distance = float(session.com_m(k)[0] - session.com_m(0)[0])
    finally:
        session.close()
    assert (result.terminated, result.sim_time_s, result.distance_m) == (why, round(k * 0.01, 9), distance)


def test_the_joint_rig_holds_a_static_load_at_load_over_k_and_rings_at_the_natural_period(engine):
    # no damping: q(t) = q0 cos(w t) around L / k with w = sqrt(k / I); damped: settles at L / k
    k, inertia, load = 50.0, 0.05, 1.0
    ring = engine.joint_rig(RigSetup(k, 0.0, inertia, 0.2, 1.0, 0.0, 0.0, 0.001, 50))
    assert isinstance(ring, JointResponse) and len(ring.t_s) == 1001 == len(ring.angle_rad)
    w = (k / inertia) ** 0.5
    expected = 0.2 * np.cos(w * np.array(ring.t_s))
    assert np.max(np.abs(np.array(ring.angle_rad) - expected)) < 0.02  # 10 % of q0 after ~5 periods
    held = engine.joint_rig(RigSetup(k, 5.0, inertia, 0.0, 3.0, load, 0.0, 0.01, 50))
    assert held.angle_rad[-1] == pytest.approx(load / k, rel=1e-3)
    assert held.inertia_kg_m2 == pytest.approx(inertia, rel=1e-6)


def test_an_engine_draws_poses_or_says_it_does_not(engine):
    config = cfg("exp1_biped", engine.name)
    spec = decode_for(config, G.random_loci(config.body, np.random.default_rng(1)).tolist())
    world = engine.world(spec, config.physics)
    try:
        pose = (
            world.com(),
            world.link_frame_poses()[spec.root.name],
            {j.name: 0.1 for j in spec.movable_joints},
        )
    finally:
        world.close()
    if engine.draws_pictures:
        frames = engine.render_poses(spec, config.physics, [pose, pose], (64, 48))
        assert len(frames) == 2 and frames[0].shape == (48, 64, 3) and frames[0].std() > 0
    else:
        with pytest.raises(NotImplementedError):
            engine.render_poses(spec, config.physics, [pose], (64, 48))
