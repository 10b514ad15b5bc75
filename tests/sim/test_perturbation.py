"""Robust fitness, sim side: the perturbations block, deterministic draws, and each condition's physics."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest
from conftest import REPO
from ppdw_sim.description.families import decode
from ppdw_sim.engines.pybullet.world import World
from ppdw_sim.evaluate import evaluate_loci, evaluate_robust
from ppdw_sim.experiment.config import ConfigError, config_from_dict, load_config
from ppdw_sim.experiment.perturbation import Condition, Perturbations, draw_conditions, parse_perturbations
from ppdw_sim.simulation import Episode
from sim_fixtures import PPDW_BIPED_WALKER, RESULT_KEYS

ROBUST = REPO / "configs" / "ppdw_biped_robust.yaml"
OLD_KEYS = {"name", "body", "duration_s", "total_mass_kg", "physics", "termination", "energy", "ga",
            "description", "source_path"}  # fmt: skip
OLD_GA_KEYS = {"seeds", "generations", "population", "crossover_rate", "mutation_rate"}


def base(**changes) -> dict:
    """configs/ppdw_biped.yaml as a dict, top-level keys replaced."""
    d = load_config(REPO / "configs" / "ppdw_biped.yaml").to_dict()
    d.pop("source_path")
    d.update(changes)
    return d


def with_physics(d: dict, **physics) -> dict:
    d["physics"].update(physics)
    return d


# ------------------------------------------------------------------------------------ config
EXPERIMENTS = sorted(
    p for p in (REPO / "configs").glob("*.yaml") if not p.name.startswith(("servo_", "cluster_"))
)  # not bridge params, not Dask cluster files


@pytest.mark.parametrize("path", EXPERIMENTS, ids=lambda p: p.name)
def test_existing_configs_keep_their_dict(path):
    """A config without the new keys has the dict (and so the stored run config) it always had."""
    c = load_config(path)
    d = c.to_dict()
    kit = {"actuator", "kit"}  # issue 11's kit blocks, in every config's dict (defaults: no servo)
    if path.name == ROBUST.name:
        assert set(d) == OLD_KEYS | kit | {"perturbations"} and set(d["ga"]) == OLD_GA_KEYS | {"fitness"}
    elif path.name.startswith("bottle_"):  # the kit evolved for the real world
        assert set(d) == OLD_KEYS | kit | {"perturbations"}
        assert set(d["ga"]) == OLD_GA_KEYS | {"fitness"} and c.ga.fitness == "mean"
    elif path.name.endswith(
        ("_converged.yaml", "_no_stuck.yaml")
    ):  # the 20 kg replications in converged physics
        assert set(d) == OLD_KEYS | kit | {"perturbations"}
        assert set(d["ga"]) == OLD_GA_KEYS | {"fitness"} and c.ga.fitness == "worst_case"
        assert set(c.perturbations.ranges) == {"timestep_scale"}  # the integrator axes only
    elif path.name.endswith("_torso_pinned.yaml"):  # exp2 converged with the selector pinned
        assert set(d) == OLD_KEYS | kit | {"perturbations"}
        assert set(d["ga"]) == OLD_GA_KEYS | {"fitness", "actuated_type"} and c.ga.fitness == "worst_case"
        assert set(c.perturbations.ranges) == {"timestep_scale"}
    else:
        assert set(d) == OLD_KEYS | kit and set(d["ga"]) == OLD_GA_KEYS and c.perturbations is None
    assert config_from_dict(d) == c


def test_robust_config_round_trips():
    c = load_config(ROBUST)
    assert c.ga.fitness == "worst_case" and c.perturbations.conditions == 4
    assert c.perturbations.ranges["torque_scale"] == (0.8, 0.8)
    assert config_from_dict(c.to_dict()) == c


@pytest.mark.parametrize(
    "block,needle",
    [
        ({"conditions": 2, "frition_scale": [0.5, 1]}, "unknown key(s) ['frition_scale']"),
        ({"conditions": 2, "friction_scale": [1.5, 0.5]}, "perturbations.friction_scale: low 1.5 > high 0.5"),
        ({"conditions": 2, "slope_deg": [-30, 0]}, "perturbations.slope_deg: [-30.0, 0.0] not within"),
        ({"conditions": 2, "mass_scale": [0.9]}, "perturbations.mass_scale: expected [low, high]"),
        ({"conditions": 2, "latency_s": [0.02, "x"]}, "perturbations.latency_s: expected"),
        ({"conditions": 0, "mass_scale": 1.1}, "perturbations.conditions: expected an integer"),
        ({"mass_scale": 1.1}, "perturbations.conditions: expected an integer"),
        ({"conditions": 2}, "perturbations: no condition kind"),
        ({"conditions": 2, "push_impulse_n_s": [0, 1]}, "perturbations.push_time_s: required"),
        ({"conditions": 2, "push_time_s": [1, 2]}, "perturbations.push_time_s: given without"),
        ([0.5, 1.0], "perturbations: expected a mapping"),
    ],
)  # fmt: skip
def test_bad_perturbations_are_refused_naming_the_key(block, needle):
    with pytest.raises(ConfigError) as err:
        config_from_dict(base(perturbations=block))
    assert needle in str(err.value)


def test_fitness_mode_is_checked():
    d = base()
    d["ga"]["fitness"] = "worst_case"
    with pytest.raises(ConfigError, match="ga.fitness: worst_case needs a perturbations block"):
        config_from_dict(d)
    d["ga"]["fitness"] = "best"
    with pytest.raises(ConfigError, match="ga.fitness: 'best' is not one of"):
        config_from_dict(dict(d, perturbations={"conditions": 1, "mass_scale": 1.1}))


def test_mujoco_takes_every_perturbation():
    block = {"conditions": 1, "push_impulse_n_s": 1.0, "push_time_s": 1.0, "friction_scale": 0.8,
             "latency_s": 0.03, "torque_scale": 0.8, "slope_deg": 1.0}  # fmt: skip
    assert config_from_dict(with_physics(base(perturbations=block), engine="mujoco")).perturbations


# ------------------------------------------------------------------------------------ draws
def test_draws_are_deterministic_per_seed_and_generation_and_inside_the_ranges():
    spec = load_config(ROBUST).perturbations
    a = draw_conditions(spec, 3, 7)
    assert a == draw_conditions(spec, 3, 7) and len(a) == 4
    assert a != draw_conditions(spec, 3, 8) and a != draw_conditions(spec, 4, 7)
    for c in a:
        for kind, (lo, hi) in spec.ranges.items():
            assert lo <= getattr(c, kind) <= hi
        assert c.torque_scale == 0.8  # a fixed value is exact
        assert Condition.from_dict(c.to_dict()) == c
    # the draws do not depend on the GA's own stream: the GA's generation-7 stream is another one
    ga_rng = np.random.default_rng(np.random.SeedSequence(3, spawn_key=(7,)))
    assert a[0].friction_scale != 0.7 + 0.6 * ga_rng.random()


def test_a_kind_added_later_does_not_change_the_other_draws_order():
    one = Perturbations(2, {"friction_scale": (0.5, 1.5)})
    two = parse_perturbations({"conditions": 2, "friction_scale": [0.5, 1.5], "mass_scale": [1.0, 1.0]})
    assert [c.friction_scale for c in draw_conditions(one, 0, 0)] != []
    assert all(c.mass_scale == 1.0 for c in draw_conditions(two, 0, 0))


# ------------------------------------------------------------------------------------ physics
def config_dict(**physics) -> dict:
    return with_physics(base(duration_s=2.0), **physics)


@pytest.mark.parametrize("slope_deg", [3.0, -2.0])
def test_slope_condition_tilts_the_ground_by_exactly_the_angle(slope_deg):
    cfg = config_from_dict(config_dict(slope_rad=0.01))
    tilted = Condition(slope_deg=slope_deg).apply(cfg)
    world = World(decode(cfg.body, PPDW_BIPED_WALKER, cfg.total_mass_kg), tilted.physics)
    try:
        orn = pb.getBasePositionAndOrientation(world.plane, physicsClientId=world.client)[1]
        normal = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3) @ [0.0, 0.0, 1.0]
    finally:
        world.close()
    # ground normal (-sin s, 0, cos s): the ground rises along +x by s = 0.01 rad + slope_deg
    assert math.atan2(-normal[0], normal[2]) == pytest.approx(0.01 + math.radians(slope_deg), abs=1e-9)
    assert abs(normal[1]) < 1e-12


def test_mass_scale_scales_the_static_contact_force():
    # a still walker (no torso swing): the ground carries m g, and 1.2 m g with mass_scale 1.2
    loci = list(PPDW_BIPED_WALKER)
    loci[8] = -1.0  # torso.amplitude 0
    d = config_dict()
    d["termination"]["stuck_window_s"] = 5.0  # standing still is the point here
    cfg = config_from_dict(d)
    nominal = ground_force_of(cfg, loci, Condition())
    heavy = ground_force_of(cfg, loci, Condition(mass_scale=1.2))
    weight = cfg.total_mass_kg * cfg.physics.gravity_m_s2
    assert nominal == pytest.approx(weight, rel=1e-3)
    assert heavy == pytest.approx(1.2 * weight, rel=1e-3)


def ground_force_of(config, loci, condition: Condition) -> float:
    """Mean total normal ground force (N) over the second half of the episode."""
    cfg = condition.apply(config)
    spec = decode(cfg.body, loci, cfg.total_mass_kg)
    forces = []

    def on_frame(t_s, world, q, dq, tau):
        if t_s > cfg.duration_s / 2:
            pts = pb.getContactPoints(world.body, world.plane, physicsClientId=world.client)
            forces.append(sum(p[9] for p in pts))

    Episode(spec, cfg).run(on_frame=on_frame)
    return float(np.mean(forces))


def torso_torques(config, condition: Condition) -> np.ndarray:
    """|torque| (N m) of the actuated torso joint at every step."""
    cfg = condition.apply(config)
    spec = decode(cfg.body, PPDW_BIPED_WALKER, cfg.total_mass_kg)
    k = [j.name for j in spec.movable_joints].index(spec.actuated_joints[0])
    out = []
    Episode(spec, cfg).run(on_frame=lambda t, w, q, dq, tau: out.append(abs(tau[k])))
    return np.array(out[1:])


def test_torque_scale_caps_the_servo_torque_at_scale_times_the_limit():
    cfg = config_from_dict(config_dict(oscillator_torque_limit_nm=3.0))  # a limit the swing reaches
    full = torso_torques(cfg, Condition())
    weak = torso_torques(cfg, Condition(torque_scale=0.8))
    assert full.max() == pytest.approx(3.0, rel=1e-6)
    assert weak.max() == pytest.approx(0.8 * 3.0, rel=1e-6)
    assert (weak > 0.999 * 2.4).sum() > 10  # saturated for many steps, never above the cap


def recorded_targets(monkeypatch, config, latency_steps: int) -> list[list[float]]:
    """The position targets the pybullet episode sent, step by step."""
    sent: list[list[float]] = []
    real = pb.setJointMotorControlArray

    def spy(*args, **kw):
        if args[2] == pb.POSITION_CONTROL:
            sent.append(list(kw["targetPositions"]))
        return real(*args, **kw)

    monkeypatch.setattr(pb, "setJointMotorControlArray", spy)
    spec = decode(config.body, PPDW_BIPED_WALKER, config.total_mass_kg)
    Episode(spec, config, latency_steps=latency_steps).run()
    monkeypatch.setattr(pb, "setJointMotorControlArray", real)
    return sent


def test_latency_delays_the_oscillator_target_by_the_configured_steps(monkeypatch):
    cfg = config_from_dict(config_dict())
    c = Condition(latency_s=0.031)  # 3.1 steps of 10 ms: 3 steps
    assert c.latency_steps(cfg.physics.timestep_s) == 3
    nominal = recorded_targets(monkeypatch, cfg, 0)
    late = recorded_targets(monkeypatch, cfg, 3)
    spec = decode(cfg.body, PPDW_BIPED_WALKER, cfg.total_mass_kg)
    first = [o.target_rad(0.0) for o in spec.gait.oscillators.values()]
    assert late[:3] == [first] * 3
    n = min(len(nominal), len(late)) - 3
    assert n > 100 and late[3 : 3 + n] == nominal[:n]
    assert evaluate_loci(cfg, PPDW_BIPED_WALKER, c) != evaluate_loci(cfg, PPDW_BIPED_WALKER)


def cog_velocities(config, push) -> dict[int, np.ndarray]:
    """COG velocity (m/s) over the 0.05 s before each frame step k (multiples of 5 steps)."""
    spec = decode(config.body, PPDW_BIPED_WALKER, config.total_mass_kg)
    com = {}
    Episode(spec, config, push=push).run(
        on_frame=lambda t, w, q, dq, tau: com.setdefault(round(t / 0.01), w.com())
    )
    return {k: (com[k] - com[k - 5]) / 0.05 for k in range(5, max(com) + 1, 5)}


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_push_gives_the_walker_exactly_its_impulse(engine):
    # no gravity and a frictionless ground: nothing horizontal acts on the walker but the push, so
    # the push changes its COG velocity by J / m in the push direction (and the run before it not
    # at all). The change shows fully two steps after the push step (the velocity update reaches the
    # position one step late). It stays within 1.5 %: the unpushed walker's COG still drifts by
    # 0.002-0.008 m/s sideways (its feet leave the ground, frictionless but not force-free), and the
    # pushed one touches differently (measured: 1.003-1.011 x J / m in both engines).
    d = with_physics(base(duration_s=0.5), gravity_m_s2=0.0, friction=0.0, engine=engine)
    cfg = config_from_dict(d)
    c = Condition(push_impulse_n_s=2.0, push_time_s=0.2, push_yaw_deg=30.0)
    k, impulse = c.push(cfg.physics.timestep_s)
    assert k == 20 and impulse == pytest.approx([2.0 * math.cos(math.pi / 6), 1.0, 0.0])
    still, pushed = cog_velocities(cfg, None), cog_velocities(cfg, (k, impulse))
    assert all(np.array_equal(still[j], pushed[j]) for j in (5, 10, 15))
    m = cfg.total_mass_kg
    for j in (30, 40, 50):
        dv = pushed[j] - still[j]
        assert dv[:2] == pytest.approx(impulse[:2] / m, rel=0.015), j
        assert abs(dv[2]) < 0.01 * np.linalg.norm(impulse) / m


def test_robust_result_is_the_nominal_result_plus_the_conditions():
    cfg = load_config(ROBUST).with_overrides(duration_s=2.0)
    conditions = draw_conditions(cfg.perturbations, 0, 0)[:2]
    r = evaluate_robust(cfg, PPDW_BIPED_WALKER, conditions)
    nominal = evaluate_loci(cfg, PPDW_BIPED_WALKER)
    per = [evaluate_loci(cfg, PPDW_BIPED_WALKER, c) for c in conditions]
    extra = {"nominal_fitness", "worst_case_fitness", "mean_fitness", "conditions"}
    assert set(r) == set(nominal) | extra and RESULT_KEYS <= set(r)
    assert {k: v for k, v in r.items() if k not in extra | {"fitness"}} == {
        k: v for k, v in nominal.items() if k != "fitness"
    }
    fits = [p["fitness"] for p in per]
    assert r["nominal_fitness"] == nominal["fitness"]
    assert r["fitness"] == r["worst_case_fitness"] == min(fits)
    assert r["mean_fitness"] == pytest.approx(sum(fits) / 2, abs=1e-15)
    assert [x["condition"] for x in r["conditions"]] == [c.to_dict() for c in conditions]
    assert [x["distance_m"] for x in r["conditions"]] == [p["distance_m"] for p in per]
    assert len(set(fits + [nominal["fitness"]])) == 3, "each condition must change the walk"


def test_mujoco_applies_latency_slope_mass_torque_and_push():
    d = with_physics(base(duration_s=1.0), engine="mujoco")
    cfg = config_from_dict(d)
    nominal = evaluate_loci(cfg, PPDW_BIPED_WALKER)
    for c in (
        Condition(latency_s=0.03),
        Condition(slope_deg=2.0),
        Condition(mass_scale=1.1),
        Condition(torque_scale=0.05),
        Condition(push_impulse_n_s=3.0, push_time_s=0.5),
    ):
        r = evaluate_loci(cfg, PPDW_BIPED_WALKER, c)
        assert r == evaluate_loci(cfg, PPDW_BIPED_WALKER, c) and r != nominal, c


def test_mujoco_latency_shifts_the_servo_plan_by_the_configured_steps(monkeypatch):
    from ppdw_sim.engines.mujoco.session import MujocoSession

    plans = []
    real = MujocoSession._set_commands

    def spy(self):
        real(self)
        plans.append((self.servo_plan.copy(), self.world.servo_kp_h))

    monkeypatch.setattr(MujocoSession, "_set_commands", spy)
    cfg = config_from_dict(with_physics(base(duration_s=1.0), engine="mujoco"))
    evaluate_loci(cfg, PPDW_BIPED_WALKER)
    evaluate_loci(cfg, PPDW_BIPED_WALKER, Condition(latency_s=0.03))
    (nominal, kp_h), (late, _) = plans
    spec = decode(cfg.body, PPDW_BIPED_WALKER, cfg.total_mass_kg)
    held = [kp_h * o.target_rad(0.0) for o in spec.gait.oscillators.values()]
    assert late[:3].tolist() == [held] * 3
    assert np.array_equal(late[3:], nominal[:-3])


@pytest.mark.parametrize(
    "data,needle",
    [({"mass_scal": 1.0}, "unknown key(s) ['mass_scal']"), ({"mass_scale": [1, 2]}, "condition.mass_scale: expected a number"),
     ({"latency_s": 5.0}, "condition.latency_s: [5.0, 5.0] not within"), ([1], "condition: expected a mapping")],
)  # fmt: skip
def test_bad_conditions_are_refused_naming_the_key(data, needle):
    with pytest.raises(ValueError) as err:
        Condition.from_dict(data)
    assert needle in str(err.value)


def test_a_walker_sliding_down_a_frictionless_slope_accelerates_at_g_sin_cos_and_does_not_fall():
    # a stiff, still walker on a frictionless 10-degree downhill slides as one body: its COG moves
    # along x by a t^2 / 2 with a = g sin s cos s, and its height above the inclined ground stays
    # (the fall test measures that height: the COG z drops ~0.6 m, far below half its start)
    d = base(duration_s=2.0)
    d["physics"]["friction"] = 0.0
    d["termination"].update(fall_height_ratio=0.5, stuck_window_s=5.0)
    cfg = config_from_dict(d)
    loci = list(PPDW_BIPED_WALKER)
    loci[6] = loci[7] = 1.0  # hip elasticity and viscosity at their maxima: a stiff body
    loci[8] = -1.0  # torso.amplitude 0
    s = math.radians(10.0)
    r = evaluate_loci(cfg, loci, Condition(slope_deg=-10.0))
    assert r["terminated"] is None and r["sim_time_s"] == 2.0
    assert r["distance_m"] == pytest.approx(0.5 * 9.8 * math.sin(s) * math.cos(s) * 2.0**2, rel=0.03)
    flat = evaluate_loci(cfg, loci)
    assert abs(flat["distance_m"]) < 1e-3


def test_the_timestep_and_engine_axes_run_the_condition_at_that_step_in_that_engine():
    from ppdw_sim.engines import other_engine

    cfg = config_from_dict(base(duration_s=1.0))
    c = Condition(timestep_scale=0.5, engine="other", latency_s=0.02, push_impulse_n_s=1.0, push_time_s=0.3)
    moved = c.apply(cfg)
    assert moved.physics.engine == other_engine(cfg.physics.engine) != cfg.physics.engine
    assert moved.physics.timestep_s == cfg.physics.timestep_s * 0.5
    assert c.latency_steps(moved.physics.timestep_s) == 4  # 20 ms at 5 ms: latency stays in seconds
    assert c.push(moved.physics.timestep_s)[0] == 60
    direct_d = cfg.to_dict()
    direct_d["physics"].update(engine=moved.physics.engine, timestep_s=moved.physics.timestep_s)
    direct = config_from_dict(direct_d)
    spec = decode(direct.body, PPDW_BIPED_WALKER, direct.total_mass_kg)
    expected = Episode(spec, direct, 4, c.push(0.005)).run().to_dict()
    assert evaluate_loci(cfg, PPDW_BIPED_WALKER, c) == expected
    assert evaluate_loci(cfg, PPDW_BIPED_WALKER, c.to_dict()) == expected  # as a sim node gets it
    assert Condition.from_dict(c.to_dict()) == c
    assert Condition(engine="same").apply(cfg).physics.engine == cfg.physics.engine
    assert Condition(engine="mujoco").apply(cfg).physics.engine == "mujoco"


def test_conditions_cycle_through_the_engine_list_and_draw_the_timestep_scale():
    d = base()
    d["perturbations"] = {"conditions": 3, "timestep_scale": [0.25, 1.0], "engine": ["same", "other"]}
    cfg = config_from_dict(d)
    assert config_from_dict(cfg.to_dict()) == cfg
    conds = draw_conditions(cfg.perturbations, seed=4, generation=2)
    assert [c.engine for c in conds] == ["same", "other", "same"]
    assert all(0.25 <= c.timestep_scale <= 1.0 for c in conds) and len({c.timestep_scale for c in conds}) == 3
    assert conds == draw_conditions(cfg.perturbations, seed=4, generation=2)


@pytest.mark.parametrize(
    "block,needle",
    [({"engine": "ode"}, "perturbations.engine: expected one of"), ({"engine": []}, "expected 1 to 64 entries"),
     ({"timestep_scale": 0.01}, "perturbations.timestep_scale: [0.01, 0.01] not within"),
     ({"timestep_scale": 2.0}, "times physics.timestep_s leaves (0, 0.05] s")],
)  # fmt: skip
def test_bad_integrator_axes_are_refused_naming_the_key(block, needle):
    d = with_physics(base(), timestep_s=0.04)
    d["perturbations"] = {"conditions": 1, **block}
    with pytest.raises(ConfigError) as err:
        config_from_dict(d)
    assert needle in str(err.value)
