"""The termination rules and integrals on synthetic traces: no engine anywhere (episode/rules.py)."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import REPO
from ppdw_sim.episode.rules import Rules
from ppdw_sim.episode.trace import Trace, servo_integrals
from ppdw_sim.experiment.config import config_from_dict

DT = 0.01


def config(crawl: bool = True, window_s: float = 0.5, stuck_m: float = 0.01, ratio: float = 0.5):
    return config_from_dict(
        {"name": "rules", "body": "biped", "duration_s": 2.0, "physics": {"timestep_s": DT},
         "termination": {"crawl_contact": crawl, "stuck_window_s": window_s, "stuck_distance_m": stuck_m,
                         "fall_height_ratio": ratio}}
    )  # fmt: skip


def walking_trace(steps: int = 200, feet: int = 2, speed_m_s: float = 0.2, height_m: float = 1.0) -> Trace:
    """A walker whose feet move forward at speed_m_s and whose COG stays at height_m."""
    t = Trace(steps, feet, actuated=1)
    k = np.arange(steps + 1)
    t.finite[:] = True
    t.height_m[:] = height_m
    for f in range(feet):
        t.feet_m[:, f, 0] = speed_m_s * k * DT + 0.1 * f
        t.feet_m[:, f, 1] = 0.1 * f
        t.feet_m[:, f, 2] = 0.05
    return t


def test_a_walking_trace_completes():
    t = walking_trace()
    assert Rules(config(), t).first(1, 200) == (200, None)


def test_fell_at_the_first_step_below_the_ratio_of_the_start_height():
    t = walking_trace()
    t.height_m[120:] = 0.5  # exactly the ratio: not below
    t.height_m[150:] = 0.4999
    assert Rules(config(), t).first(1, 200) == (150, "fell")


def test_unstable_wins_over_a_fall_of_the_same_step_and_a_nan_height_is_not_a_fall():
    t = walking_trace()
    t.height_m[80] = np.nan
    t.finite[80] = False
    t.height_m[60] = 0.1
    assert Rules(config(), t).first(1, 59) == (59, None)
    assert Rules(config(), t).first(61, 200) == (80, "unstable")
    t.finite[60] = False
    assert Rules(config(), t).first(1, 200) == (60, "unstable")


def test_crawl_only_with_crawl_contact_and_after_the_fall_rule():
    t = walking_trace()
    t.trunk_contact[40] = True
    assert Rules(config(crawl=True), t).first(1, 200) == (40, "crawled")
    assert Rules(config(crawl=False), t).first(1, 200) == (200, None)
    t.height_m[40] = 0.1
    assert Rules(config(crawl=True), t).first(1, 200) == (40, "fell")


def test_stuck_at_the_end_of_the_first_window_in_which_no_foot_moved_enough():
    # window 0.5 s = 50 steps; the feet stop at step 120: the window 100..150 still saw motion
    # (steps 101..120), the window 150..200 none
    t = walking_trace()
    t.feet_m[120:] = t.feet_m[120]
    assert Rules(config(), t).first(1, 200) == (200, "stuck")
    t.feet_m[100:] = t.feet_m[100]
    assert Rules(config(), t).first(1, 200) == (150, "stuck")


def test_one_window_as_long_as_the_episode_reads_the_rule_over_the_whole_episode():
    # the converged replications' reading: stuck only if no foot ever got 0.01 m from its start
    t = walking_trace(speed_m_s=0.0)  # 2 s = 200 steps; feet still except a 0.02 m shuffle at 0.3-0.4 s
    t.feet_m[30:40, 0, 0] += 0.02
    assert Rules(config(window_s=0.5), t).first(1, 200) == (100, "stuck")  # the window 50..100 saw none
    assert Rules(config(window_s=2.0), t).first(1, 200) == (200, None)  # it moved once: not still
    t.feet_m[30:40, 0, 0] -= 0.015  # the shuffle is only 0.005 m now
    assert Rules(config(window_s=2.0), t).first(1, 200) == (200, "stuck")  # checked at the episode's end
    assert Rules(config(window_s=2.0, stuck_m=0.0), t).first(1, 200) == (200, None)  # no rule at all


def test_one_foot_that_moves_keeps_a_walker_from_being_stuck():
    t = walking_trace()
    t.feet_m[:, 0] = t.feet_m[0, 0]
    assert Rules(config(), t).first(1, 200) == (200, None)


def test_stuck_distance_is_measured_from_the_window_start_in_3d():
    t = walking_trace(speed_m_s=0.0)
    # a foot that moves 0.006 m in x and 0.008 m in z within one window: 0.01 m away
    t.feet_m[10:, 0, 0] += 0.006
    t.feet_m[10:, 0, 2] += 0.008
    assert Rules(config(stuck_m=0.0101), t).first(1, 50) == (50, "stuck")
    assert Rules(config(stuck_m=0.0099), t).first(1, 50) == (50, None)


def test_a_fall_before_a_window_end_ends_first_and_a_stuck_window_before_a_fall_wins():
    t = walking_trace(speed_m_s=0.0)
    t.height_m[30] = 0.1
    assert Rules(config(), t).first(1, 200) == (30, "fell")
    t.height_m[30] = 1.0
    t.height_m[70] = 0.1
    assert Rules(config(), t).first(1, 200) == (50, "stuck")


@pytest.mark.parametrize("chunk", [1, 7, 25, 200])
def test_the_rules_over_chunks_equal_the_rules_over_the_whole_trace(chunk):
    rng = np.random.default_rng(3)
    for _ in range(30):
        t = walking_trace(speed_m_s=float(rng.choice([0.0, 0.2])))
        t.feet_m += rng.normal(0, 0.002, t.feet_m.shape)
        if rng.random() < 0.5:
            t.height_m[int(rng.integers(1, 201)) :] = 0.3
        if rng.random() < 0.5:
            t.trunk_contact[int(rng.integers(1, 201))] = True
        whole = Rules(config(), t).first(1, 200)
        rules, got, checked = Rules(config(), t), None, 0
        while checked < 200:
            end = min(200, checked + chunk)
            k, why = rules.first(checked + 1, end)
            if why is not None:
                got = (k, why)
                break
            checked = end
        assert (got or (200, None)) == whole


def test_rules_need_the_start_height():
    t = Trace(10, 1, 0)
    with pytest.raises(ValueError, match="start height"):
        Rules(config(), t)


def test_servo_integrals_are_the_running_sums_of_abs_tau_dq_dt_and_abs_dq_dt():
    t = Trace(4, 1, actuated=2)
    t.servo_torque_nm[:] = [[1.0, -2.0], [0.5, 3.0], [-1.0, 1.0], [9.0, 9.0]]
    t.servo_speed_rad_s[:] = [[2.0, 1.0], [-4.0, 0.5], [1.0, -1.0], [9.0, 9.0]]
    work, travel = servo_integrals(t, 3, DT)
    running_w = running_t = 0.0
    for k in range(3):
        for i in range(2):
            running_w += abs(t.servo_torque_nm[k, i] * t.servo_speed_rad_s[k, i]) * DT
            running_t += abs(t.servo_speed_rad_s[k, i]) * DT
    assert work == running_w and travel == running_t
    assert math.isclose(work, (2 + 2 + 2 + 1.5 + 1 + 1) * DT)
    assert servo_integrals(t, 0, DT) == (0.0, 0.0)
    assert servo_integrals(Trace(4, 1, actuated=0), 4, DT) == (0.0, 0.0)


def test_the_engine_neutral_layers_import_no_physics_engine():
    code = (
        "import sys\n"
        "import ppdw_sim.episode.rules, ppdw_sim.episode.plan, ppdw_sim.episode.outcome, ppdw_sim.evaluate\n"
        "import ppdw_sim.description.families, ppdw_sim.description.urdf, ppdw_sim.actuation.servo_model\n"
        "import ppdw_sim.simulation, ppdw_sim.engines\n"
        "print(sorted(m for m in ('pybullet', 'mujoco') if m in sys.modules))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
        env={"PYTHONPATH": str(REPO / "src" / "ppdw_sim"), "PATH": "/usr/bin:/bin"},
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[]"
