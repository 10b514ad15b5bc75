"""engines/mujoco/patch.py: a walker's model written into its structure's compiled model is the
model MuJoCo's compiler gives for it, array by array, and so are its results."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO
from ppdw_sim.description import genome as G
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines.mujoco import model as M
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import load_config
from ppdw_sim.experiment.perturbation import Condition
from sim_fixtures import BODY_CONFIGS

CONFIGS = {**BODY_CONFIGS, "bottle_ppdw": "bottle_ppdw"}


def cfg(name: str):
    return load_config(REPO / "configs" / f"{name}.yaml").with_overrides(engine="mujoco", duration_s=1.5)


def arrays(model) -> dict[str, np.ndarray]:
    out = {}
    for name in dir(model):
        if name.startswith("_"):
            continue
        try:
            value = getattr(model, name)
        except Exception:  # noqa: S112 - properties that need arguments
            continue
        if isinstance(value, np.ndarray):
            out[name] = value.copy()
    return out


def compiled(spec, physics):
    """The compiler's model of the walker (the structure's template spec, no patch)."""
    saved = M.PATCH
    try:
        M.PATCH = False
        return M.build_model(spec, physics)[0]
    finally:
        M.PATCH = saved


@pytest.mark.parametrize("body", sorted(CONFIGS))
def test_a_patched_model_is_the_compiled_one_array_by_array(body):
    config = cfg(CONFIGS[body])
    rng = np.random.default_rng(17)
    checked = 0
    for _ in range(12):
        spec = decode_for(config, G.random_loci(config.body, rng).tolist())
        for physics in (
            config.physics,
            Condition(slope_deg=3.0, friction_scale=0.7, timestep_scale=0.5).apply(config).physics,
        ):
            key = M._structure(spec)
            if key not in M._COMPILED:
                M.build_model(spec, physics)  # the structure's first walker is compiled
                continue
            patched = M.patched_model(M._COMPILED[key], spec, physics)
            assert patched is not None
            want, got = arrays(compiled(spec, physics)), arrays(patched)
            assert set(want) == set(got)
            differ = [n for n in want if not np.array_equal(want[n], got[n], equal_nan=True)]
            assert differ == []
            ref = compiled(spec, physics)
            assert patched.stat.meaninertia == ref.stat.meaninertia
            assert patched.opt.timestep == ref.opt.timestep and list(patched.opt.gravity) == list(
                ref.opt.gravity
            )
            checked += 1
    assert checked >= 10


def test_results_with_and_without_the_patch_are_bit_identical(monkeypatch):
    items = []
    for name in ("exp2_single_actuator", "ppdw_quadruped", "bottle_ppdw"):
        config = cfg(name)
        rng = np.random.default_rng(23)
        items += [(config, G.random_loci(config.body, rng).tolist()) for _ in range(8)]
    fast = [evaluate_loci(c, g) for c, g in items]
    monkeypatch.setattr(M, "PATCH", False)
    slow = [evaluate_loci(c, g) for c, g in items]
    assert fast == slow


def test_a_structure_leaves_both_caches_together(monkeypatch):
    """Past the cache's size the oldest structure's template and compiled model go together, so no
    compiled model outlives its template (and a later walker of it is compiled afresh, same result)."""
    monkeypatch.setattr(M, "_TEMPLATES", {})
    monkeypatch.setattr(M, "_COMPILED", {})
    monkeypatch.setattr(M, "_MAX_TEMPLATES", 2)
    config = cfg("exp1_biped")
    rng = np.random.default_rng(4)
    keys, first = [], None
    while len(keys) < 4:
        loci = G.random_loci(config.body, rng).tolist()
        spec = decode_for(config, loci)
        key = M._structure(spec)
        if key in keys:
            continue
        keys.append(key)
        result = evaluate_loci(config, loci)
        first = first or (loci, result)
        assert set(M._COMPILED) <= set(M._TEMPLATES) and len(M._TEMPLATES) <= 2
        assert key in M._COMPILED
    assert keys[0] not in M._TEMPLATES and keys[0] not in M._COMPILED
    assert evaluate_loci(config, first[0]) == first[1]
