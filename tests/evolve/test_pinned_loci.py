"""Pinned loci (ga.fixed_loci / ga.actuated_type): config validation, the GA holds them, resume identity."""

from __future__ import annotations

import threading

import numpy as np
import pytest
import yaml
from ppdw_evolve.evaluation.backends import Evaluator
from ppdw_evolve.evolution.ga import ElitistGA
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.store.results import ConfigMismatchError, ResultsStore, StoreError
from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import SINGLE_ACTUATOR_CHOICES, gene_table, genome_length
from ppdw_sim.experiment.config import ConfigError, config_from_dict
from test_evaluators_fakes import fake_eval

BODY = "biped_single_actuator"
SELECTOR = [g.name for g in gene_table(BODY)].index("actuated_set")


def cfg(body: str = BODY, **ga):
    """A small real config; mutation and crossover high so an unpinned locus would move."""
    base = {"seeds": 2, "generations": 5, "population": 10, "crossover_rate": 0.5, "mutation_rate": 0.5}
    return config_from_dict({"name": "pin", "body": body, "duration_s": 1.0, "ga": {**base, **ga}})


class FakeEvaluator(Evaluator):
    """In-process fake fitness (no simulation)."""

    def __init__(self, config):
        self.config = config

    def evaluate(self, genomes):
        return [fake_eval(self.config, row) for row in np.asarray(genomes).tolist()]


def evolve(path, config, resume=False, **kw):
    opener = ResultsStore.resume if resume else ResultsStore.create
    with opener(path, config) as store:
        run_evolution(config, FakeEvaluator(config), store, [0, 1], **kw)
        return store.content()


@pytest.mark.parametrize("kind", SINGLE_ACTUATOR_CHOICES)
def test_actuated_type_pins_the_selector_to_the_centre_of_its_choice(kind):
    c = cfg(actuated_type=kind)
    pins = c.pinned_loci()
    assert list(pins) == [SELECTOR]
    assert gene_table(BODY)[SELECTOR].decode(pins[SELECTOR]) == SINGLE_ACTUATOR_CHOICES.index(kind)
    assert c.to_dict()["ga"]["actuated_type"] == kind
    assert config_from_dict(c.to_dict()) == c


def test_fixed_loci_by_name_or_index_are_stored_by_name_and_unset_keys_are_left_out():
    c = cfg(fixed_loci={"cycle": 0.2, 0: -1.0})
    assert c.ga.fixed_loci == (("upper_torso.height", -1.0), ("cycle", 0.2))
    assert c.to_dict()["ga"]["fixed_loci"] == {"upper_torso.height": -1.0, "cycle": 0.2}
    assert hash(c) == hash(config_from_dict(c.to_dict()))  # configs stay hashable
    assert c.pinned_loci() == {0: -1.0, genome_length(BODY) - 1: 0.2}
    again = config_from_dict(c.to_dict())
    assert again == c and again.pinned_loci() == c.pinned_loci()
    wider = c.with_overrides(seeds=7, population=20)  # the evolve node's overrides keep the pins
    assert wider.pinned_loci() == c.pinned_loci() and wider.ga.seeds == 7
    yaml_text = yaml.safe_dump(c.to_dict(), sort_keys=False)  # the config file written beside a ROS run
    assert config_from_dict(yaml.safe_load(yaml_text)) == c
    plain = cfg().to_dict()["ga"]
    assert "fixed_loci" not in plain and "actuated_type" not in plain  # old stored configs unchanged


@pytest.mark.parametrize(
    "body,ga,message",
    [
        (BODY, {"fixed_loci": {"no_such_gene": 0.1}}, "unknown locus 'no_such_gene'"),
        (BODY, {"fixed_loci": {999: 0.1}}, "locus index 999 is outside"),
        (BODY, {"fixed_loci": {"cycle": 0.005}}, "not one of the 201 grid values"),
        (BODY, {"fixed_loci": {"cycle": 1.5}}, "not one of the 201 grid values"),
        (BODY, {"fixed_loci": {"cycle": "x"}}, "expected a number"),
        (BODY, {"fixed_loci": [0.1]}, "expected a mapping"),
        (BODY, {"actuated_type": "elbow"}, "'elbow' is not one of"),
        ("biped", {"actuated_type": "torso"}, "has no joint-type selector"),
        (BODY, {"actuated_type": "torso", "fixed_loci": {"actuated_set": 0.9}}, "contradicts"),
    ],
)
def test_bad_pins_fail_at_config_load_with_one_line(body, ga, message):
    with pytest.raises(ConfigError, match=message) as exc:
        cfg(body, **ga)
    assert "\n" not in str(exc.value)


def test_every_genome_of_a_small_run_decodes_to_the_pinned_type(tmp_path):
    config = cfg(actuated_type="torso")
    evolve(tmp_path / "torso.sqlite", config)
    with ResultsStore.open_readonly(tmp_path / "torso.sqlite") as store:
        assert store.seeds() == [0, 1]
        for seed in (0, 1):
            for g in range(5):
                loci, _ = store.population(seed, g)
                assert loci.shape == (10, genome_length(BODY))
                types = {tuple(decode_for(config, row).actuated_sets) for row in loci.tolist()}
                assert types == {("torso",)}
                # the unpinned loci still evolve (mutation 0.5 moves them)
                assert len({tuple(r) for r in np.delete(loci, SELECTOR, axis=1).tolist()}) > 1


def test_unpinned_loci_are_what_the_unpinned_ga_draws():
    free = ElitistGA(8, 12, 0.5, 0.5, seed=3)
    pinned = ElitistGA(8, 12, 0.5, 0.5, seed=3, fixed={2: 0.25, 5: -1.0})
    for _ in range(4):
        a, b = free.ask(), pinned.ask()
        assert np.all(b[:, 2] == 0.25) and np.all(b[:, 5] == -1.0)
        assert np.array_equal(np.delete(a, [2, 5], axis=1), np.delete(b, [2, 5], axis=1))
        f = np.arange(12.0)
        free.tell(f)
        pinned.tell(f)
    # same selection given the same fitness order: the other loci match the unpinned GA's
    assert np.array_equal(np.delete(free.ask(), [2, 5], axis=1), np.delete(pinned.ask(), [2, 5], axis=1))


def test_pins_survive_state_and_population_round_trips_and_are_checked():
    ga = ElitistGA(6, 8, 1.0, 1.0, seed=1, fixed={0: 0.5})
    ga.ask()
    ga.tell(np.linspace(0, 1, 8))
    clone = ElitistGA.from_state(ga.state())
    assert clone.fixed == {0: 0.5} and np.array_equal(clone.ask(), ga.ask())
    with pytest.raises(ValueError, match="pinned to 0.5"):
        ElitistGA.from_population(np.zeros((8, 6)), 1, 1.0, 1.0, seed=1, fixed={0: 0.5})
    with pytest.raises(ValueError, match="outside 0..5"):
        ElitistGA(6, 8, 0.1, 0.1, seed=1, fixed={6: 0.0})
    with pytest.raises(ValueError, match="not a grid value"):
        ElitistGA(6, 8, 0.1, 0.1, seed=1, fixed={0: 0.333})


def test_stop_then_resume_equals_the_uninterrupted_pinned_run(tmp_path):
    config = cfg(actuated_type="knee", fixed_loci={"cycle": 0.0})
    reference = evolve(tmp_path / "ref.sqlite", config)
    path = tmp_path / "run.sqlite"
    stop = threading.Event()
    with ResultsStore.create(path, config) as store:
        run_evolution(config, FakeEvaluator(config), store, [0, 1], stop_flag=stop, concurrent_seeds=1,
                      on_generation=lambda rec: stop.set() if (rec.seed, rec.generation) == (0, 2) else None)  # fmt: skip
        assert store.last_generation(0) == 2 and store.last_generation(1) is None
    assert evolve(path, config, resume=True) == reference
    # a resume without the pin is refused (the stored config says which key differs)
    with pytest.raises(ConfigMismatchError, match="actuated_type"):
        ResultsStore.resume(path, cfg(fixed_loci={"cycle": 0.0}))


def test_a_population_without_the_pin_does_not_resume_silently(tmp_path):
    plain, path, stop = cfg(), tmp_path / "plain.sqlite", threading.Event()
    with ResultsStore.create(path, plain) as store:
        run_evolution(plain, FakeEvaluator(plain), store, [0], stop_flag=stop,
                      on_generation=lambda rec: stop.set())  # fmt: skip
    pinned = cfg(actuated_type="torso")
    with ResultsStore.resume(path, plain) as store:  # the store accepts its own config ...
        with pytest.raises(StoreError, match="pinned"):  # ... the GA refuses a population off the pin
            run_evolution(pinned, FakeEvaluator(pinned), store, [0])


def test_a_real_tiny_evolve_job_from_a_pinned_config_file(tmp_path):
    """configs/exp2_single_actuator.yaml plus ga.actuated_type: torso, local backend, real episodes."""
    from pathlib import Path

    from ppdw_evolve.evolution.job import EvolveJob, JobSettings

    repo = Path(__file__).resolve().parents[2]
    data = yaml.safe_load((repo / "configs/exp2_single_actuator.yaml").read_text())
    data["ga"]["actuated_type"] = "torso"
    path = tmp_path / "exp2_torso_pinned.yaml"
    path.write_text(yaml.safe_dump(data))
    db = tmp_path / "pinned.sqlite"
    settings = JobSettings(config=str(path), backend="local", workers=1, db=str(db), seeds=2, generations=2,
                           population=4, duration_s=0.3, export_dir=str(tmp_path / "best"))  # fmt: skip
    job = EvolveJob(settings)
    try:
        job.run()
    finally:
        job.close()
    with ResultsStore.open_readonly(db) as store:
        assert store.config_dict()["ga"]["actuated_type"] == "torso"
        config = config_from_dict({k: v for k, v in store.config_dict().items() if k != "source_path"})
        for seed in (0, 1):
            for g in (0, 1):
                loci, results = store.population(seed, g)
                assert {tuple(decode_for(config, row).actuated_sets) for row in loci.tolist()} == {("torso",)}
                assert len(results) == 4


def test_the_torso_pinned_replication_is_exp2_converged_with_the_selector_pinned():
    """Issue 24's run 2 is "the same settings with the joint-type selector fixed to torso": its config
    equals exp2_converged's but for the name, the description, the seed count and the pin."""
    from pathlib import Path

    from ppdw_sim.experiment.config import load_config

    configs = Path(__file__).resolve().parents[2] / "configs"
    exp2 = load_config(configs / "replicate_exp2_converged.yaml").to_dict()
    pinned = load_config(configs / "replicate_exp2_torso_pinned.yaml").to_dict()
    assert pinned["ga"].pop("actuated_type") == "torso" and pinned["ga"].pop("seeds") == 10
    assert exp2["ga"].pop("actuated_type", None) is None and exp2["ga"].pop("seeds") == 30
    for d in (exp2, pinned):
        for key in ("name", "description", "source_path"):
            d.pop(key, None)
    assert pinned == exp2
