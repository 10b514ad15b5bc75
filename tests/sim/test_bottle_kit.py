"""The bottle kit as bodies (issue 11, section 1): configs, the servo's travel, masses, the bodies.

Pure tests (no physics world): config blocks and their checks, the amplitude bound for every
decodable genome, the parts' masses. The servo's physics is in test_servo_model.py.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from ppdw_sim.description import genome as G
from ppdw_sim.description.control import Oscillator
from ppdw_sim.description.families import decode, decode_for
from ppdw_sim.experiment.config import ConfigError, config_from_dict, load_config

pytestmark = pytest.mark.timeout(120)

REPO = Path(__file__).resolve().parents[2]
BOTTLES = ("bottle_ppdw", "bottle_ppdw_quadruped")


def raw(name: str) -> dict:
    return yaml.safe_load((REPO / "configs" / f"{name}.yaml").read_text())


@pytest.mark.parametrize("name", BOTTLES)
def test_servo_datasheet_flows_into_the_joint_limits(name):
    c = load_config(REPO / "configs" / f"{name}.yaml")
    a = c.actuator
    assert a.model == "TowerPro MG996R"
    # 9.4 kgf cm and 0.17 s / 60 deg at 4.8 V (the datasheet numbers the config cites)
    assert a.stall_torque_nm == pytest.approx(9.4 * 9.80665e-2, rel=1e-3)
    assert a.no_load_speed_rad_s == pytest.approx(math.radians(60) / 0.17, rel=1e-3)
    assert c.physics.oscillator_torque_limit_nm == a.stall_torque_nm
    assert c.physics.oscillator_speed_limit_rad_s == a.no_load_speed_rad_s
    assert a.amplitude_max_rad < a.travel_rad
    assert config_from_dict(c.to_dict()) == c


def test_a_derated_servo_is_accepted_and_a_stronger_one_refused():
    d = raw("bottle_ppdw")
    d["physics"]["oscillator_torque_limit_nm"] = 0.8 * d["actuator"]["stall_torque_nm"]  # -20 %
    assert config_from_dict(d).physics.oscillator_torque_limit_nm == pytest.approx(0.7376)
    d["physics"]["oscillator_torque_limit_nm"] = 1.01 * d["actuator"]["stall_torque_nm"]
    with pytest.raises(ConfigError, match="oscillator_torque_limit_nm: with an actuator, at most"):
        config_from_dict(d)
    d = raw("bottle_ppdw")
    d["physics"]["oscillator_speed_limit_rad_s"] = 7.0
    with pytest.raises(ConfigError, match="oscillator_speed_limit_rad_s"):
        config_from_dict(d)


@pytest.mark.parametrize(
    ("path", "value", "match"),
    [
        ("actuator.amplitude_max_rad", 0.8, "amplitude_max_rad must be < actuator.travel_rad"),
        ("actuator.stall_torque_nm", 0.0, "actuator.stall_torque_nm"),
        ("actuator.response_time_s", -0.01, "actuator.response_time_s"),
        ("actuator.deadband_rad", -0.1, "actuator.deadband_rad"),
        ("kit.bottle_length_m", 0.15, "kit.bottle_length_m"),
        ("kit.battery_length_m", 0.09, "kit.battery_length_m"),
        ("kit.bottle_mass_kg", 0.0, "kit.bottle_mass_kg"),
    ],
)
def test_bad_kit_numbers_are_refused_naming_the_key(path, value, match):
    d = raw("bottle_ppdw")
    block, key = path.split(".")
    d[block][key] = value
    with pytest.raises(ConfigError, match=match):
        config_from_dict(d)


def test_a_bottle_body_needs_its_actuator_and_kit():
    d = raw("bottle_ppdw")
    del d["actuator"]
    with pytest.raises(ConfigError, match="needs an actuator block"):
        config_from_dict(d)
    d = raw("bottle_ppdw")
    del d["kit"]
    with pytest.raises(ConfigError, match="kit.bottle_diameter_m"):
        config_from_dict(d)
    with pytest.raises(ValueError, match="kit and actuator"):
        decode("bottle_ppdw", [0.0] * G.genome_length("bottle_ppdw"))


@pytest.mark.parametrize("name", [*BOTTLES, "ppdw_biped_servo"])
def test_no_decodable_genome_leaves_the_servo_travel(name):
    """Property: over random loci (and the extremes) every amplitude and every gait sample stays
    within amplitude_max_rad < travel_rad, i.e. strictly inside the bridge's min_us/max_us."""
    if name == "ppdw_biped_servo":  # any family with a servo gets the bound
        d = raw("ppdw_biped")
        d["actuator"] = copy.deepcopy(raw("bottle_ppdw")["actuator"])
        del d["physics"]["oscillator_torque_limit_nm"]  # 100 N m: not this servo's
        config = config_from_dict(d)
    else:
        config = load_config(REPO / "configs" / f"{name}.yaml")
    a = config.actuator
    n = G.genome_length(config.body)
    rng = np.random.default_rng(11)
    genomes = [G.random_loci(config.body, rng) for _ in range(500)] + [np.ones(n), -np.ones(n)]
    top = 0.0
    for loci in genomes:
        spec = decode_for(config, loci.tolist())
        oscs = [j.controller for j in spec.movable_joints if isinstance(j.controller, Oscillator)]
        assert oscs
        for o in oscs:
            assert 0.0 <= o.amplitude_rad <= a.amplitude_max_rad
            top = max(top, o.amplitude_rad)
        t = np.linspace(0.0, spec.gait.cycle_s, 97)
        samples = np.array([list(spec.gait.targets_rad(float(x)).values()) for x in t])
        us = a.center_us + a.us_per_rad * samples
        lo, hi = a.center_us - a.us_per_rad * a.travel_rad, a.center_us + a.us_per_rad * a.travel_rad
        assert (us > lo).all() and (us < hi).all()
    assert top == pytest.approx(a.amplitude_max_rad)  # the locus +1 reaches the bound


def _parts(c, name: str) -> float:
    """The kit's parts of each body, added up here from the config (the spec's masses must match)."""
    k, s = c.kit, c.actuator
    holder = k.bottle_mass_kg + s.mass_kg + k.board_mass_kg + k.glue_per_joint_kg
    body = holder + k.bottle_mass_kg + k.glue_per_joint_kg + k.battery_mass_kg
    return body


@pytest.mark.parametrize("name", BOTTLES)
def test_masses_are_the_kits_parts(name):
    c = load_config(REPO / "configs" / f"{name}.yaml")
    k = c.kit
    legs = 2 if name == "bottle_ppdw" else 4
    for seed in range(5):
        loci = G.random_loci(c.body, np.random.default_rng(seed)).tolist()
        spec = decode_for(c, loci)
        p = spec.parameters
        leg = k.bottle_mass_kg * p["leg.length_m"] / k.bottle_length_m + k.glue_per_joint_kg
        foot = p["foot.length_m"] * p["foot.width_m"] * k.foot_areal_density_kg_m2 + k.glue_per_joint_kg
        assert spec.total_mass_kg == pytest.approx(_parts(c, name) + legs * (leg + foot), rel=1e-12)
        assert 0.2 < spec.total_mass_kg < 1.0  # the kit's scale, not the paper's 20 kg
        assert spec.link("battery").mass_kg == k.battery_mass_kg
        lowest = min(float(lk.corners()[:, 2].min()) for lk in spec.links)
        assert lowest == pytest.approx(0.0, abs=1e-12)
        for foot in spec.feet:  # it stands on its soles, glued flat under the (pitched) legs
            assert float(spec.link(foot).corners()[:, 2].min()) == pytest.approx(0.0, abs=1e-12)
        assert spec.actuated_joints == ["torso"]
        assert len(spec.compliant_joints) == legs


def test_biped_geometry_follows_the_genes():
    c = load_config(REPO / "configs" / "bottle_ppdw.yaml")
    names = [g.name for g in G.gene_table("bottle_ppdw")]
    loci = [0.0] * len(names)
    loci[names.index("leg.length_m")] = 1.0  # the longest leg: 0.20 m
    loci[names.index("leg.pitch")] = 0.0
    loci[names.index("battery.position_m")] = -1.0  # lowest: 0.03 m above the servo axis
    spec = decode_for(c, loci)
    assert spec.link("leg_l").size_m[2] == pytest.approx(0.20)
    torso_joint = next(j for j in spec.joints if j.name == "torso")
    assert spec.link("battery").center_m[2] - torso_joint.point_m[2] == pytest.approx(0.03)
    # the soles are under the legs; the pelvis is a bottle lying across: the legs sit under its ends
    hip = next(j for j in spec.joints if j.name == "hip_l")
    assert hip.point_m[1] == pytest.approx(c.kit.bottle_length_m / 2 - c.kit.bottle_diameter_m / 2)
    assert spec.link("foot_l").center_m[2] == pytest.approx(c.kit.foot_thickness_m / 2)
