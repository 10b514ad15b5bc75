"""The compliant joint against physics: the analytic damped oscillator, static loads, energy.

Every run goes through ppdw_sim.joint_response.simulate_joint, in both engines (the `engine`
fixture): one pybullet link on a hinge driven by joint_model.CompliantJoints, or one MuJoCo hinge
with the walkers' stiffness/damping mapping (mujoco_world.compliant_damping); the code paths the
walkers use. The analytic checks are the same for both.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ppdw_sim.actuation.joint_model import STIFF_OMEGA_DT, CompliantJoints, regime
from ppdw_sim.description.control import Compliance
from ppdw_sim.joint_response import simulate_joint

H = 0.01
Q0 = 0.3


def analytic_angle(k: float, c: float, inertia: float, t: np.ndarray) -> np.ndarray:
    """Underdamped q(t) released at Q0 from rest: Q0 e^(-s t) (cos wd t + s / wd sin wd t)."""
    s = c / (2.0 * inertia)
    wd = math.sqrt(k / inertia - s * s)
    return Q0 * np.exp(-s * t) * (np.cos(wd * t) + s / wd * np.sin(wd * t))


@pytest.fixture(params=["pybullet", "mujoco"])
def engine(request) -> str:
    """The physics engine a test runs in."""
    return request.param


def run(k: float, c: float, inertia: float, duration: float = 3.0, **kw):
    r = simulate_joint(k, c, inertia, kw.pop("angle0", Q0), duration, **kw)
    return np.array(r.t_s), np.array(r.angle_rad), np.array(r.velocity_rad_s), r


# Resolved cases (omega dt <= 0.5), light damping, at least two periods in 3 s; the issue's case first.
RESOLVED = [
    (50.0, 0.01, 0.053),
    (50.0, 0.1, 0.053),
    (10.0, 0.01, 0.053),
    (1.0, 0.001, 0.005),
    (10.0, 0.01, 0.005),
    (200.0, 0.1, 0.3),
    (1000.0, 1.0, 1.0),
    (20.0, 0.01, 0.3),
]


@pytest.mark.parametrize(("k", "c", "inertia"), RESOLVED)
def test_resolved_joint_is_the_analytic_damped_oscillator(k, c, inertia, engine):
    assert math.sqrt(k / inertia) * H <= 0.5
    t, q, _v, r = run(k, c, inertia, engine=engine)
    assert r.regime == "resolved" and r.inertia_kg_m2 == pytest.approx(inertia, rel=1e-9)
    ref = analytic_angle(k, c, inertia, t)

    # period from the zero crossings (linear interpolation)
    def crossings(x):
        i = np.nonzero(np.sign(x[1:]) != np.sign(x[:-1]))[0]
        return t[i] + (t[i + 1] - t[i]) * x[i] / (x[i] - x[i + 1])

    zc, zr = crossings(q), crossings(ref)
    assert len(zr) >= 4
    period, period_ref = 2 * np.mean(np.diff(zc)), 2 * np.mean(np.diff(zr))
    assert period == pytest.approx(period_ref, rel=0.03)
    # amplitude envelope over the last period before 3 s
    last = t >= t[-1] - period_ref
    assert np.abs(q[last]).max() == pytest.approx(np.abs(ref[last]).max(), rel=0.15)


def test_the_issue_case_keeps_the_physical_amplitude(engine):
    """k 50, c 0.01, I 0.053, 0.3 rad: the old velocity-motor model kept 8 % after 3 s."""
    t, q, _v, _r = run(50.0, 0.01, 0.053, engine=engine)
    envelope = Q0 * math.exp(-0.01 / (2 * 0.053) * 3.0)  # e^(-c t / 2I): 75 % of Q0
    assert np.abs(q[t >= 2.8]).max() == pytest.approx(envelope, rel=0.05)


@pytest.mark.parametrize("k", [1.0, 10.0, 100.0, 1e3, 1e4])
@pytest.mark.parametrize("inertia", [0.005, 0.05, 0.5])
def test_constant_load_settles_at_load_over_k(k, inertia, engine):
    load = 2.0
    c = 2.0 * math.sqrt(k * inertia)  # critically damped: settles within the run
    t, q, _v, r = run(k, c, inertia, duration=20.0, angle0=0.0, load_nm=load, engine=engine)
    assert q[-1] == pytest.approx(load / k, rel=0.05)
    assert np.abs(q[t >= 18.0] - load / k).max() <= 0.05 * load / k
    assert r.regime in ("resolved", "viscous", "stiff")


@pytest.mark.parametrize("c", [1.0, 100.0, 1e4])
def test_loaded_damper_creeps_at_load_over_c(c, engine):
    """A loaded viscous joint moves at L / c, also where c h / I >> 1 (it neither collapses nor freezes)."""
    load, inertia = 2.0, 0.05
    t, q, v, r = run(0.0, c, inertia, duration=2.0, angle0=0.0, load_nm=load, engine=engine)
    assert r.regime == ("viscous" if c * H / inertia >= 1 else "resolved")
    assert v[-1] == pytest.approx(load / c, rel=0.02)


GRID_KC = [1e-2, 1.0, 100.0, 1e4]
GRID_I = [0.001, 0.05, 1.0]  # the walkers' effective joint inertias lie within this range


@pytest.mark.parametrize("inertia", GRID_I)
@pytest.mark.parametrize("k", GRID_KC)
@pytest.mark.parametrize("c", GRID_KC)
def test_a_passive_joint_never_gains_energy(k, c, inertia, engine):
    t, q, v, r = run(k, c, inertia, duration=2.0, engine=engine)
    assert np.isfinite(q).all() and np.isfinite(v).all()
    if r.regime == "resolved":
        # symplectic Euler conserves H = I v^2/2 + k q^2/2 - h k q v/2 exactly; damping only lowers it
        energy = 0.5 * inertia * v**2 + 0.5 * k * q**2 - 0.5 * H * k * q * v
    else:
        energy = 0.5 * inertia * v**2 + 0.5 * k * q**2
    tol = energy[0] * 1e-9 + 1e-15
    assert energy.max() <= energy[0] + tol, f"above its start ({r.regime})"
    # no growth between any two instants beyond the damper's step timing (1e-3 of the start)
    growth = energy - np.minimum.accumulate(energy)
    assert growth.max() <= 1e-3 * energy[0] + tol, f"gains energy ({r.regime})"
    assert energy[-1] <= energy[0] * (1 - 1e-4) or c * 2.0 / inertia < 1e-3 or k == 1e-2
    assert np.abs(q).max() <= Q0 * (1 + 1e-9)


@pytest.mark.parametrize(("k", "c"), [(1e4, 1e-2), (1e3, 1.0), (1e4, 1e4), (1.0, 1e4)])
def test_unresolved_joints_are_stiff_or_locked_and_deterministic(k, c, engine):
    inertia = 0.005
    t, q, v, r = run(k, c, inertia, duration=1.0, engine=engine)
    assert r.regime in ("stiff", "viscous")
    again = run(k, c, inertia, duration=1.0, engine=engine)
    assert np.array_equal(q, again[1]) and np.array_equal(v, again[2])
    if c * c < 4 * k * inertia * 100:  # stiff, not strongly overdamped: back at rest within steps
        assert r.regime == "stiff" and np.abs(q[t >= 0.2]).max() < 0.01 * Q0
    else:  # overdamped: creeps home along the physical slow mode e^(-k t / c) (locked when k / c -> 0)
        slow = Q0 * np.exp(-k * t / c)
        assert np.abs(q - slow).max() < 0.05 * Q0


@pytest.mark.parametrize(("c", "inertia"), [(0.01, 0.05), (0.05, 0.05), (0.1, 0.5), (0.002, 0.001)])
def test_damper_decays_as_exp_minus_c_t_over_i(c, inertia, engine):
    t, _q, v, _r = run(
        1e-6, c, inertia, duration=3.0 * inertia / c, angle0=0.0, velocity0_rad_s=1.0, engine=engine
    )
    ref = np.exp(-c * t / inertia)
    assert np.abs(v - ref).max() < 0.02


def test_regimes_follow_omega_dt_and_c_dt_over_i():
    assert regime(Compliance(50.0, 0.01), 0.053, H).label == "resolved"
    k_edge = (STIFF_OMEGA_DT / H) ** 2 * 0.05
    assert regime(Compliance(k_edge * 0.99, 0.01), 0.05, H).label == "resolved"
    assert regime(Compliance(k_edge * 1.01, 0.01), 0.05, H).label == "stiff"
    assert regime(Compliance(1.0, 10.0), 0.05, H).label == "viscous"
    with pytest.raises(ValueError, match="inertia"):
        regime(Compliance(1.0, 1.0), 0.0, H)


def test_joint_model_commands_are_the_documented_forms():
    joints = CompliantJoints([Compliance(10.0, 0.1), Compliance(1e4, 1.0)], [0.05, 0.05], H)
    torques, targets, limits = joints.commands([0.2, 0.1], [1.0, -0.5], [0.0, 0.0])
    # resolved: explicit spring torque, damper as a brake toward 0 with the implicit damper force
    assert torques[0] == pytest.approx(-2.0) and targets[0] == 0.0
    v_free = 1.0 + H * (-2.0) / 0.05
    assert limits[0] == pytest.approx(0.1 * abs(v_free) / (1 + 0.1 * H / 0.05))
    # stiff: implicit Euler target velocity, limited by the spring-damper force at the new state
    v_next = (0.05 * -0.5 - H * 1e4 * 0.1) / (0.05 + H * 1.0 + H * H * 1e4)
    assert torques[1] == 0.0 and targets[1] == pytest.approx(v_next)
    assert limits[1] == pytest.approx(abs(1e4 * (0.1 + H * v_next) + 1.0 * v_next))
    with pytest.raises(ValueError):
        CompliantJoints([Compliance(1.0, 1.0)], [0.05, 0.05], H)


@pytest.mark.parametrize(
    ("kw", "match"),
    [({"inertia_kg_m2": 0.0}, "inertia"), ({"elasticity": -1.0}, "elasticity"), ({"duration_s": 0.0}, "duration"),
     ({"viscosity": float("nan")}, "viscosity"), ({"timestep_s": 0.5}, "timestep"), ({"engine": "ode"}, "engine")],
)  # fmt: skip
def test_bad_arguments_are_refused_by_name(kw, match):
    args = {"elasticity": 1.0, "viscosity": 1.0, "inertia_kg_m2": 0.05, "angle0_rad": 0.1, "duration_s": 1.0}
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        simulate_joint(**args)
