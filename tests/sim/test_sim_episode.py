"""Episodes (paper sections 2.2 and 2.6): terminations, fitness, the energy formulas on a
hand-computable walker, the compliant-joint torque law, and determinism within one process.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
from ppdw_sim.description import genome as G
from ppdw_sim.description.body import JointSpec, LinkSpec, WalkerSpec
from ppdw_sim.description.control import Oscillator
from ppdw_sim.description.families import decode
from ppdw_sim.engines.pybullet.world import World
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import PhysicsConfig, config_from_dict, load_config
from ppdw_sim.simulation import Episode
from sim_fixtures import ACTIVE_GENOME, PPDW_QUAD_WALKER, RESULT_KEYS, named_loci

pytestmark = pytest.mark.timeout(120)

REPO = Path(__file__).resolve().parents[2]


def cfg(name: str, **top):
    d = load_config(REPO / "configs" / f"{name}.yaml").to_dict()
    for key, value in top.items():
        section, _, field = key.rpartition("__")
        (d[section] if section else d)[field] = value
    return config_from_dict(d)


LIMP_BIPED = named_loci("biped", suffix={"actuated": -1.0, "elasticity": -1.0, "viscosity": -1.0})
RIGID_PPDW = named_loci(
    "ppdw_biped", exact={"hip.elasticity": 1.0, "hip.viscosity": 1.0, "torso.amplitude": -1.0}
)


# ---------------------------------------------------------------------------------------------
# Terminations and fitness
# ---------------------------------------------------------------------------------------------


def test_fell_when_the_cog_drops_below_the_configured_ratio():
    config = cfg("exp1_biped", termination__fall_height_ratio=0.9, termination__crawl_contact=False)
    heights = []
    r = Episode(decode("biped", LIMP_BIPED), config).run(
        on_frame=lambda t, world, q, dq, tau: heights.append(float(world.com()[2]))
    )
    assert r.terminated == "fell"
    assert r.fitness == -1.0
    z0 = heights[0]
    assert heights[-1] < 0.9 * z0, "terminated before the COG dropped below 90 %"
    assert min(heights[:-1]) >= 0.9 * z0, "should have terminated earlier"
    assert r.sim_time_s == pytest.approx((len(heights) - 1) * config.physics.timestep_s)
    half = cfg("exp1_biped", termination__fall_height_ratio=0.5, termination__crawl_contact=False)
    later = Episode(decode("biped", LIMP_BIPED), half).run()
    assert later.terminated == "fell" and later.sim_time_s > r.sim_time_s


@pytest.mark.parametrize("window", [1.0, 0.5])
def test_stuck_when_no_foot_moves_within_a_window(window):
    config = cfg("ppdw_biped", termination__stuck_window_s=window)
    r = Episode(decode("ppdw_biped", RIGID_PPDW), config).run()
    assert r.terminated == "stuck"
    assert r.fitness == -1.0
    n = r.sim_time_s / window
    assert n == pytest.approx(round(n)) and round(n) >= 1, "stuck is checked at window ends"


def _nan_after(monkeypatch, calls: int):
    """Make pybullet report a NaN link position after `calls` link-state reads."""
    original = pb.getLinkStates
    count = {"n": 0}

    def patched(*args, **kwargs):
        count["n"] += 1
        out = original(*args, **kwargs)
        if count["n"] > calls:
            first = out[0]
            out = (((float("nan"), *first[0][1:]), *first[1:]), *out[1:])
        return out

    monkeypatch.setattr(pb, "getLinkStates", patched)
    return count


def test_nan_state_mid_episode_is_unstable_not_an_exception(monkeypatch):
    count = _nan_after(monkeypatch, 50)
    r = evaluate_loci(cfg("ppdw_quadruped"), PPDW_QUAD_WALKER)
    assert count["n"] > 50
    assert r["terminated"] == "unstable"
    assert r["fitness"] == -1.0
    assert 0.0 < r["sim_time_s"] < 1.0
    assert r["distance_m"] is None and r["mechanical_energy_j"] is None
    json.dumps(r, allow_nan=False)  # JSON-safe
    assert RESULT_KEYS <= set(r)


def test_nan_joint_velocity_is_unstable(monkeypatch):
    import pybullet as pb

    original = pb.getJointStates
    count = {"n": 0}

    def patched(*args, **kwargs):
        count["n"] += 1
        states = original(*args, **kwargs)
        if count["n"] > 100:
            s = states[0]
            states = [(s[0], float("inf"), s[2], s[3]), *states[1:]]
        return states

    monkeypatch.setattr(pb, "getJointStates", patched)
    r = Episode(decode("ppdw_quadruped", PPDW_QUAD_WALKER), cfg("ppdw_quadruped")).run()
    assert count["n"] > 100
    assert r.terminated == "unstable" and r.fitness == -1.0
    json.dumps(r.to_dict(), allow_nan=False)


_WALKERS: dict[str, list[float]] = {}


def find_walker(body: str) -> list[float]:
    """The first genome of a fixed random sequence that completes its episode moving forward
    (searched at run time, so the test does not depend on a genome tuned to one simulator version)."""
    if body not in _WALKERS:
        rng = np.random.default_rng(2026)
        for _ in range(600):
            loci = G.random_loci(body, rng).tolist()
            r = evaluate_loci(cfg(body), loci)
            if r["terminated"] is None and r["distance_m"] > 0.05:
                _WALKERS[body] = loci
                break
        else:
            raise AssertionError(f"no {body} genome of 600 random ones walks forward for a whole episode")
    return _WALKERS[body]


@pytest.mark.timeout(120)
@pytest.mark.parametrize("body", ["ppdw_quadruped", "ppdw_biped"])
def test_fitness_is_forward_cog_distance_when_not_terminated(body):
    config, loci = cfg(body), find_walker(body)
    coms = []
    r = Episode(decode(body, loci), config).run(
        on_frame=lambda t, world, q, dq, tau: coms.append(world.com()), frame_every=10
    )
    assert r.terminated is None
    assert r.sim_time_s == config.duration_s
    assert r.fitness == r.distance_m
    assert r.distance_m > 0.05
    assert r.distance_m == pytest.approx(float(coms[-1][0] - coms[0][0]), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("loci", [LIMP_BIPED, RIGID_PPDW])
def test_fitness_is_minus_one_on_termination(loci):
    body = "biped" if len(loci) == G.genome_length("biped") else "ppdw_biped"
    r = evaluate_loci(cfg("exp1_biped" if body == "biped" else "ppdw_biped"), loci)
    assert r["terminated"] in ("fell", "crawled", "stuck")
    assert r["fitness"] == -1.0
    assert r["distance_m"] != -1.0


# ---------------------------------------------------------------------------------------------
# Energy (section 2.6, equations 1-3) on a hand-computable walker
# ---------------------------------------------------------------------------------------------


def _spinner(amplitude: float, cycle: float) -> tuple[WalkerSpec, JointSpec]:
    """A 1000 kg box and a 1 kg, 0.4 m bar on a vertical-axis oscillator joint (no gravity load)."""
    base = LinkSpec("base", "box", (1.0, 1.0, 0.2), 1000.0, (0.0, 0.0, 0.11))
    arm = LinkSpec("arm", "box", (0.4, 0.05, 0.05), 1.0, (0.7, 0.0, 0.11))
    joint = JointSpec(
        "yaw", "base", "arm", (0.5, 0.0, 0.11), (0.0, 0.0, 1.0), "torso", Oscillator(amplitude, cycle, 0.0)
    )
    return WalkerSpec("spinner", (base, arm), (joint,), ("arm",)), joint


def _zero_g(duration: float):
    return config_from_dict(
        {"name": "spinner", "body": "biped", "duration_s": duration, "physics": {"gravity_m_s2": 0.0}}
    )


AMP, CYCLE = 0.5, 1.0
OMEGA = 2 * math.pi / CYCLE


@pytest.fixture(scope="module")
def spinner_runs():
    spec, joint = _spinner(AMP, CYCLE)
    inertia = spec.effective_inertia(joint)
    frames = []
    long = Episode(spec, _zero_g(12 * CYCLE)).run(
        on_frame=lambda t, w, q, dq, tau: frames.append((t, q[0], dq[0], tau[0]))
    )
    short = Episode(spec, _zero_g(4 * CYCLE)).run()
    return spec, inertia, long, short, np.array(frames)


def test_oscillator_torque_is_effective_inertia_times_angular_acceleration(spinner_runs):
    _spec, inertia, _long, _short, f = spinner_runs
    # the reduced inertia of the bar about its joint (the 1000 kg box barely moves): m (L^2/12 + (L/2)^2)
    assert inertia == pytest.approx(1.0 * (0.4**2 + 0.05**2) / 12 + 0.2**2, rel=1e-3)
    t, q, dq, tau = f.T
    assert np.abs(q - AMP * np.sin(OMEGA * t)).max() < 2 * AMP * OMEGA * 0.01  # tracks within ~1 step
    acc = np.diff(dq) / 0.01
    moving = np.abs(acc) > 0.2 * AMP * OMEGA**2
    assert np.median(tau[1:][moving] / (inertia * acc[moving])) == pytest.approx(1.0, abs=0.02)


def test_mechanical_energy_matches_the_analytic_integral(spinner_runs):
    """integral |tau dtheta| with theta = A sin(w t), tau = I theta'' is 2 I A^2 w^2 per cycle.

    Steady state (12-cycle minus 4-cycle episode, which cancels the spin-up): the discrete-time
    angle loop deviates from the continuous sinusoid by O((w dt)^2) = 0.4 % at w dt = 0.063; we allow
    2 %. Whole episode: the joint starts at rest while the command starts at velocity A w, so the
    spin-up adds about one cycle's worth (the measured ~2 I A^2 w^2); we allow 0 .. 1.5 cycles.
    """
    _spec, inertia, long, short, _f = spinner_runs
    per_cycle = 2 * inertia * AMP**2 * OMEGA**2
    assert long.terminated is None and short.terminated is None
    steady = (long.mechanical_energy_j - short.mechanical_energy_j) / 8
    assert steady == pytest.approx(per_cycle, rel=0.02)
    assert 12 * per_cycle <= long.mechanical_energy_j <= 13.5 * per_cycle
    # Table 6's angular velocity: the mean |dtheta/dt| of a sinusoid is 2 A w / pi.
    assert long.angular_velocity_rad_s == pytest.approx(2 * AMP * OMEGA / math.pi, rel=0.03)
    assert long.walking_cycle_s == CYCLE
    assert long.actuated_joints == ["yaw"]


def test_paper_energy_is_equation_2_as_documented(spinner_runs):
    _spec, _inertia, long, short, _f = spinner_runs
    for r in (long, short):
        n_cycles = r.sim_time_s / CYCLE
        assert r.energy_paper_j == pytest.approx(
            2 * math.pi * r.mechanical_energy_j / n_cycles * CYCLE, rel=1e-12
        )


def test_paper_energy_at_25_nm_is_equations_2_and_3_with_the_measured_speeds(spinner_runs):
    """With tau = 25 N m, equation 2 is 2 pi 25 (integral |dtheta| per cycle) T = 2 pi 25 (4 A) T."""
    _spec, _inertia, long, short, _f = spinner_runs
    steady = (long.energy_paper_25nm_j * 12 - short.energy_paper_25nm_j * 4) / 8  # spin-up cancels
    assert steady == pytest.approx(2 * math.pi * 25.0 * 4 * AMP * CYCLE, rel=0.02)
    n = long.sim_time_s / CYCLE
    per_cycle = long.distance_m / n
    if per_cycle > 0:
        assert long.efficiency_paper_25nm_j_per_m == pytest.approx(long.energy_paper_25nm_j / per_cycle)
    else:
        assert long.efficiency_paper_25nm_j_per_m is None


def test_paper_torque_comes_from_the_config():
    spec, _joint = _spinner(AMP, CYCLE)
    d = _zero_g(2 * CYCLE).to_dict()
    d["energy"]["paper_average_torque_nm"] = 50.0
    a = Episode(spec, _zero_g(2 * CYCLE)).run()
    b = Episode(spec, config_from_dict(d)).run()
    assert b.energy_paper_25nm_j == pytest.approx(2 * a.energy_paper_25nm_j, rel=1e-12)
    assert b.energy_paper_j == a.energy_paper_j


def test_effective_inertia_comes_from_the_mass_matrix():
    """The arm on a 1000 kg base: 1 / (M^-1)_jj is the arm's inertia about the hinge (the base barely moves)."""
    spec, joint = _spinner(AMP, CYCLE)
    world = World(spec, PhysicsConfig())
    try:
        (inertia,) = world.effective_inertias([world.joint_index[joint.name]])
    finally:
        world.close()
    arm = 1.0 * (0.4**2 + 0.05**2) / 12 + 0.2**2
    # a free base can only lower it (1 / (M^-1)_jj <= M_jj); by 0.3 % here (the base recoils a little)
    assert inertia == pytest.approx(arm, rel=1e-2) and inertia < arm


def _crawler() -> list[float]:
    """The first random exp2 genome that drags its trunk on the ground (searched at run time)."""
    rng = np.random.default_rng(11)
    config = cfg("exp2_single_actuator", termination__fall_height_ratio=0.1, termination__crawl_contact=True)
    for _ in range(200):
        loci = G.random_loci("biped_single_actuator", rng).tolist()
        if evaluate_loci(config, loci)["terminated"] == "crawled":
            return loci
    raise AssertionError("no random genome of 200 touched the ground with its trunk")


def test_crawled_when_a_trunk_link_touches_the_ground():
    loci = _crawler()
    on = cfg("exp2_single_actuator", termination__fall_height_ratio=0.1, termination__crawl_contact=True)
    off = cfg("exp2_single_actuator", termination__fall_height_ratio=0.1, termination__crawl_contact=False)
    spec = decode("biped_single_actuator", loci)
    touching: list[float] = []

    def frame(t, world, *_):
        contacts = pb.getContactPoints(world.body, world.plane, physicsClientId=world.client)
        trunk = {world.link_index[n] for n in spec.trunk_links}
        if any(p[3] in trunk for p in contacts):
            touching.append(t)

    r_on = Episode(spec, on).run()
    r_off = Episode(spec, off).run(on_frame=frame)
    assert r_on.terminated == "crawled" and r_on.fitness == -1.0
    assert r_off.terminated != "crawled" and r_off.sim_time_s > r_on.sim_time_s
    assert touching and touching[0] == pytest.approx(r_on.sim_time_s)  # the first trunk contact ends it
    assert set(spec.trunk_links) == {"hip", "lower_torso", "upper_torso"}


@pytest.mark.timeout(120)
@pytest.mark.parametrize("body", ["ppdw_quadruped", "ppdw_biped"])
def test_efficiency_and_cost_of_transport_formulas(body):
    config, loci = cfg(body), find_walker(body)
    spec = decode(body, loci)
    r = Episode(spec, config).run()
    assert r.terminated is None and r.distance_m > 0
    cycle = spec.gait.cycle_s
    assert r.walking_cycle_s == cycle == pytest.approx(spec.parameters["cycle"])
    n = r.sim_time_s / cycle
    mech = r.mechanical_energy_j
    assert mech > 0
    assert r.energy_paper_j == pytest.approx(2 * math.pi * mech / n * cycle, rel=1e-12)  # equation 2
    assert r.efficiency_paper_j_per_m == pytest.approx(
        r.energy_paper_j / (r.distance_m / n), rel=1e-12
    )  # eq. 3
    assert r.cost_of_transport == pytest.approx(mech / (20.0 * 9.8 * r.distance_m), rel=1e-12)
    assert r.actuated_joints == ["torso"]


def test_ratios_are_null_without_forward_distance_or_oscillators():
    r = evaluate_loci(cfg("exp1_biped"), LIMP_BIPED)  # no oscillators at all
    assert r["mechanical_energy_j"] == 0.0
    assert (
        r["energy_paper_j"] is None and r["walking_cycle_s"] is None and r["angular_velocity_rad_s"] is None
    )
    assert r["actuated_joints"] == []
    r = evaluate_loci(cfg("ppdw_biped"), RIGID_PPDW)
    if r["distance_m"] <= 0:
        assert r["efficiency_paper_j_per_m"] is None and r["cost_of_transport"] is None


# ---------------------------------------------------------------------------------------------
# Determinism within a process
# ---------------------------------------------------------------------------------------------


@pytest.mark.timeout(60)
def test_same_result_in_any_order_of_evaluation():
    a = (cfg("ppdw_quadruped"), PPDW_QUAD_WALKER)
    b = (cfg("exp1b_active_only"), ACTIVE_GENOME)
    ra1, rb1 = evaluate_loci(*a), evaluate_loci(*b)
    rb2, ra2 = evaluate_loci(*b), evaluate_loci(*a)
    assert ra1 == ra2 and rb1 == rb2
    assert ra1["sim_time_s"] == 10.0 and rb1["sim_time_s"] > 2.0  # long enough to diverge if not
    # another pybullet client alive in the same process changes nothing
    other = World(decode("biped", LIMP_BIPED), PhysicsConfig())
    try:
        for _ in range(10):
            other.step()
        assert evaluate_loci(*a) == ra1
    finally:
        other.close()
    assert json.loads(json.dumps(ra1)) == ra1
