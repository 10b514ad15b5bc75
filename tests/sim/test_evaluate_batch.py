"""ppdw_sim.evaluate.evaluate_batch: a population per call, bit-identical to one call per genome."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO
from ppdw_sim.description import genome as G
from ppdw_sim.engines import ENGINE_NAMES
from ppdw_sim.evaluate import BatchItemError, evaluate_batch, evaluate_loci, evaluate_robust
from ppdw_sim.experiment.config import load_config
from ppdw_sim.experiment.perturbation import Condition
from sim_fixtures import BODY_CONFIGS

CONFIGS = {**BODY_CONFIGS, "bottle_ppdw": "bottle_ppdw"}


def cfg(name: str, engine: str):
    return load_config(REPO / "configs" / f"{name}.yaml").with_overrides(engine=engine, duration_s=1.5)


@pytest.mark.parametrize("engine", ENGINE_NAMES)
@pytest.mark.parametrize("body", sorted(CONFIGS))
def test_a_batch_equals_one_call_per_genome(engine, body):
    config = cfg(CONFIGS[body], engine)
    rng = np.random.default_rng(3)
    genomes = [G.random_loci(config.body, rng).tolist() for _ in range(3)]
    push = Condition(push_impulse_n_s=2.0, push_time_s=0.3)
    items = [(config, genomes[0], None), (config, genomes[1], push), (config, genomes[2], [push])]
    single = [
        evaluate_loci(config, genomes[0]),
        evaluate_loci(config, genomes[1], push),
        evaluate_robust(config, genomes[2], [push]),
    ]
    assert evaluate_batch(items) == single
    assert evaluate_batch(items[::-1]) == single[::-1]  # order does not matter


def test_configs_as_dicts_and_mixed_families_in_one_batch():
    a, b = cfg("exp2_single_actuator", "mujoco"), cfg("quadruped", "pybullet")
    rng = np.random.default_rng(4)
    ga, gb = G.random_loci(a.body, rng).tolist(), G.random_loci(b.body, rng).tolist()
    items = [(a.to_dict(), ga, None), (b, gb, None), (a.to_dict(), ga, {"friction_scale": 0.8})]
    out = evaluate_batch(items)
    assert out == [
        evaluate_loci(a, ga),
        evaluate_loci(b, gb),
        evaluate_loci(a, ga, Condition(friction_scale=0.8)),
    ]


def test_a_bad_item_is_named_and_nothing_is_half_done():
    config = cfg("exp2_single_actuator", "mujoco")
    good = G.random_loci(config.body, np.random.default_rng(1)).tolist()
    with pytest.raises(BatchItemError, match="item 1") as err:
        evaluate_batch([(config, good, None), (config, good[:-1], None), (config, good, None)])
    assert err.value.index == 1 and isinstance(err.value.error, ValueError)
    with pytest.raises(BatchItemError, match="item 0.*unknown key"):
        evaluate_batch([(config, good, {"gravity_scale": 2.0})])
    assert evaluate_batch([]) == []
