"""The MuJoCo chunk loop in C (engines/mujoco/c_loop.py): bit-identical to the Python loop it replaces,
and a clear fallback to that loop where it cannot be built."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO
from ppdw_sim.description import genome as G
from ppdw_sim.engines.mujoco import c_loop
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import load_config
from ppdw_sim.experiment.perturbation import Condition
from sim_fixtures import BODY_CONFIGS

CONFIGS = {**BODY_CONFIGS, "bottle_ppdw": "bottle_ppdw"}
CONDITIONS = [
    None,
    Condition(latency_s=0.03, push_time_s=0.2, push_impulse_n_s=4.0, push_yaw_deg=30.0),
    Condition(slope_deg=2.0, friction_scale=0.8, mass_scale=1.1, torque_scale=0.9),
    Condition(timestep_scale=0.5),
]


def cfg(name: str):
    return load_config(REPO / "configs" / f"{name}.yaml").with_overrides(engine="mujoco", duration_s=2.0)


def _python_loop(monkeypatch) -> None:
    monkeypatch.setattr(c_loop, "library", lambda: None)


def test_the_c_loop_is_built_here():
    """On these machines (gcc and the wheel's headers) the C loop is used, not silently skipped."""
    assert c_loop.unavailable_reason() is None
    assert c_loop.library() is not None


@pytest.mark.parametrize("body", sorted(CONFIGS))
def test_c_and_python_loops_give_bit_identical_results(monkeypatch, body):
    config = cfg(CONFIGS[body])
    rng = np.random.default_rng(5)
    genomes = [G.random_loci(config.body, rng).tolist() for _ in range(6)]
    runs = [(g, c) for g in genomes for c in CONDITIONS]
    fast = [evaluate_loci(config, g, c) for g, c in runs]
    with monkeypatch.context() as m:
        _python_loop(m)
        slow = [evaluate_loci(config, g, c) for g, c in runs]
    assert fast == slow  # every key, every float, the termination and its step
    assert len({r["terminated"] for r in fast}) >= 1


def test_the_same_walker_and_chunks_whatever_the_order(monkeypatch):
    """Results do not depend on which episodes ran before in the process (shared models and data)."""
    config = cfg("exp2_single_actuator")
    rng = np.random.default_rng(9)
    genomes = [G.random_loci(config.body, rng).tolist() for _ in range(8)]
    forward = [evaluate_loci(config, g) for g in genomes]
    backward = [evaluate_loci(config, g) for g in reversed(genomes)][::-1]
    assert forward == backward


def test_without_a_compiler_the_python_loop_runs_and_says_why(monkeypatch, tmp_path, caplog):
    monkeypatch.setattr(c_loop, "_loaded", None)
    monkeypatch.setattr(c_loop, "_failed", None)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    monkeypatch.setattr(c_loop.shutil, "which", lambda name: None)
    with caplog.at_level("WARNING"):
        assert c_loop.library() is None
    reason = c_loop.unavailable_reason()
    assert reason is not None and "no-such-compiler" in reason
    assert "Python loop runs instead" in caplog.text
    assert not list(tmp_path.rglob("*.so"))  # nothing half-written in the cache
    config = cfg("exp2_single_actuator")
    result = evaluate_loci(config, G.random_loci(config.body, np.random.default_rng(1)).tolist())
    assert np.isfinite(result["fitness"])


def test_the_switch_turns_it_off(monkeypatch):
    monkeypatch.setattr(c_loop, "_loaded", None)
    monkeypatch.setattr(c_loop, "_failed", None)
    monkeypatch.setenv("PPDW_MUJOCO_C_LOOP", "0")
    assert c_loop.library() is None and c_loop.unavailable_reason() == "PPDW_MUJOCO_C_LOOP=0"


def test_a_compile_error_is_reported_not_raised(monkeypatch, tmp_path):
    monkeypatch.setattr(c_loop, "_loaded", None)
    monkeypatch.setattr(c_loop, "_failed", None)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(c_loop, "SOURCE", "this is not C;")
    assert c_loop.library() is None
    assert "failed" in c_loop.unavailable_reason()
    assert not list(tmp_path.rglob("*.so"))


@pytest.mark.parametrize(
    ("steps", "window", "longest"), [(600, 100, 250), (600, 400, 250), (37, 5, 250), (9, 1, 3)]
)
def test_chunks_end_where_the_stuck_rule_looks(steps, window, longest):
    """The C loop's chunks (engines.base.chunk_length) cover the episode once, never cross a stuck
    window's end (where the rules next look) and never exceed ``longest`` steps."""
    from ppdw_sim.engines.base import chunk_length

    a, ends = 0, []
    while a < steps:
        n = chunk_length(a, steps, window, longest)
        assert 1 <= n <= longest
        assert a // window == (a + n - 1) // window  # steps a+1 .. a+n lie in one window
        a += n
        ends.append(a)
    assert a == steps
    assert {e for e in ends if e % window == 0} == set(range(window, steps + 1, window))


def test_the_c_loop_runs_windows_not_short_chunks(monkeypatch):
    """A walker that lives for seconds runs in window-long chunks (fewer Python round trips), with the
    result of 1-step chunks."""
    from ppdw_sim.engines.mujoco import session as S

    config = cfg("quadruped")
    loci = G.random_loci(config.body, np.random.default_rng(2)).tolist()
    sizes = []
    real = S.MujocoSession._run_chunk

    def spy(self, n, fall_z):
        sizes.append(n)
        return real(self, n, fall_z)

    with monkeypatch.context() as m:
        m.setattr(S.MujocoSession, "_run_chunk", spy)
        chunked = evaluate_loci(config, loci)
    with monkeypatch.context() as m:
        m.setattr(S, "chunk_length", lambda a, steps, window: 1)
        single = evaluate_loci(config, loci)
    assert chunked == single
    window = round(config.termination.stuck_window_s / config.physics.timestep_s)
    assert chunked["sim_time_s"] > 1.0, "pick a walker that does not end in its first second"
    assert max(sizes) == min(window, 250) > 25
