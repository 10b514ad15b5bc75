"""Every body family builds, its URDF parses and loads in pybullet, it starts on the ground, and it
stands or falls plausibly; compliant joints stay finite and hold loads over the paper's whole
elasticity/viscosity range (1e-2 .. 1e4, section 2.5 / Table 3).
"""

from __future__ import annotations

import itertools
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
from ppdw_sim.description import genome as G
from ppdw_sim.description.body import JointSpec, LinkSpec, WalkerSpec
from ppdw_sim.description.control import Compliance
from ppdw_sim.description.families import decode
from ppdw_sim.description.urdf import to_urdf
from ppdw_sim.engines.pybullet.world import World
from ppdw_sim.experiment.config import PhysicsConfig, config_from_dict, load_config
from ppdw_sim.simulation import Episode
from sim_fixtures import BODY_CONFIGS as CONFIGS
from sim_fixtures import named_loci

pytestmark = pytest.mark.timeout(120)

REPO = Path(__file__).resolve().parents[2]
# (links, revolute joints): Tables 4-5 for the bipeds (9 links, 8 DOF); section 5 for the others.
COUNTS = {
    "biped": (9, 8),
    "biped_single_actuator": (9, 8),
    "biped_active": (9, 8),
    "quadruped": (10, 9),
    "ppdw_biped": (6, 3),
    "ppdw_quadruped": (10, 5),
}
MAX_PLAUSIBLE_RATE = 100.0  # rad/s; a 20 kg walker falling from ~1 m reaches ~4.4 m/s: ~44 rad/s on 0.1 m


def config(body: str, **overrides):
    cfg = load_config(REPO / "configs" / f"{CONFIGS[body]}.yaml")
    d = cfg.to_dict()
    for key, value in overrides.items():
        section, _, name = key.rpartition("__")
        (d[section] if section else d)[name] = value
    return config_from_dict(d)


def rand(body, seed):
    return G.random_loci(body, np.random.default_rng(seed)).tolist()


# ---------------------------------------------------------------------------------------------
# URDF and pybullet loading
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("body", list(COUNTS))
@pytest.mark.parametrize("seed", [0, 1])
def test_urdf_parses_with_the_right_links_and_joints(body, seed):
    spec = decode(body, rand(body, seed))
    n_links, n_rev = COUNTS[body]
    assert len(spec.links) == n_links and len(spec.movable_joints) == n_rev
    robot = ET.fromstring(to_urdf(spec))
    assert robot.tag == "robot" and robot.get("name")
    links = robot.findall("link")
    joints = robot.findall("joint")
    assert len(links) == n_links
    assert len(joints) == n_links - 1  # a tree
    assert sum(j.get("type") == "revolute" for j in joints) == n_rev
    assert all(j.get("type") in ("revolute", "fixed") for j in joints)
    names = {lk.get("name") for lk in links}
    children = [j.find("child").get("link") for j in joints]
    assert len(set(children)) == len(children)
    assert names - set(children) == {spec.root.name}
    for j in joints:
        assert j.find("parent").get("link") in names
        if j.get("type") == "revolute":
            axis = np.array([float(x) for x in j.find("axis").get("xyz").split()])
            assert np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-9)
    for lk in links:
        inertial = lk.find("inertial")
        assert float(inertial.find("mass").get("value")) > 0
        inertia = inertial.find("inertia")
        for key in ("ixx", "iyy", "izz"):
            assert float(inertia.get(key)) > 0
        assert lk.find("visual/geometry") is not None and lk.find("collision/geometry") is not None


@pytest.mark.parametrize("body", list(COUNTS))
@pytest.mark.parametrize("seed", [0, 1])
def test_loads_in_pybullet_as_specified_and_touches_the_ground(body, seed):
    spec = decode(body, rand(body, seed))
    n_links, n_rev = COUNTS[body]
    lowest = min(float(lk.corners()[:, 2].min()) for lk in spec.links)
    assert lowest == pytest.approx(0.0, abs=1e-9), "the walker must start touching the ground"
    world = World(spec, PhysicsConfig())
    try:
        c = world.client
        assert pb.getNumJoints(world.body, physicsClientId=c) == n_links - 1
        assert sorted(world.joint_index) == sorted(j.name for j in spec.movable_joints)
        assert len(world.link_index) == n_links
        centres = np.array([spec.link(name).center_m for name in world.link_index])
        assert np.abs(world.link_com_positions() - centres).max() < 1e-9
        for name, i in world.link_index.items():
            assert pb.getDynamicsInfo(world.body, i, physicsClientId=c)[0] == pytest.approx(
                spec.link(name).mass_kg, rel=1e-9
            )
        for name, (pos, _orn) in world.link_frame_poses().items():
            assert np.abs(np.array(pos) - spec.frame_origin(name)).max() < 1e-6
        world.step()
        contacts = pb.getContactPoints(world.body, world.plane, physicsClientId=c)
        assert contacts, "no ground contact after the first step"
        assert min(cp[8] for cp in contacts) > -0.01  # touching, not buried
    finally:
        world.close()


# ---------------------------------------------------------------------------------------------
# Standing and falling
# ---------------------------------------------------------------------------------------------

LIMP = {"actuated": -1.0, "elasticity": -1.0, "viscosity": -1.0, "amplitude": -1.0}  # 1e-2, 1e-2


@pytest.mark.parametrize("viscosity_locus", [-1.0, 1.0], ids=["c=1e-2", "c=1e4"])
def test_very_stiff_biped_with_zero_amplitude_stays_up(viscosity_locus):
    """All joints compliant at elasticity 1e4 N m/rad and no motion: nothing moves, so "stuck"."""
    loci = named_loci(
        "biped", suffix={"actuated": -1.0, "elasticity": 1.0, "viscosity": viscosity_locus, "amplitude": -1.0}
    )
    spec = decode("biped", loci)
    assert len(spec.compliant_joints) == 8
    r = Episode(spec, config("biped")).run()
    assert r.terminated == "stuck", r
    assert r.fitness == -1.0


def test_stiff_ppdw_biped_with_zero_amplitude_stays_up():
    loci = named_loci(
        "ppdw_biped", exact={"hip.elasticity": 1.0, "hip.viscosity": 1.0, "torso.amplitude": -1.0}
    )
    r = Episode(decode("ppdw_biped", loci), config("ppdw_biped")).run()
    assert r.terminated == "stuck", r


def test_active_only_biped_with_zero_amplitude_holds_its_pose():
    loci = named_loci("biped_active", suffix={"amplitude": -1.0})
    r = Episode(decode("biped_active", loci), config("biped_active")).run()
    assert r.terminated == "stuck", r


@pytest.mark.parametrize("pitch", [0.0, 0.5])
def test_limp_biped_falls(pitch):
    loci = named_loci("biped", suffix=LIMP, exact={"thigh.pitch": pitch})
    r = Episode(decode("biped", loci), config("biped")).run()
    assert r.terminated in ("fell", "crawled"), r  # collapsing, the trunk usually touches first
    assert r.fitness == -1.0
    assert r.sim_time_s < 3.0


# ---------------------------------------------------------------------------------------------
# Stiffness extremes and static loads
# ---------------------------------------------------------------------------------------------


@pytest.mark.timeout(60)
@pytest.mark.parametrize("geometry", ["zero", "random"])
@pytest.mark.parametrize(
    ("k", "c"), list(itertools.product([-1.0, 1.0], repeat=2)), ids=lambda v: {-1.0: "1e-2", 1.0: "1e4"}[v]
)
def test_stiffness_extremes_stay_finite(k, c, geometry):
    """Elasticity and viscosity at 1e-2 and 1e4 (all 8 joints compliant): finite, never 'unstable'."""
    base = [0.0] * G.genome_length("biped") if geometry == "zero" else rand("biped", 11)
    names = [g.name for g in G.gene_table("biped")]
    loci = list(base)
    for i, name in enumerate(names):
        for suf, v in (("actuated", -1.0), ("elasticity", k), ("viscosity", c)):
            if name.endswith("." + suf):
                loci[i] = v
    spec = decode("biped", loci)
    assert len(spec.compliant_joints) == 8
    peak = [0.0]

    def frame(t, world, q, dq, tau):
        assert np.all(np.isfinite(q)) and np.all(np.isfinite(dq))
        peak[0] = max(peak[0], float(np.abs(dq).max()))

    r = Episode(spec, config("biped", duration_s=3.0)).run(on_frame=frame)
    assert r.terminated != "unstable"
    d = r.to_dict()
    for key in ("fitness", "distance_m", "mechanical_energy_j", "sim_time_s"):
        assert d[key] is not None and math.isfinite(d[key]), (key, d)
    assert peak[0] < MAX_PLAUSIBLE_RATE, f"joint rate {peak[0]} rad/s is not physical"


def _lever(k: float, c: float, mass: float = 1.0, length: float = 0.4) -> WalkerSpec:
    """A 20 kg box on the ground with a horizontal 1 kg lever on a compliant pitch joint at its top edge."""
    base = LinkSpec("base", "box", (1.0, 1.0, 0.2), 20.0, (0.0, 0.0, 0.1))
    arm = LinkSpec("arm", "box", (length, 0.05, 0.05), mass, (0.5 + length / 2, 0.0, 0.3))
    joint = JointSpec("pitch", "base", "arm", (0.5, 0.0, 0.3), (0.0, 1.0, 0.0), "knee", Compliance(k, c))
    return WalkerSpec("lever", (base, arm), (joint,), ("arm",))


@pytest.mark.parametrize(("k", "c"), [(1e4, 1e-2), (1e4, 1e2), (1e4, 1e4), (1e2, 1e-2), (1e2, 1.0)])
def test_compliant_joint_holds_a_static_load_at_m_g_l_over_k(k, c):
    """A spring of elasticity k under the constant gravity moment m g l/2 settles about q = m g l / (2 k).

    Lightly damped springs keep oscillating about that angle (they start at 0), so the check is on
    the mean over the last second. A joint that claims 1e4 N m/rad must not sag like a 1 N m/rad
    one: where the time step cannot resolve the spring (k = 1e4) the mean deflection stays within a
    few times the ideal 2e-4 rad, and a damper too viscous to resolve (c >> I/dt) locks the joint.
    """
    spec = _lever(k, c)
    cfg = config_from_dict(
        {
            "name": "lever",
            "body": "biped",
            "duration_s": 3.0,
            "termination": {"stuck_window_s": 100.0, "fall_height_ratio": 0.01},
        }
    )
    samples: list[tuple[float, float]] = []
    r = Episode(spec, cfg).run(
        on_frame=lambda t, w, q, dq, tau: samples.append((t, float(q[0]))), frame_every=1
    )
    assert r.terminated is None and samples[-1][0] == pytest.approx(3.0)
    expected = 1.0 * cfg.physics.gravity_m_s2 * 0.2 / k
    mean = float(np.mean([abs(q) for t, q in samples if t >= 2.0]))
    if k <= 100.0:
        assert mean == pytest.approx(expected, rel=0.15), (
            f"k={k} c={c}: mean deflection {mean:.3g}, spring {expected:.3g}"
        )
    else:
        assert mean <= 15 * expected, (
            f"k={k} c={c}: mean deflection {mean:.3g} rad sags far beyond {expected:.3g}"
        )


def test_compliant_joint_torque_is_reported_as_effort():
    """joint_states efforts (the on_frame tau) of a compliant joint are the spring torque it applies."""
    spec = _lever(1e2, 1.0)
    cfg = config_from_dict(
        {
            "name": "lever",
            "body": "biped",
            "duration_s": 2.0,
            "termination": {"stuck_window_s": 100.0, "fall_height_ratio": 0.01},
        }
    )
    last = {}
    Episode(spec, cfg).run(on_frame=lambda t, w, q, dq, tau: last.update(tau=float(tau[0])), frame_every=10)
    load = 1.0 * cfg.physics.gravity_m_s2 * 0.2  # the spring holds the lever: |tau| = m g l/2
    assert abs(last["tau"]) == pytest.approx(load, rel=0.2), last
