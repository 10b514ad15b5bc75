"""Experiment configs: validation names the offending key; every experiment YAML in configs/ loads."""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path

import pytest
import yaml
from ppdw_sim.description.genome import GENE_TABLES
from ppdw_sim.experiment.config import BODIES, PAPER_PHYSICS, ConfigError, config_from_dict, load_config

pytestmark = pytest.mark.timeout(120)

REPO = Path(__file__).resolve().parents[2]
EXPERIMENT_FILES = sorted(
    p for p in (REPO / "configs").glob("*.yaml") if "body" in (yaml.safe_load(p.read_text()) or {})
)
PAPER_FILES = (
    "exp1_biped",
    "exp1b_active_only",
    "exp2_single_actuator",
    "quadruped",
    "ppdw_biped",
    "ppdw_quadruped",
)
BASE = {"name": "t", "body": "biped"}


def with_(path: str, value):
    d = copy.deepcopy(BASE)
    *parents, leaf = path.split(".")
    node = d
    for p in parents:
        node = node.setdefault(p, {})
    node[leaf] = value
    return d


def test_there_are_experiment_configs():
    assert len(EXPERIMENT_FILES) >= 6
    assert {load_config(p).body for p in EXPERIMENT_FILES} >= set(BODIES)


@pytest.mark.parametrize("path", EXPERIMENT_FILES, ids=lambda p: p.name)
def test_every_experiment_config_loads(path):
    c = load_config(path)
    assert c.body in GENE_TABLES
    assert c.source_path == str(path)
    assert config_from_dict(c.to_dict()) == c  # round trip


@pytest.mark.parametrize("name", PAPER_FILES)
def test_paper_experiment_configs_use_the_paper_settings(name):
    c = load_config(REPO / "configs" / f"{name}.yaml")
    # section 2.1 of the paper
    assert c.physics.timestep_s == 0.01
    assert c.physics.gravity_m_s2 == 9.8
    assert c.physics.friction == 1.0
    assert c.physics.contact_stiffness_n_m == 5000.0
    assert c.physics.contact_damping_n_s_m == 3000.0
    # section 2.2: COG "drops 90% below the initial height" (our reading: below 10 % of it) and no
    # crawling (a trunk link on the ground), 0.005 m foot motion, fitness -1.0, 6 to 10 s
    assert c.termination.fall_height_ratio == 0.1
    assert c.termination.crawl_contact is True
    assert c.termination.stuck_distance_m == 0.005
    assert c.termination.fitness_on_termination == -1.0
    assert 6.0 <= c.duration_s <= 10.0


@pytest.mark.parametrize("path", EXPERIMENT_FILES, ids=lambda p: p.name)
def test_every_config_says_its_physics_mode_truthfully(path):
    """physics.mode: paper stands for the paper's dt and ground; anything else must say converged."""
    c = load_config(path)
    paper = {k: getattr(c.physics, k) for k in PAPER_PHYSICS} == PAPER_PHYSICS
    assert c.physics.mode == ("paper" if paper else "converged"), c.physics_summary()
    assert c.physics.mode in c.physics_summary() and c.physics.engine in c.physics_summary()
    if c.physics.mode == "paper":
        assert "mode" not in c.to_dict()["physics"]  # the default: stored run configs as before


def test_paper_experiment_durations_and_ga_sizes():
    exp1 = load_config(REPO / "configs" / "exp1_biped.yaml")
    exp2 = load_config(REPO / "configs" / "exp2_single_actuator.yaml")
    assert (exp1.body, exp1.duration_s) == ("biped", 10.0)
    assert (exp2.body, exp2.duration_s) == ("biped_single_actuator", 6.0)
    assert (exp1.ga.population, exp1.ga.generations, exp1.ga.seeds) == (200, 200, 30)  # Fig. 4
    assert (exp2.ga.population, exp2.ga.generations, exp2.ga.seeds) == (100, 100, 100)  # section 4
    assert load_config(REPO / "configs" / "exp1b_active_only.yaml").body == "biped_active"


@pytest.mark.parametrize(
    ("data", "key"),
    [
        ({**BASE, "bogus": 1}, "bogus"),
        (with_("physics.warp_factor", 9), "warp_factor"),
        (with_("termination.fall_ratio", 0.9), "fall_ratio"),
        (with_("ga.elite", 3), "elite"),
    ],
)
def test_unknown_keys_are_refused_naming_the_key(data, key):
    with pytest.raises(ConfigError, match=key):
        config_from_dict(data)


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("duration_s", "ten"),
        ("duration_s", True),
        ("duration_s", None),
        ("duration_s", float("nan")),
        ("total_mass_kg", [20]),
        ("physics.timestep_s", "0.01"),
        ("physics.solver_iterations", 1.5),
        ("physics.solver_iterations", True),
        ("termination.fall_height_ratio", float("inf")),
        ("ga.population", 100.0),
        ("name", 3),
        ("body", None),
        ("physics", 5),
        ("termination", [0.9]),
    ],
)
def test_wrong_types_are_refused_naming_the_key(path, value):
    with pytest.raises(ConfigError, match=path.split(".")[-1]):
        config_from_dict(with_(path, value))


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("body", "hexapod"),
        ("name", ""),
        ("duration_s", 0.0),
        ("duration_s", -6.0),
        ("total_mass_kg", 0.0),
        ("physics.timestep_s", 0.0),
        ("physics.timestep_s", 0.1),
        ("physics.gravity_m_s2", -9.8),
        ("physics.friction", -1.0),
        ("physics.contact_stiffness_n_m", 0.0),
        ("physics.oscillator_torque_limit_nm", 0.0),
        ("physics.solver_iterations", 0),
        ("termination.fall_height_ratio", 1.0),
        ("termination.fall_height_ratio", 0.0),
        ("termination.stuck_distance_m", -0.005),
        ("termination.stuck_window_s", 0.0),
        ("ga.population", 1),
        ("ga.generations", 0),
        ("ga.seeds", 0),
        ("ga.crossover_rate", 1.5),
        ("ga.mutation_rate", -0.1),
    ],
)
def test_out_of_range_values_are_refused_naming_the_key(path, value):
    with pytest.raises(ConfigError, match=path.split(".")[-1]):
        config_from_dict(with_(path, value))


@pytest.mark.parametrize("key", ["name", "body"])
def test_required_keys(key):
    d = dict(BASE)
    del d[key]
    with pytest.raises(ConfigError, match=key):
        config_from_dict(d)


def test_load_config_errors_name_the_file_and_the_key(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("name: x\nbody: biped\nphysics:\n  timestep: 0.01\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml.*timestep"):
        load_config(p)
    p.write_text("name: x\nbody: [unclosed\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml"):
        load_config(p)
    p.write_text("- a list\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml"):
        load_config(p)
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "missing.yaml")


def test_integers_are_accepted_for_floats_and_overrides_validate():
    c = config_from_dict({**BASE, "duration_s": 6, "physics": {"gravity_m_s2": 0}})
    assert c.duration_s == 6.0 and isinstance(c.duration_s, float)
    assert c.physics.gravity_m_s2 == 0.0
    assert c.with_overrides(duration_s=2.0, population=4).duration_s == 2.0
    with pytest.raises(ConfigError, match="population"):
        c.with_overrides(population=1)


def test_top_level_error_messages_start_with_the_key():
    with pytest.raises(ConfigError) as err:
        config_from_dict({**BASE, "bogus": 1})
    assert not str(err.value).startswith(":"), str(err.value)
    assert "bogus" in str(err.value)


CONVERGED_REPLICATIONS = {  # converged config: (its paper-mode counterpart, seeds, generations, population)
    "replicate_exp2_converged": ("replicate_exp2", 30, 100, 100),  # issue 24: the paper's per-seed budget
    "replicate_exp1_converged": ("replicate_exp1", 30, 100, 50),
    "replicate_exp1b_active_converged": ("replicate_exp1b_active", 30, 100, 50),
}


@pytest.mark.parametrize("name", sorted(CONVERGED_REPLICATIONS))
def test_converged_replications_change_only_the_physics_and_the_budget(name):
    """The converged replications (docs/model.md, Converged physics): the paper-mode replication's
    body, episode, terminations and rates, in MuJoCo at a finer step, with robust fitness over a
    finer step and the other engine every generation (the integrator axes)."""
    paper_name, seeds, generations, population = CONVERGED_REPLICATIONS[name]
    c = load_config(REPO / "configs" / f"{name}.yaml")
    paper = load_config(REPO / "configs" / f"{paper_name}.yaml")
    assert c.physics.mode == "converged" and paper.physics.mode == "paper"
    assert c.physics.engine == "mujoco"
    assert c.physics.timestep_s < PAPER_PHYSICS["timestep_s"]
    # the stuck rule read over the whole episode (one window), the paper-mode configs per 1 s window
    assert c.termination.stuck_window_s == c.duration_s and paper.termination.stuck_window_s == 1.0
    assert (c.body, c.duration_s, c.total_mass_kg) == (paper.body, paper.duration_s, paper.total_mass_kg)
    assert dataclasses.replace(c.termination, stuck_window_s=1.0) == paper.termination
    assert (c.physics.gravity_m_s2, c.physics.friction, c.physics.contact_stiffness_n_m) == (
        paper.physics.gravity_m_s2,
        paper.physics.friction,
        paper.physics.contact_stiffness_n_m,
    )
    assert (c.ga.seeds, c.ga.generations, c.ga.population) == (seeds, generations, population)
    assert (c.ga.crossover_rate, c.ga.mutation_rate) == (paper.ga.crossover_rate, paper.ga.mutation_rate)
    assert c.ga.fitness == "worst_case"
    p = c.perturbations
    assert p is not None and p.ranges["timestep_scale"][0] == 0.5 and p.ranges["timestep_scale"][1] == 1.0
    assert "other" in p.engines and p.conditions >= len(p.engines)  # some condition runs in pybullet


def test_the_stuck_ablation_is_exp2_converged_without_the_stuck_rule_on_its_first_seeds_and_generations():
    """configs/replicate_exp2_no_stuck.yaml: a paired comparison with the exp2 runs' seeds 0-9 needs
    every other setting equal (exp2_converged and the 1 s-window run differ from it only in the stuck rule)."""
    ablation = load_config(REPO / "configs" / "replicate_exp2_no_stuck.yaml").to_dict()
    base = load_config(REPO / "configs" / "replicate_exp2_converged.yaml").to_dict()
    assert ablation["termination"]["stuck_distance_m"] == 0.0  # no stuck rule
    assert (base["termination"]["stuck_distance_m"], base["termination"]["stuck_window_s"]) == (0.005, 6.0)
    assert ablation["duration_s"] == base["duration_s"] == 6.0
    assert (ablation["ga"]["seeds"], ablation["ga"]["generations"]) == (10, 15)
    for d in (ablation, base):
        for key in ("name", "description", "source_path"):
            d.pop(key)
        for key in ("stuck_distance_m", "stuck_window_s"):
            d["termination"].pop(key)
        d["ga"].pop("seeds")
        d["ga"].pop("generations")
    assert ablation == base
