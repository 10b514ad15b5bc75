"""physics.pybullet_contact (issue 22, point 5; docs/model.md, Converged physics).

pybullet drops a link's changeDynamics call that also sets base-only settings, so by default
(``root_link``) only the walker's root link gets the configured friction and ground spring-damper.
``every_link`` (the converged kit configs) gives them to every link, and the committed kit gait,
evolved in MuJoCo, then keeps 70-143 % of its MuJoCo distance in pybullet at dt and dt/2.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pybullet as pb
import pytest
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines.pybullet.world import World
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import ConfigError, config_from_dict, load_config

ROOT = Path(__file__).resolve().parents[2]
KIT_GAIT = json.loads((ROOT / "configs/kit_gait/bottle_ppdw.json").read_text())
KIT = load_config(ROOT / "configs/bottle_ppdw.yaml")


def _physics(config, **changes):
    return dataclasses.replace(config, physics=dataclasses.replace(config.physics, **changes))


def _foot_and_plane(contact: str) -> tuple[tuple, tuple]:
    config = _physics(KIT, engine="pybullet", pybullet_contact=contact)
    world = World(decode_for(config, KIT_GAIT["loci"]), config.physics)
    try:
        foot = pb.getDynamicsInfo(world.body, world.link_index["foot_l"], physicsClientId=world.client)
        plane = pb.getDynamicsInfo(world.plane, -1, physicsClientId=world.client)
        return foot, plane
    finally:
        world.close()


def test_root_link_leaves_the_other_links_at_pybullets_defaults():
    foot, plane = _foot_and_plane("root_link")
    assert foot[1] == 0.5  # URDF default friction, not the configured 0.6
    assert (foot[8], foot[9]) == (-1.0, -1.0)  # no contact damping / stiffness of its own
    assert plane[1] == pytest.approx(0.6)


def test_every_link_gives_each_contact_the_configured_ground():
    foot, plane = _foot_and_plane("every_link")
    assert foot[1] == pytest.approx(0.6)
    assert (foot[8], foot[9]) == (pytest.approx(50.0), pytest.approx(5000.0))
    assert plane[1] == 1.0  # Bullet multiplies the two frictions: the contact has 0.6


def test_the_key_round_trips_and_the_default_is_left_out():
    assert KIT.physics.pybullet_contact == "every_link"
    assert config_from_dict(KIT.to_dict()).physics.pybullet_contact == "every_link"
    paper = load_config(ROOT / "configs/exp1_biped.yaml")
    assert paper.physics.pybullet_contact == "root_link"
    assert "pybullet_contact" not in paper.to_dict()["physics"]
    bad = KIT.to_dict()
    bad["physics"]["pybullet_contact"] = "some_links"
    with pytest.raises(ConfigError, match="physics.pybullet_contact"):
        config_from_dict(bad)


def _distance(engine: str, timestep_s: float, contact: str = "every_link") -> float:
    config = _physics(KIT, engine=engine, timestep_s=timestep_s, pybullet_contact=contact)
    result = evaluate_loci(config, KIT_GAIT["loci"])
    assert result["terminated"] is None, (engine, timestep_s, result["terminated"])
    return result["distance_m"]


def test_the_kit_gait_keeps_its_distance_in_pybullet():
    """The other-engine check of point 5: pybullet at dt and dt/2 keeps 70-143 % of MuJoCo's
    distance at dt (0.746 m in 10 s); measured 0.703 and 0.820 m (root_link: 0.347, -0.049 m)."""
    mujoco = _distance("mujoco", 0.002)
    assert mujoco > 0.2
    for dt in (0.002, 0.001):
        kept = _distance("pybullet", dt) / mujoco
        assert 0.70 <= kept <= 1.43, (dt, kept)


def test_without_every_link_the_kit_gait_does_not_keep_it():
    """The same check fails with the default contact: the key is what makes it pass."""
    mujoco = _distance("mujoco", 0.002)
    kept = _distance("pybullet", 0.001, contact="root_link") / mujoco
    assert not 0.70 <= kept <= 1.43
